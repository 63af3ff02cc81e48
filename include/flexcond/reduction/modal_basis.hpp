#pragma once
// One entry point for the first dynamic condensation: FE model -> orthonormal modal basis over
// all FE DOFs, ready to become a flexible body (its mode matrix Phi, omega^2, attachment rows).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Dense>
#include <vector>

#include "flexcond/reduction/craig_bampton.hpp"
#include "flexcond/reduction/method.hpp"
#include "flexcond/reduction/orthonormalize.hpp"

namespace flexcond::reduction {

struct ReductionSpec {
  Method method = Method::enhanced_craig_bampton;
  int reference_node = 0;            ///< clamped to the body frame
  std::vector<int> boundary_nodes;   ///< joint and load points (all 6 DOFs each)
  int kept_modes = 4;                ///< fixed-interface (CB/ECB) or normal modes kept
  EigenSolver solver = EigenSolver::automatic;
  OrthonormalizationOptions orthonormalization{};
};

struct ModalBasis {
  Eigen::MatrixXd Phi;     ///< n_dof x n mode matrix, Phi^T M Phi = I
  Eigen::VectorXd omega2;  ///< Phi^T K Phi = diag(omega2), ascending
  OrthonormalizationReport report;
  int num_modes() const noexcept { return static_cast<int>(omega2.size()); }
  /// Translational rows Phi_k (3 x n) of node k.
  Eigen::Matrix<double, 3, Eigen::Dynamic> translation_rows(int node) const { return Phi.middleRows(6 * node, 3); }
  /// Rotational rows Psi_k (3 x n) of node k.
  Eigen::Matrix<double, 3, Eigen::Dynamic> rotation_rows(int node) const { return Phi.middleRows(6 * node + 3, 3); }
  /// Natural frequencies omega = sqrt(omega^2) in rad/s (clamped at zero for round-off).
  Eigen::VectorXd omega() const { return omega2.cwiseMax(0.0).cwiseSqrt(); }
  Eigen::VectorXd frequencies_hz() const { return omega() / (2.0 * 3.14159265358979323846); }
};

inline ModalBasis reduce(const fem::FEModel& fe, const ReductionSpec& spec) {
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
