// DOF partition (declared in flexcond/reduction/dof_partition.hpp).
#include "flexcond/reduction/dof_partition.hpp"

#include <set>
#include <stdexcept>
#include <string>

namespace flexcond::reduction {

DofPartition make_partition(int num_nodes, int reference_node, const std::vector<int>& boundary_nodes) {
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

PartitionedMatrix partition_matrix(const SparseMatrix& A, const DofPartition& p) {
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
