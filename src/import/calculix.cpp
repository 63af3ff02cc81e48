// CalculiX import (declared in flexcond/import/calculix.hpp).
#include "flexcond/import/calculix.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

#include "flexcond/output/visual_mesh.hpp"
#include "line_reader.hpp"

namespace flexcond::import {

namespace {
using detail::LineReader;

/// Keyword and its parameters (upper case; values as written) of a "*KEYWORD, A=B, C" line.
struct Keyword {
  std::string name;
  std::map<std::string, std::string> params;
};

Keyword parse_keyword(const std::string& line) {
  Keyword k;
  std::size_t start = 1, comma;
  bool first = true;
  do {
    comma = line.find(',', start);
    std::string item = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    if (first) {
      k.name = detail::upper(item);
      first = false;
    } else if (!item.empty()) {
      const auto eq = item.find('=');
      std::string key = detail::upper(item.substr(0, eq)), value = eq == std::string::npos ? "" : item.substr(eq + 1);
      while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
      const auto vb = value.find_first_not_of(" \t");
      k.params[key] = vb == std::string::npos ? std::string() : value.substr(vb);
    }
    start = comma + 1;
  } while (comma != std::string::npos);
  return k;
}

/// Nodes of the element types drawn (vtk_cell), 0 for the others.
std::size_t element_nodes(const std::string& type) {
  static const std::pair<const char*, std::size_t> sizes[] = {
      {"C3D4", 4},   {"C3D4H", 4},  {"C3D10", 10}, {"C3D10M", 10}, {"C3D10H", 10}, {"C3D8", 8},  {"C3D8R", 8},
      {"C3D8I", 8},  {"C3D8H", 8},  {"C3D20", 20}, {"C3D20R", 20}, {"C3D20H", 20}, {"C3D20RH", 20},
      {"S3", 3},     {"S3R", 3},    {"S4", 4},     {"S4R", 4},     {"S6", 6},      {"S8", 8},   {"S8R", 8},
      {"B31", 2},    {"B31R", 2},   {"T3D2", 2},   {"B32", 3},     {"B32R", 3},    {"T3D3", 3}};
  for (const auto& [name, n] : sizes)
    if (type == name) return n;
  return 0;
}

// The node sets of a deck name at most this many labels in all: a GENERATE range or a set copied
// into itself could otherwise ask for billions (a mistyped last label), which takes minutes and
// gigabytes before anything else is checked.
constexpr std::size_t kMaxSetLabels = 10'000'000;

/// Node set `name` with room for n more labels (`total`: the labels of every set so far, n
/// included on return), or a failure naming the line.
std::vector<int>& set_with_room(const LineReader& r, InpMesh& mesh, const std::string& name, std::size_t n,
                                std::size_t& total) {
  if (n > kMaxSetLabels - std::min(total, kMaxSetLabels))
    r.fail("node set '" + name + "' would make the node sets hold more than " + std::to_string(kMaxSetLabels) +
           " labels");
  total += n;
  return mesh.node_sets[name];
}

void read_deck(const std::string& path, InpMesh& mesh, int depth, std::size_t& set_labels) {
  if (depth > 16) throw std::invalid_argument("flexcond: " + path + ": *INCLUDE nested deeper than 16 files");
  LineReader r(path);
  std::string line;
  enum class Block { none, node, nset, nset_generate, element } block = Block::none;
  std::string set;  // the set a *NODE or *NSET block adds to
  std::string type;  // of an *ELEMENT block
  bool continued = false;  // the last element line ended with a comma
  while (r.next(line)) {
    if (line.rfind("**", 0) == 0 || line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line[0] == '*') {
      const Keyword k = parse_keyword(line);
      block = Block::none;
      set.clear();
      if (k.name == "NODE") {
        block = Block::node;
        if (k.params.count("NSET")) set = detail::upper(k.params.at("NSET"));
      } else if (k.name == "NSET") {
        if (!k.params.count("NSET") || k.params.at("NSET").empty()) r.fail("*NSET needs NSET=<name>");
        set = detail::upper(k.params.at("NSET"));
        mesh.node_sets[set];
        block = k.params.count("GENERATE") ? Block::nset_generate : Block::nset;
      } else if (k.name == "ELEMENT") {
        if (!k.params.count("TYPE") || k.params.at("TYPE").empty()) r.fail("*ELEMENT needs TYPE=<type>");
        type = detail::upper(k.params.at("TYPE"));
        block = Block::element;
        continued = false;
      } else if (k.name == "INCLUDE") {
        if (!k.params.count("INPUT") || k.params.at("INPUT").empty()) r.fail("*INCLUDE needs INPUT=<file>");
        std::filesystem::path inc = k.params.at("INPUT");
        if (inc.is_relative()) inc = std::filesystem::path(path).parent_path() / inc;
        read_deck(inc.string(), mesh, depth + 1, set_labels);
      }
      continue;
    }
    const std::vector<std::string> f = detail::fields(line, true);
    if (f.empty()) continue;
    switch (block) {
      case Block::node: {
        if (f.size() < 2 || f.size() > 4) r.fail("a *NODE line is 'label, x[, y[, z]]'");
        const int label = detail::to_int(r, f[0], "node label");
        if (label <= 0) r.fail("node label " + f[0] + " is not positive");
        Vector3d x = Vector3d::Zero();
        for (std::size_t i = 1; i < f.size(); ++i) x[static_cast<int>(i) - 1] = detail::to_double(r, f[i], "coordinate");
        if (!mesh.nodes.emplace(label, x).second) r.fail("node " + f[0] + " is defined twice");
        if (!set.empty()) set_with_room(r, mesh, set, 1, set_labels).push_back(label);
        break;
      }
      case Block::nset:
        for (const std::string& item : f) {
          if (std::isdigit(static_cast<unsigned char>(item[0])) || item[0] == '-') {
            set_with_room(r, mesh, set, 1, set_labels).push_back(detail::to_int(r, item, "node label"));
          } else {
            const auto other = mesh.node_sets.find(detail::upper(item));
            if (other == mesh.node_sets.end()) r.fail("node set '" + item + "' is not defined before its use");
            const std::vector<int> copy = other->second;
            std::vector<int>& labels = set_with_room(r, mesh, set, copy.size(), set_labels);
            labels.insert(labels.end(), copy.begin(), copy.end());
          }
        }
        break;
      case Block::nset_generate: {
        if (f.size() < 2 || f.size() > 3) r.fail("a *NSET, GENERATE line is 'first, last[, increment]'");
        const int a = detail::to_int(r, f[0], "first"), b = detail::to_int(r, f[1], "last");
        const int inc = f.size() == 3 ? detail::to_int(r, f[2], "increment") : 1;
        if (inc <= 0 || b < a) r.fail("GENERATE needs first <= last and an increment > 0");
        const std::int64_t count = (static_cast<std::int64_t>(b) - a) / inc + 1;
        std::vector<int>& labels = set_with_room(r, mesh, set, static_cast<std::size_t>(count), set_labels);
        for (std::int64_t v = a; v <= b; v += inc) labels.push_back(static_cast<int>(v));
        break;
      }
      case Block::element: {
        std::size_t first = 0;
        if (!continued) {
          mesh.elements.push_back({detail::to_int(r, f[0], "element label"), type, {}});
          first = 1;
        }
        for (std::size_t i = first; i < f.size(); ++i)
          mesh.elements.back().nodes.push_back(detail::to_int(r, f[i], "node label"));
        // An element goes on over the next line after a trailing comma, or while a type of known
        // size has fewer nodes than it needs.
        const std::size_t need = element_nodes(type), have = mesh.elements.back().nodes.size();
        if (need && have > need)
          r.fail("element " + std::to_string(mesh.elements.back().label) + " of type " + type + " has " +
                 std::to_string(have) + " nodes, " + std::to_string(need) + " expected");
        continued = (line.find_last_not_of(" \t") != std::string::npos && line[line.find_last_not_of(" \t")] == ',') ||
                    (need && have < need);
        break;
      }
      case Block::none:
        break;
    }
  }
}

/// A ccx matrix file: "row col value" a line, 1-based, upper triangle; mirrored.
fem::SparseMatrix read_ccx_matrix(const std::string& path, int n) {
  LineReader r(path);
  std::string line;
  std::vector<Eigen::Triplet<double>> t;
  while (r.next(line)) {
    const std::vector<std::string> f = detail::fields(line, false);
    if (f.empty()) continue;
    if (f.size() != 3) r.fail("a matrix line is 'row col value', got " + std::to_string(f.size()) + " fields");
    const int i = detail::to_int(r, f[0], "row"), j = detail::to_int(r, f[1], "column");
    const double v = detail::to_double(r, f[2], "value");
    if (i < 1 || j < 1 || i > n || j > n)
      r.fail("entry (" + f[0] + ", " + f[1] + ") is outside the " + std::to_string(n) + " DOFs of the .dof file");
    if (i > j) r.fail("entry (" + f[0] + ", " + f[1] + ") is below the diagonal; CalculiX writes the upper triangle");
    t.emplace_back(i - 1, j - 1, v);
    if (i != j) t.emplace_back(j - 1, i - 1, v);
  }
  fem::SparseMatrix A(n, n);
  bool repeated = false;
  A.setFromTriplets(t.begin(), t.end(), [&repeated](double a, double b) {
    repeated = true;
    return a + b;
  });
  if (repeated) throw std::invalid_argument("flexcond: " + path + ": an entry is given twice");
  return A;
}
/// VTK's cell and node order of a deck element type, or {0, {}} when VTK has no such cell.
std::pair<output::CellType, std::vector<int>> vtk_cell(const std::string& type) {
  using output::CellType;
  auto is = [&](std::initializer_list<const char*> names) {
    for (const char* n : names)
      if (type == n) return true;
    return false;
  };
  auto identity = [](int n) {
    std::vector<int> o(n);
    for (int i = 0; i < n; ++i) o[i] = i;
    return o;
  };
  if (is({"C3D4", "C3D4H"})) return {CellType::tetra, identity(4)};
  if (is({"C3D10", "C3D10M", "C3D10H"})) return {CellType::quadratic_tetra, identity(10)};
  if (is({"C3D8", "C3D8R", "C3D8I", "C3D8H"})) return {CellType::hexahedron, identity(8)};
  if (is({"C3D20", "C3D20R", "C3D20H", "C3D20RH"})) return {CellType::quadratic_hexahedron, identity(20)};
  if (is({"S3", "S3R"})) return {CellType::triangle, identity(3)};
  if (is({"S4", "S4R"})) return {CellType::quad, identity(4)};
  if (is({"S6"})) return {CellType::quadratic_triangle, identity(6)};
  if (is({"S8", "S8R"})) return {CellType::quadratic_quad, identity(8)};
  if (is({"B31", "B31R", "T3D2"})) return {CellType::line, identity(2)};
  if (is({"B32", "B32R", "T3D3"})) return {CellType::quadratic_edge, {0, 2, 1}};  // ends first, then the middle
  return {CellType::vertex, {}};
}

void add_cells(FEPart& part, const std::vector<InpElement>& elements) {
  for (const InpElement& e : elements) {
    const auto [cell, order] = vtk_cell(e.type);
    bool drawable = !order.empty() && order.size() == e.nodes.size();
    std::vector<int> idx;
    for (std::size_t i = 0; drawable && i < order.size(); ++i) {
      const int label = e.nodes[static_cast<std::size_t>(order[i])];
      const int k = part.find(label);
      drawable = k >= 0;
      if (drawable) idx.push_back(k);
    }
    if (!drawable) {
      ++part.undrawn_elements;
      continue;
    }
    part.cell_types.push_back(static_cast<std::uint8_t>(cell));
    part.cell_nodes.insert(part.cell_nodes.end(), idx.begin(), idx.end());
  }
}
}  // namespace

InpMesh read_inp_mesh(const std::string& path) {
  InpMesh mesh;
  std::size_t set_labels = 0;
  read_deck(path, mesh, 0, set_labels);
  return mesh;
}

FEPart read_calculix(const std::string& job, const std::string& inp) {
  const InpMesh mesh = read_inp_mesh(inp.empty() ? job + ".inp" : inp);
  std::vector<std::pair<int, int>> rows;
  {
    LineReader r(job + ".dof");
    std::string line;
    while (r.next(line)) {
      const std::vector<std::string> f = detail::fields(line, false);
      if (f.empty()) continue;
      const auto dot = f[0].find('.');
      if (f.size() != 1 || dot == std::string::npos) r.fail("a .dof line is 'node.dof', got '" + line + "'");
      const int node = detail::to_int(r, f[0].substr(0, dot), "node");
      const int dof = detail::to_int(r, f[0].substr(dot + 1), "DOF");
      if (mesh.nodes.find(node) == mesh.nodes.end()) r.fail("node " + std::to_string(node) + " is not in the input deck");
      rows.emplace_back(node, dof);
    }
    if (rows.empty()) r.fail("no DOFs");
  }
  const int n = static_cast<int>(rows.size());
  const fem::SparseMatrix K = read_ccx_matrix(job + ".sti", n), M = read_ccx_matrix(job + ".mas", n);
  FEPart part = make_part(M, K, rows, mesh.nodes, mesh.node_sets, job + ".{sti,mas,dof}");
  add_cells(part, mesh.elements);
  return part;
}

}  // namespace flexcond::import
