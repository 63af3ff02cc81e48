// The first dynamic condensation (declared in flexcond/reduction/modal_basis.hpp).
#include "flexcond/reduction/modal_basis.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "craig_bampton.hpp"
#include "flexcond/reduction/dof_partition.hpp"
#include "flexcond/reduction/fe_checks.hpp"
#include "flexcond/reduction/interface_coupling.hpp"
#include "mode_canonicalization.hpp"

namespace flexcond::reduction {

namespace {
/// CB/ECB/normal modes of (M, K) in partition `part`, orthonormalised; rows in the DOF order of
/// M and K (reference rows zero), canonical signs.
ModalBasis reduce_partitioned(const SparseMatrix& Mf, const SparseMatrix& Kf, const DofPartition& part,
                              const ReductionSpec& spec) {
  const int ns = static_cast<int>(part.s.size());
  if (spec.kept_modes < 0)
    throw std::invalid_argument("flexcond: kept_modes must be >= 0");
  const int limit = spec.method == Method::normal_modes ? ns + static_cast<int>(part.b.size()) : ns;
  if (spec.kept_modes > limit)
    throw std::invalid_argument("flexcond: kept_modes = " + std::to_string(spec.kept_modes) +
                                " exceeds the " + std::to_string(limit) + " interior DOFs");
  const PartitionedMatrix M = partition_matrix(Mf, part), K = partition_matrix(Kf, part);
  check_stiffness_definite(Kf, part);
  const ReducedModel red =
      spec.method == Method::normal_modes
          ? normal_modes(M, K, spec.kept_modes, spec.solver)
          : craig_bampton(M, K, spec.kept_modes, spec.method == Method::enhanced_craig_bampton, spec.solver);
  const OrthonormalBasis ob = orthonormalize(red.M_bar, red.K_bar, spec.orthonormalization);

  ModalBasis out;
  out.report = ob.report;
  out.omega2 = ob.omega2;
  const Eigen::MatrixXd TX = red.T * ob.X;  // rows in partition order [s; b]
  out.Phi = Eigen::MatrixXd::Zero(part.num_dofs, TX.cols());
  for (int i = 0; i < ns; ++i) out.Phi.row(part.s[i]) = TX.row(i);
  for (std::size_t i = 0; i < part.b.size(); ++i) out.Phi.row(part.b[i]) = TX.row(ns + static_cast<int>(i));
  canonicalize_modes(out.Phi, out.omega2);
  return out;
}

std::vector<int> node_dofs(const fem::FEModel& fe, int node, const char* role) {
  if (node < 0 || node >= fe.num_nodes())
    throw std::invalid_argument(std::string("flexcond: ") + role + " node " + std::to_string(node) +
                                " is not a node of the model (0.." + std::to_string(fe.num_nodes() - 1) + ")");
  if (!fe.has_rotations(node))
    throw std::invalid_argument(std::string("flexcond: ") + role + " node " + std::to_string(node) +
                                " has no rotational DOFs; tie a solid's nodes to an interface point instead");
  std::vector<int> d(6);
  for (int i = 0; i < 6; ++i) d[i] = fe.first_dof(node) + i;
  return d;
}
}  // namespace

ModalBasis reduce(const fem::FEModel& fe, const ReductionSpec& spec) {
  check_fe_model(fe);
  if (fe.node_dof_start.empty()) {
    const DofPartition part = make_partition(fe.num_nodes(), spec.reference_node, spec.boundary_nodes);
    return reduce_partitioned(fe.M, fe.K, part, spec);
  }
  std::vector<int> r = node_dofs(fe, spec.reference_node, "reference"), b;
  for (int nb : spec.boundary_nodes) {
    if (nb == spec.reference_node)
      throw std::invalid_argument("flexcond: boundary node " + std::to_string(nb) + " is also the reference node");
    const std::vector<int> d = node_dofs(fe, nb, "boundary");
    if (std::find(b.begin(), b.end(), d[0]) != b.end())
      throw std::invalid_argument("flexcond: boundary node " + std::to_string(nb) + " is listed twice");
    b.insert(b.end(), d.begin(), d.end());
  }
  return reduce_partitioned(fe.M, fe.K, make_dof_partition(fe.num_dofs(), std::move(r), std::move(b)), spec);
}

ModalBasis reduce(const fem::FEModel& fe, const std::vector<fem::InterfacePoint>& points, const ReductionSpec& spec) {
  check_fe_model(fe);
  check_free_body(fe);
  const int np = static_cast<int>(points.size());
  auto point_dofs = [&](int p, const char* role, const CoupledCoordinates& c) {
    if (p < 0 || p >= np)
      throw std::invalid_argument(std::string("flexcond: ") + role + " point " + std::to_string(p) +
                                  " is not one of the " + std::to_string(np) + " interface points");
    std::vector<int> d(6);
    for (int i = 0; i < 6; ++i) d[i] = c.point_first[p] + i;
    return d;
  };
  const CoupledCoordinates c = couple(fe, points);
  std::vector<int> r = point_dofs(spec.reference_node, "reference", c), b;
  std::vector<char> used(np, 0);
  used[spec.reference_node] = 1;
  for (int p : spec.boundary_nodes) {
    const std::vector<int> d = point_dofs(p, "boundary", c);
    if (used[p])
      throw std::invalid_argument("flexcond: boundary point " + std::to_string(p) +
                                  (p == spec.reference_node ? " is also the reference point" : " is listed twice"));
    used[p] = 1;
    b.insert(b.end(), d.begin(), d.end());
  }
  const SparseMatrix Tt = c.T.transpose();
  const SparseMatrix Mq = Tt * fe.M * c.T, Kq = Tt * fe.K * c.T;
  const DofPartition part = make_dof_partition(c.num_coordinates(), std::move(r), std::move(b));
  ModalBasis q = reduce_partitioned(Mq, Kq, part, spec);
  ModalBasis out;
  out.report = q.report;
  out.omega2 = q.omega2;
  out.Phi = c.T * q.Phi;
  for (int p = 0; p < np; ++p)
    out.points.push_back({points[p].name, c.positions[p], q.Phi.middleRows<6>(c.point_first[p])});
  return out;
}

}  // namespace flexcond::reduction
