#pragma once
// A body as an FE code describes it: the FE model in flexcond's DOF layout, the FE code's node
// numbers (labels) and its named node sets. What the importers (import/calculix.hpp,
// import/matrix_market.hpp) return and what interface points are made from.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "flexcond/fem/fe_model.hpp"
#include "flexcond/fem/interface_point.hpp"

namespace flexcond::import {

struct FEPart {
  fem::FEModel fe;                                   ///< nodes ascending by label, DOFs contiguous per node
  std::vector<int> labels;                           ///< the FE code's number of each node
  std::map<std::string, std::vector<int>> node_sets; ///< upper-case name -> labels, as the input lists them
  std::string source;                                ///< what it was read from (for messages)
  /// The mesh's cells for drawing (output::CellType, node indices), and the elements of types
  /// that cannot be drawn.
  std::vector<std::uint8_t> cell_types;
  std::vector<int> cell_nodes;
  int undrawn_elements = 0;

  /// The index of the node numbered `label`, or -1 when it has no DOFs.
  int find(int label) const noexcept;
  /// The index of the node numbered `label`; throws std::invalid_argument when it has no DOFs.
  int node(int label) const;
  /// The node indices of set `name` (any case); throws naming the set and the known ones, or a
  /// member without DOFs.
  std::vector<int> nodes_of(const std::string& name) const;
  /// An interface point over set `name`, named after it.
  fem::InterfacePoint point(const std::string& name, fem::Coupling coupling = fem::Coupling::rigid) const;
};

/// The part of (M, K) given by rows numbered (node label, DOF 1..6) and node coordinates: nodes
/// sorted by label, each with DOFs 1-3 or 1-6, rows reordered to match. Checks the matrices
/// (symmetric, M positive definite) and that K is a free body's; errors start with `source`.
FEPart make_part(const fem::SparseMatrix& M, const fem::SparseMatrix& K,
                 const std::vector<std::pair<int, int>>& row_dofs, const std::map<int, Vector3d>& coordinates,
                 std::map<std::string, std::vector<int>> node_sets, const std::string& source);

}  // namespace flexcond::import
