#pragma once
// The FE model of one body: the input of every reduction. Nodes carry 6 DOFs (beams, shells:
// u_x, u_y, u_z, th_x, th_y, th_z) or 3 (solids: u_x, u_y, u_z), contiguous per node.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/SparseCore>
#include <vector>

#include "flexcond/core/types.hpp"

namespace flexcond::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// M and K of a body in its body frame with the undeformed node positions.
struct FEModel {
  SparseMatrix M, K;
  std::vector<Vector3d> nodes;  ///< undeformed node positions (body frame)
  /// First DOF of each node and, last, the DOF count (size nodes + 1). Empty: 6 DOFs a node,
  /// DOF 6 k + d for node k (the beam layout).
  std::vector<int> node_dof_start;

  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
  int num_dofs() const noexcept { return node_dof_start.empty() ? 6 * num_nodes() : node_dof_start.back(); }
  /// Index of node k's first DOF (its u_x).
  int first_dof(int k) const noexcept { return node_dof_start.empty() ? 6 * k : node_dof_start[k]; }
  /// 3 (translations only) or 6.
  int dofs_at(int k) const noexcept { return node_dof_start.empty() ? 6 : node_dof_start[k + 1] - node_dof_start[k]; }
  bool has_rotations(int k) const noexcept { return dofs_at(k) == 6; }
};

}  // namespace flexcond::fem
