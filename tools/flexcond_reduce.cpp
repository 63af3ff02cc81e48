// flexcond-reduce: reduce a body once (set-up wing) and write it for a run-time-only target, as a
// body file (body/body_file.hpp) and/or a C++ header with the values as constexpr data.
//
//   flexcond-reduce --modes 8 [--length 1] [--elements 20] [--method ecb|cb|normal]
//                   [--fixed-interface-modes k] [--damping 0] [--E 2e11] [--nu 0.3] [--rho 7800]
//                   [--section 0.02x0.02] [--name link] [--namespace flexcond_bodies]
//                   [--header link.hpp] [--file link.fcbody]
//
// The body is the straight link of scenes::LinkSpec (defaults: 1 m steel beam, 20 elements, ECB
// modes, attachment node 0 at the root, node 1 at the tip). Exit status 0 when everything asked
// for was written; 2 with a message for a bad argument or a failed reduction or write.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "flexcond/reduction/body_export.hpp"
#include "flexcond/scenes/link_spec.hpp"

using namespace flexcond;

namespace {
[[noreturn]] void usage_error(const std::string& what) {
  std::fprintf(stderr,
               "flexcond-reduce: %s\nusage: flexcond-reduce --modes N [--length L] [--elements E] "
               "[--method ecb|cb|normal] [--fixed-interface-modes k] [--damping zeta] [--E Pa] [--nu nu] "
               "[--rho kg/m3] [--section BxH] [--name id] [--namespace ns] [--header out.hpp] [--file out.fcbody]\n",
               what.c_str());
  std::exit(2);
}

double number(const std::string& key, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') usage_error(key + " takes a number, got '" + text + "'");
  return v;
}
int integer(const std::string& key, const char* text) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0') usage_error(key + " takes an integer, got '" + text + "'");
  return static_cast<int>(v);
}
}  // namespace

int main(int argc, char** argv) {
  scenes::LinkSpec spec;
  int modes = -1;
  double E = 2.0e11, nu = 0.3, rho = 7800.0, b = 0.02, h = 0.02;
  std::string name = "link", ns = "flexcond_bodies", header, file;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) usage_error(key + " needs a value");
    const char* value = argv[++i];
    if (key == "--modes") modes = integer(key, value);
    else if (key == "--length") spec.length = number(key, value);
    else if (key == "--elements") spec.elements = integer(key, value);
    else if (key == "--fixed-interface-modes") spec.fixed_interface_modes = integer(key, value);
    else if (key == "--damping") spec.damping_ratio = number(key, value);
    else if (key == "--E") E = number(key, value);
    else if (key == "--nu") nu = number(key, value);
    else if (key == "--rho") rho = number(key, value);
    else if (key == "--section") {
      if (std::sscanf(value, "%lfx%lf", &b, &h) != 2) usage_error("--section takes BxH in metres, got '" + std::string(value) + "'");
    } else if (key == "--method") {
      const std::string m = value;
      if (m == "ecb") spec.method = reduction::Method::enhanced_craig_bampton;
      else if (m == "cb") spec.method = reduction::Method::craig_bampton;
      else if (m == "normal") spec.method = reduction::Method::normal_modes;
      else usage_error("--method is ecb, cb or normal, got '" + m + "'");
    } else if (key == "--name") name = value;
    else if (key == "--namespace") ns = value;
    else if (key == "--header") header = value;
    else if (key == "--file") file = value;
    else usage_error("unknown option " + key);
  }
  if (modes < 0) usage_error("--modes is required (0 for a rigid body)");
  if (header.empty() && file.empty()) usage_error("nothing to write: give --header and/or --file");
  try {
    spec.material = fem::Material::from_poisson(E, nu, rho);
    spec.section = fem::Section::rectangle(b, h);
    const body::ReducedBody body = scenes::reduce_link(spec, modes);
    char source[256];
    std::snprintf(source, sizeof source,
                  "a straight beam link: %g m, %d elements, %gx%g m section, E %g Pa, nu %g, rho %g kg/m^3, %d %s modes, "
                  "damping ratio %g",
                  spec.length, spec.elements, b, h, E, nu, rho, modes, reduction::to_string(spec.method),
                  spec.damping_ratio);
    // The header first: it checks the name and namespace, so a bad one writes nothing.
    if (!header.empty()) reduction::write_body_header(header, body, name, ns, source);
    if (!file.empty()) reduction::save_body_file(file, body);
    std::printf("flexcond-reduce: %s, %d modes, %zu attachment nodes, checksum %016llx%s%s%s%s\n", name.c_str(), modes,
                body.nodes.size(), static_cast<unsigned long long>(body::body_checksum(body)),
                file.empty() ? "" : " -> ", file.c_str(), header.empty() ? "" : " -> ", header.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexcond-reduce: %s\n", e.what());
    return 2;
  }
  return 0;
}
