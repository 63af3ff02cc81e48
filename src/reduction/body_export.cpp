// Writing a reduced body as a body file or a generated header (reduction/body_export.hpp).
#include "flexcond/reduction/body_export.hpp"

#include <cctype>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace flexcond::reduction {

namespace {
/// "%a": exact, and a valid C++ hexadecimal floating literal.
std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

void require_columns(long cols, int nm, const std::string& what) {
  if (cols != nm)
    throw std::invalid_argument("flexcond: reduced body field " + what + " has " + std::to_string(cols) +
                                " mode columns, the body " + std::to_string(nm));
}

bool is_identifier(const std::string& s) {
  static const char* const keywords[] = {"alignas", "alignof", "and", "asm", "auto", "bool", "break", "case", "catch",
      "char", "class", "const", "constexpr", "continue", "default", "delete", "do", "double", "else", "enum", "explicit",
      "export", "extern", "false", "float", "for", "friend", "goto", "if", "inline", "int", "long", "namespace", "new",
      "noexcept", "not", "nullptr", "operator", "or", "private", "protected", "public", "register", "return", "short",
      "signed", "sizeof", "static", "struct", "switch", "template", "this", "throw", "true", "try", "typedef", "typename",
      "union", "unsigned", "using", "virtual", "void", "volatile", "while"};
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  for (const char* k : keywords)
    if (s == k) return false;
  return true;
}
/// a or a::b::c, each part an identifier.
bool is_namespace(const std::string& s) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t sep = s.find("::", start);
    if (!is_identifier(s.substr(start, sep == std::string::npos ? std::string::npos : sep - start))) return false;
    if (sep == std::string::npos) return true;
    start = sep + 2;
  }
}

void write_or_throw(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("flexcond: cannot write " + path);
}
}  // namespace

void check_reduced_body(const body::ReducedBody& r) {
  const int nm = r.nm;
  if (nm < 0) throw std::invalid_argument("flexcond: reduced body has a negative mode count");
  if (nm > 0) {
    require_columns(r.M_ua.cols(), nm, "M_ua");
    require_columns(r.H0.cols(), nm, "H0");
    require_columns(static_cast<long>(r.omega2.size()), nm, "omega2");
    require_columns(static_cast<long>(r.damping.size()), nm, "damping");
    for (const auto* v : {&r.C, &r.J1})
      if (static_cast<int>(v->size()) != nm) throw std::invalid_argument("flexcond: reduced body C or J1 is not one per mode");
    if (static_cast<int>(r.J2.size()) != nm || static_cast<int>(r.H.size()) != nm)
      throw std::invalid_argument("flexcond: reduced body J2 or H is not one per mode");
    for (const body::Matrix9Xd& m : r.J2) require_columns(m.cols(), nm, "J2");
    for (const body::Matrix3Xd& m : r.H) require_columns(m.cols(), nm, "H");
    for (std::size_t k = 0; k < r.nodes.size(); ++k) {
      require_columns(r.nodes[k].Phi.cols(), nm, "Phi of node " + std::to_string(k));
      require_columns(r.nodes[k].Psi.cols(), nm, "Psi of node " + std::to_string(k));
    }
  }
  body::for_each_body_field(r, [&](const char* name, const double* p, int n) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(p[i])) throw std::invalid_argument(std::string("flexcond: reduced body field ") + name + " is not finite");
  });
}

void save_body_file(const std::string& path, const body::ReducedBody& r) {
  check_reduced_body(r);
  const int nodes = static_cast<int>(r.nodes.size());
  char checksum[24];
  std::snprintf(checksum, sizeof checksum, "%016" PRIx64, body::body_checksum(r));
  std::ostringstream out;
  out << "flexcond-body " << body::body_format_version << "\nmodes " << r.nm << "\nnodes " << nodes << "\nvalues "
      << body::body_value_count(r.nm, nodes) << "\nchecksum " << checksum << "\n";
  body::for_each_body_field(r, [&](const char* name, const double* p, int n) {
    out << name;
    for (int i = 0; i < n; ++i) out << ' ' << hex(p[i]);
    out << '\n';
  });
  out << "end\n";
  write_or_throw(path, out.str());
}

void write_body_header(const std::string& path, const body::ReducedBody& r, const std::string& name,
                       const std::string& ns, const std::string& source_text) {
  check_reduced_body(r);
  if (!is_identifier(name)) throw std::invalid_argument("flexcond: a body header's name must be a C++ identifier, got '" + name + "'");
  if (!is_namespace(ns)) throw std::invalid_argument("flexcond: a body header's namespace must be a C++ namespace name, got '" + ns + "'");
  std::string source = source_text;  // one comment line
  for (char& c : source)
    if (c == '\n' || c == '\r') c = ' ';
  const int nodes = static_cast<int>(r.nodes.size());
  char checksum[24];
  std::snprintf(checksum, sizeof checksum, "0x%016" PRIx64 "ull", body::body_checksum(r));
  std::ostringstream out;
  out << "#pragma once\n// Generated by flexcond-reduce from " << source
      << ". Do not edit: generate it again from its source.\n// " << name << ": " << r.nm << " modes, " << nodes
      << " attachment nodes (body/body_values.hpp, format " << body::body_format_version
      << "); run-time wing only.\n#include <cstdint>\n\n#include \"flexcond/body/body_values.hpp\"\n\nnamespace " << ns
      << " {\n\nstatic_assert(flexcond::body::body_format_version == " << body::body_format_version
      << ", \"flexcond: " << name << " was generated for another body format; generate it again\");\n"
      << "static_assert(" << nodes << " <= flexcond::body::max_attachment_nodes, \"flexcond: " << name << " has " << nodes
      << " attachment nodes; define FLEXCOND_MAX_ATTACHMENT_NODES higher\");\n\n"
      << "inline constexpr double " << name << "_values[] = {\n";
  body::for_each_body_field(r, [&](const char* field, const double* p, int n) {
    out << "    // " << field << "\n   ";
    for (int i = 0; i < n; ++i) out << ' ' << hex(p[i]) << ',';
    out << '\n';
  });
  out << "};\nstatic_assert(sizeof(" << name << "_values) / sizeof(double) == flexcond::body::body_value_count(" << r.nm
      << ", " << nodes << "));\ninline constexpr std::uint64_t " << name << "_checksum = " << checksum << ";\n\n"
      << "inline flexcond::body::FlexibleBodyModel<" << r.nm << ", double> " << name << "() {\n  return flexcond::body::model_from_values<"
      << r.nm << ">(" << name << "_values, " << nodes << ");\n}\n\n}  // namespace " << ns << "\n";
  write_or_throw(path, out.str());
}

}  // namespace flexcond::reduction
