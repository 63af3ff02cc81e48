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
  std::vector<int> r, b;
  for (int d = 0; d < 6; ++d) r.push_back(6 * reference_node + d);
  for (int nb : boundary_nodes)
    for (int d = 0; d < 6; ++d) b.push_back(6 * nb + d);
  return make_dof_partition(6 * num_nodes, std::move(r), std::move(b));
}

DofPartition make_dof_partition(int num_dofs, std::vector<int> r, std::vector<int> b) {
  DofPartition p;
  p.num_dofs = num_dofs;
  p.r = std::move(r);
  p.b = std::move(b);
  std::vector<char> used(p.num_dofs, 0);
  for (const std::vector<int>* list : {&p.r, &p.b})
    for (int i : *list) {
      if (i < 0 || i >= num_dofs || used[i])
        throw std::invalid_argument("flexcond: DOF partition: DOF " + std::to_string(i) + " is out of range or repeated");
      used[i] = 1;
    }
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
