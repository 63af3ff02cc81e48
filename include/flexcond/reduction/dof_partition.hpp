#pragma once
// Split of the FE DOFs into reference (r: the clamped reference node), boundary (b: all 6 DOFs of
// every interface node, in the order given) and interior (s: the rest, ascending).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <algorithm>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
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

inline DofPartition make_partition(int num_nodes, int reference_node, const std::vector<int>& boundary_nodes) {
  if (reference_node < 0 || reference_node >= num_nodes)
    throw std::invalid_argument("flexcond: reference node " + std::to_string(reference_node) +
                                " is not a node of the model (0.." + std::to_string(num_nodes - 1) + ")");
  std::set<int> seen;
  for (int nb : boundary_nodes) {
    if (nb < 0 || nb >= num_nodes)
      throw std::invalid_argument("flexcond: boundary node " + std::to_string(nb) + " is unknown");
    if (nb == reference_node)
      throw std::invalid_argument("flexcond: boundary node " + std::to_string(nb) +
                                  " is also the reference node");
    if (!seen.insert(nb).second)
      throw std::invalid_argument("flexcond: boundary node " + std::to_string(nb) + " is listed twice");
  }
  DofPartition p;
  p.num_dofs = 6 * num_nodes;
  for (int d = 0; d < 6; ++d) p.r.push_back(6 * reference_node + d);
  for (int nb : boundary_nodes)
    for (int d = 0; d < 6; ++d) p.b.push_back(6 * nb + d);
  std::vector<char> used(p.num_dofs, 0);
  for (int i : p.r) used[i] = 1;
  for (int i : p.b) used[i] = 1;
  for (int i = 0; i < p.num_dofs; ++i)
    if (!used[i]) p.s.push_back(i);
  return p;
}

/// The blocks of a symmetric matrix in the partition's order [s, b] (reference rows dropped).
struct PartitionedMatrix {
  SparseMatrix ss, sb, bb;
};

inline PartitionedMatrix partition_matrix(const SparseMatrix& A, const DofPartition& p) {
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P = p.permutation();
  const SparseMatrix Ap = P * A * P.transpose();
  const int ns = static_cast<int>(p.s.size()), nb = static_cast<int>(p.b.size());
  PartitionedMatrix out;
  out.ss = Ap.topLeftCorner(ns, ns);
  out.sb = Ap.block(0, ns, ns, nb);
  out.bb = Ap.block(ns, ns, nb, nb);
  return out;
}

}  // namespace flexcond::reduction
