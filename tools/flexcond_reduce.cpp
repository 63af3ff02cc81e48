// flexcond-reduce: reduce a body once (set-up wing) and write it for a run-time-only target, as a
// body file (body/body_file.hpp) and/or a C++ header with the values as constexpr data.
//
//   flexcond-reduce --modes 8 [--method ecb|cb|normal] [--fixed-interface-modes k] [--damping 0]
//                   [--name link] [--namespace flexcond_bodies]
//                   [--header link.hpp] [--file link.fcbody] [--visual link.fcvis]
//     a beam link:  [--length 1] [--elements 20] [--E 2e11] [--nu 0.3] [--rho 7800] [--section 0.02x0.02]
//                   [--sensor x ...]   (an attachment node at the FE node nearest to x m from the root)
//     an FE body:   --calculix JOB | --matrix-market K.mtx,M.mtx,nodes.txt,dofs.txt [--set NAME=l1,l2,...]
//                   --point SET[:rigid|:distributing] ... [--reference SET] [--boundary SET|none ...]
//
// Without FE input the body is the straight link of scenes::LinkSpec (defaults: 1 m steel beam,
// 20 elements, ECB modes, attachment node 0 at the root, node 1 at the tip). With FE input
// (import/calculix.hpp, import/matrix_market.hpp) every --point is an interface point over a node
// set and an attachment node, in the order given; the reference point (default: the first) is
// clamped to the body frame, the boundary points (default: all others) are the Craig-Bampton
// interface. --visual writes the mesh with the mode shapes at every node (output/visual_file.hpp).
// Exit status 0 when everything asked for was written; 2 with a message for a bad argument or a
// failed import, reduction or write.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <string>

#include <vector>

#include "flexcond/import/calculix.hpp"
#include "flexcond/import/matrix_market.hpp"
#include "flexcond/reduction/body_export.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/reduction/visual_export.hpp"
#include "flexcond/scenes/flexible_link.hpp"

using namespace flexcond;

