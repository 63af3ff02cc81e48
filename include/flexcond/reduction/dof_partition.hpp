#pragma once
// Split of the FE DOFs into reference (r: the clamped reference node), boundary (b: all 6 DOFs of
// every interface node, in the order given) and interior (s: the rest, ascending).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Core>
#include <vector>

#include "flexcond/reduction/fe_checks.hpp"

namespace flexcond::reduction {

struct DofPartition {
  std::vector<int> r, b, s;
  int num_dofs = 0;

  /// Permutation matrix P with (P x) = [x_s; x_b; x_r].
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation() const {
    Eigen::VectorXi idx(num_dofs);
    int k = 0;
    for (int i : s) idx[i] = k++;
    for (int i : b) idx[i] = k++;
    for (int i : r) idx[i] = k++;
    return Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>(idx);
  }
};

/// The partition of a model with num_nodes nodes of 6 DOFs; throws std::invalid_argument for an
/// unknown, repeated or reference boundary node.
DofPartition make_partition(int num_nodes, int reference_node, const std::vector<int>& boundary_nodes);

/// The partition by DOF: r and b as given (disjoint, in range), s the rest ascending.
DofPartition make_dof_partition(int num_dofs, std::vector<int> r, std::vector<int> b);

/// The blocks of a symmetric matrix in the partition's order [s, b] (reference rows dropped).
struct PartitionedMatrix {
  SparseMatrix ss, sb, bb;
};

PartitionedMatrix partition_matrix(const SparseMatrix& A, const DofPartition& p);

}  // namespace flexcond::reduction
