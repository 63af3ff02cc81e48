// Imported FE bodies (declared in flexcond/import/fe_part.hpp).
#include "flexcond/import/fe_part.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "flexcond/reduction/fe_checks.hpp"
#include "line_reader.hpp"

namespace flexcond::import {

int FEPart::find(int label) const noexcept {
  const auto it = std::lower_bound(labels.begin(), labels.end(), label);  // labels ascend (make_part)
  return it != labels.end() && *it == label ? static_cast<int>(it - labels.begin()) : -1;
}

int FEPart::node(int label) const {
  const int k = find(label);
  if (k < 0)
    throw std::invalid_argument("flexcond: " + source + ": node " + std::to_string(label) +
                                " has no DOFs in the matrices (not a node of the meshed body)");
  return k;
}

std::vector<int> FEPart::nodes_of(const std::string& name) const {
  const auto it = node_sets.find(detail::upper(name));
  if (it == node_sets.end()) {
    std::string known;
    for (const auto& [n, s] : node_sets) {
      if (!known.empty()) known += ", ";
      known += n;
    }
    throw std::invalid_argument("flexcond: " + source + ": no node set '" + name + "' (sets: " +
                                (known.empty() ? "none" : known) + ")");
  }
  // A deck may list a node twice in a set (NSET= on *NODE and *NSET, overlapping GENERATE): once.
  std::vector<int> out;
  std::vector<char> seen(labels.size(), 0);
  for (int label : it->second) {
    const int k = find(label);
    if (k < 0)
      throw std::invalid_argument("flexcond: " + source + ": node " + std::to_string(label) + " of set '" + name +
                                  "' has no DOFs in the matrices");
    if (!seen[static_cast<std::size_t>(k)]) out.push_back(k);
    seen[static_cast<std::size_t>(k)] = 1;
  }
  return out;
}

fem::InterfacePoint FEPart::point(const std::string& name, fem::Coupling coupling) const {
  fem::InterfacePoint p;
  p.name = name;
  p.nodes = nodes_of(name);
  p.coupling = coupling;
  return p;
}

FEPart make_part(const fem::SparseMatrix& M, const fem::SparseMatrix& K,
                 const std::vector<std::pair<int, int>>& row_dofs, const std::map<int, Vector3d>& coordinates,
                 std::map<std::string, std::vector<int>> node_sets, const std::string& source) {
  const int n = static_cast<int>(row_dofs.size());
  auto fail = [&](const std::string& what) { throw std::invalid_argument("flexcond: " + source + ": " + what); };
  if (M.rows() != n || M.cols() != n || K.rows() != n || K.cols() != n)
    fail("the matrices are " + std::to_string(K.rows()) + "x" + std::to_string(K.cols()) + " (K) and " +
         std::to_string(M.rows()) + "x" + std::to_string(M.cols()) + " (M) but the DOF map has " +
         std::to_string(n) + " rows");
  std::map<int, std::set<int>> dofs;  // label -> DOFs 1..6
  for (const auto& [label, d] : row_dofs) {
    if (d < 1 || d > 6) fail("node " + std::to_string(label) + ": DOF " + std::to_string(d) + " is not one of 1..6");
    if (!dofs[label].insert(d).second)
      fail("node " + std::to_string(label) + " DOF " + std::to_string(d) + " is listed twice in the DOF map");
  }
  FEPart part;
  part.source = source;
  part.node_sets = std::move(node_sets);
  part.fe.node_dof_start.push_back(0);
  std::map<int, int> index;
  for (const auto& [label, set] : dofs) {
    const int count = static_cast<int>(set.size());
    const bool ok = (count == 3 || count == 6) && *set.begin() == 1 && *set.rbegin() == count;
    if (!ok) {
      std::string list;
      for (int d : set) {
        if (!list.empty()) list += ',';
        list += std::to_string(d);
      }
      fail("node " + std::to_string(label) + " has DOFs " + list +
           "; a node needs 1-3 (solid) or 1-6 (beam, shell), all free: export the free body's matrices");
    }
    const auto c = coordinates.find(label);
    if (c == coordinates.end()) fail("node " + std::to_string(label) + " has DOFs but no coordinates");
    index[label] = part.fe.num_nodes();
    part.labels.push_back(label);
    part.fe.nodes.push_back(c->second);
    part.fe.node_dof_start.push_back(part.fe.node_dof_start.back() + count);
  }
  Eigen::VectorXi to(n);
  for (int i = 0; i < n; ++i) to[i] = part.fe.first_dof(index[row_dofs[i].first]) + row_dofs[i].second - 1;
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P(to);
  part.fe.M = P * M * P.transpose();
  part.fe.K = P * K * P.transpose();
  try {
    reduction::check_fe_model(part.fe);
    reduction::check_free_body(part.fe);
  } catch (const std::invalid_argument& e) {
    std::string what = e.what();
    if (what.rfind("flexcond: ", 0) == 0) what = what.substr(10);
    fail(what);
  }
  return part;
}

}  // namespace flexcond::import