namespace {
[[noreturn]] void usage_error(const std::string& what) {
  std::fprintf(stderr,
               "flexcond-reduce: %s\nusage: flexcond-reduce --modes N [--method ecb|cb|normal] "
               "[--fixed-interface-modes k] [--damping zeta] [--name id] [--namespace ns] [--header out.hpp] "
               "[--file out.fcbody] [--visual out.fcvis]\n"
               "  beam link: [--length L] [--elements E] [--E Pa] [--nu nu] [--rho kg/m3] [--section BxH] [--sensor x]...\n"
               "  FE body:   --calculix JOB | --matrix-market K.mtx,M.mtx,nodes.txt,dofs.txt [--set NAME=l1,l2,...]\n"
               "             --point SET[:rigid|:distributing]... [--reference SET] [--boundary SET|none]...\n",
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

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t c; (c = s.find(sep, start)) != std::string::npos; start = c + 1) out.push_back(s.substr(start, c - start));
  out.push_back(s.substr(start));
  return out;
}

struct PointArg {
  std::string set;
  fem::Coupling coupling = fem::Coupling::rigid;
};

/// The FE body: import, interface points, reduction; its body and visual part.
struct FEBody {
  body::ReducedBody body;
  output::VisualMesh visual;
  std::string source;
};

FEBody reduce_fe(const std::string& calculix, const std::string& market, const std::map<std::string, std::vector<int>>& sets,
                 const std::vector<PointArg>& points, const std::string& reference, const std::vector<std::string>& boundary,
                 reduction::Method method, int fixed_interface_modes, int modes, double damping) {
  import::FEPart part;
  if (!calculix.empty()) {
    part = import::read_calculix(calculix);
  } else {
    const std::vector<std::string> f = split(market, ',');
    if (f.size() != 4) usage_error("--matrix-market takes K.mtx,M.mtx,nodes.txt,dofs.txt");
    part = import::read_matrix_market({f[0], f[1], f[2], f[3], sets});
  }
  if (points.empty()) usage_error("an FE body needs at least one --point (its reference)");
  std::vector<fem::InterfacePoint> ip;
  std::vector<reduction::AttachmentSpec> attach;
  const auto upper = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return t;
  };
  auto index_of = [&](const std::string& set) {  // set names are case-insensitive, as in the decks
    for (std::size_t i = 0; i < points.size(); ++i)
      if (upper(points[i].set) == upper(set)) return static_cast<int>(i);
    usage_error("'" + set + "' is not one of the --point sets");
  };
  for (const PointArg& p : points) {
    ip.push_back(part.point(p.set, p.coupling));
    attach.push_back(reduction::AttachmentSpec::at_point(static_cast<int>(attach.size())));
  }
  reduction::ReductionSpec rs;
  rs.method = method;
  rs.reference_node = reference.empty() ? 0 : index_of(reference);
  if (boundary.empty()) {
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
      if (i != rs.reference_node) rs.boundary_nodes.push_back(i);
  } else if (!(boundary.size() == 1 && boundary[0] == "none")) {
    for (const std::string& b : boundary) rs.boundary_nodes.push_back(index_of(b));
  }
  const int nb = 6 * static_cast<int>(rs.boundary_nodes.size());
  // As for the beam link: k fixed-interface modes with k + 6 nb >= modes, at least modes / 2 + 2.
  const int k = fixed_interface_modes >= 0 ? fixed_interface_modes : std::max(modes / 2 + 2, modes - nb);
  // A rigid body (0 modes) still needs the points' positions: the cheapest basis gives them.
  rs.kept_modes = modes == 0 ? 0 : method == reduction::Method::normal_modes ? modes : k;
  FEBody out;
  const reduction::ModalBasis basis = reduction::reduce(part.fe, ip, rs);
  out.body = reduction::reduced_body(part.fe, basis, attach, modes, {damping});
  out.visual = reduction::visual_mesh(part.fe, basis, modes, part.cell_types, part.cell_nodes);
  std::string names;
  for (const PointArg& p : points) {
    if (!names.empty()) names += ", ";
    names += p.set;
    names += p.coupling == fem::Coupling::rigid ? " (rigid)" : " (distributing)";
  }
  char text[512];
  std::snprintf(text, sizeof text, "%s: %d nodes, %d DOFs; interface points %s; %d %s modes, damping ratio %g",
                part.source.c_str(), part.fe.num_nodes(), part.fe.num_dofs(), names.c_str(), modes,
                reduction::to_string(method), damping);
  out.source = text;
  return out;
}
}  // namespace

