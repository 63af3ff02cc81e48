// The first dynamic condensation (declared in flexcond/reduction/modal_basis.hpp).
#include "flexcond/reduction/modal_basis.hpp"

#include <stdexcept>
#include <string>

#include "craig_bampton.hpp"
#include "flexcond/reduction/dof_partition.hpp"
#include "flexcond/reduction/fe_checks.hpp"
#include "mode_canonicalization.hpp"

namespace flexcond::reduction {

ModalBasis reduce(const fem::FEModel& fe, const ReductionSpec& spec) {
  check_fe_model(fe);
  const DofPartition part = make_partition(fe.num_nodes(), spec.reference_node, spec.boundary_nodes);
  const int ns = static_cast<int>(part.s.size());
  if (spec.kept_modes < 0)
    throw std::invalid_argument("flexcond: kept_modes must be >= 0");
  const int limit = spec.method == Method::normal_modes ? ns + static_cast<int>(part.b.size()) : ns;
  if (spec.kept_modes > limit)
    throw std::invalid_argument("flexcond: kept_modes = " + std::to_string(spec.kept_modes) +
                                " exceeds the " + std::to_string(limit) + " interior DOFs");
  const PartitionedMatrix M = partition_matrix(fe.M, part), K = partition_matrix(fe.K, part);
  check_stiffness_definite(fe.K, part);
  const ReducedModel red =
      spec.method == Method::normal_modes
          ? normal_modes(M, K, spec.kept_modes, spec.solver)
          : craig_bampton(M, K, spec.kept_modes, spec.method == Method::enhanced_craig_bampton, spec.solver);
  const OrthonormalBasis ob = orthonormalize(red.M_bar, red.K_bar, spec.orthonormalization);

  ModalBasis out;
  out.report = ob.report;
  out.omega2 = ob.omega2;
  const Eigen::MatrixXd TX = red.T * ob.X;  // rows in partition order [s; b]
  out.Phi = Eigen::MatrixXd::Zero(fe.num_dofs(), TX.cols());
  for (int i = 0; i < ns; ++i) out.Phi.row(part.s[i]) = TX.row(i);
  for (std::size_t i = 0; i < part.b.size(); ++i) out.Phi.row(part.b[i]) = TX.row(ns + static_cast<int>(i));
  canonicalize_modes(out.Phi, out.omega2);
  return out;
}

}  // namespace flexcond::reduction