int main(int argc, char** argv) {
  scenes::LinkSpec spec;
  int modes = -1;
  double E = 2.0e11, nu = 0.3, rho = 7800.0, b = 0.02, h = 0.02;
  std::string name = "link", ns = "flexcond_bodies", header, file, visual, calculix, market, reference;
  std::map<std::string, std::vector<int>> sets;
  std::vector<PointArg> points;
  std::vector<std::string> boundary, beam_options;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) usage_error(key + " needs a value");
    const char* value = argv[++i];
    if (key == "--modes") modes = integer(key, value);
    else if (key == "--length") spec.length = number(key, value), beam_options.push_back(key);
    else if (key == "--elements") spec.elements = integer(key, value), beam_options.push_back(key);
    else if (key == "--sensor") spec.sensors.push_back(number(key, value)), beam_options.push_back(key);
    else if (key == "--fixed-interface-modes") spec.fixed_interface_modes = integer(key, value);
    else if (key == "--damping") spec.damping_ratio = number(key, value);
    else if (key == "--E") E = number(key, value), beam_options.push_back(key);
    else if (key == "--nu") nu = number(key, value), beam_options.push_back(key);
    else if (key == "--rho") rho = number(key, value), beam_options.push_back(key);
    else if (key == "--section") {
      beam_options.push_back(key);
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
    else if (key == "--visual") visual = value;
    else if (key == "--calculix") calculix = value;
    else if (key == "--matrix-market") market = value;
    else if (key == "--reference") reference = value;
    else if (key == "--boundary") boundary.push_back(value);
    else if (key == "--point") {
      const std::vector<std::string> f = split(value, ':');
      PointArg p{f[0]};
      if (f.size() > 2 || f[0].empty()) usage_error("--point takes SET[:rigid|:distributing], got '" + std::string(value) + "'");
      if (f.size() == 2 && f[1] == "distributing") p.coupling = fem::Coupling::distributing;
      else if (f.size() == 2 && f[1] != "rigid") usage_error("a point's coupling is rigid or distributing, got '" + f[1] + "'");
      points.push_back(p);
    } else if (key == "--set") {
      const std::string v = value;
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) usage_error("--set takes NAME=label,label,...");
      std::vector<int>& labels = sets[v.substr(0, eq)];
      for (const std::string& l : split(v.substr(eq + 1), ',')) labels.push_back(integer("--set", l.c_str()));
    } else usage_error("unknown option " + key);
  }
  if (modes < 0) usage_error("--modes is required (0 for a rigid body)");
  if (header.empty() && file.empty() && visual.empty())
    usage_error("nothing to write: give --header, --file and/or --visual");
  const bool fe_input = !calculix.empty() || !market.empty();
  if (!calculix.empty() && !market.empty()) usage_error("give --calculix or --matrix-market, not both");
  if (!fe_input && (!points.empty() || !boundary.empty() || !reference.empty() || !sets.empty()))
    usage_error("--point, --reference, --boundary and --set need an FE body (--calculix or --matrix-market)");
  if (fe_input && !beam_options.empty())
    usage_error(beam_options.front() + " describes a beam link; an FE body takes its geometry and material from its matrices");
  if (!calculix.empty() && !sets.empty())
    usage_error("--set is for Matrix Market input; a CalculiX deck names its node sets itself (*NSET)");
  try {
    body::ReducedBody body;
    output::VisualMesh mesh;
    std::string source;
    if (fe_input) {
      FEBody fb = reduce_fe(calculix, market, sets, points, reference, boundary, spec.method, spec.fixed_interface_modes,
                            modes, spec.damping_ratio);
      body = std::move(fb.body);
      mesh = std::move(fb.visual);
      source = std::move(fb.source);
    } else {
      spec.material = fem::Material::from_poisson(E, nu, rho);
      spec.section = fem::Section::rectangle(b, h);
      body = scenes::reduce_link(spec, modes);
      if (!visual.empty()) {
        const fem::FEModel fe = scenes::detail::link_fe(spec);
        mesh = reduction::visual_mesh(scenes::detail::link_mesh(spec), fe, scenes::detail::link_basis(spec, fe, modes), modes);
      }
      char text[256];
      std::snprintf(text, sizeof text,
                    "a straight beam link: %g m, %d elements, %gx%g m section, E %g Pa, nu %g, rho %g kg/m^3, %d %s modes, "
                    "damping ratio %g",
                    spec.length, spec.elements, b, h, E, nu, rho, modes, reduction::to_string(spec.method),
                    spec.damping_ratio);
      source = text;
    }
    // The header first: it checks the name and namespace, so a bad one writes nothing.
    if (!header.empty()) reduction::write_body_header(header, body, name, ns, source);
    if (!file.empty()) reduction::save_body_file(file, body);
    if (!visual.empty()) reduction::save_visual_file(visual, mesh);
    std::printf("flexcond-reduce: %s, %d modes, %zu attachment nodes, checksum %016llx%s%s%s%s%s%s\n", name.c_str(), modes,
                body.nodes.size(), static_cast<unsigned long long>(body::body_checksum(body)),
                file.empty() ? "" : " -> ", file.c_str(), header.empty() ? "" : " -> ", header.c_str(),
                visual.empty() ? "" : " -> ", visual.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexcond-reduce: %s\n", e.what());
    return 2;
  }
  return 0;
}
