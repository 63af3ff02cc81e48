#pragma once
// One entry point for the first dynamic condensation: FE model -> orthonormal modal basis over
// all FE DOFs, ready to become a flexible body (its mode matrix Phi, omega^2, attachment rows).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Core>
#include <vector>

#include "flexcond/fem/assembly.hpp"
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

/// The first dynamic condensation of `fe` as `spec` asks: check the model, partition it, reduce
/// (normal modes, CB or ECB), orthonormalise, and spread the modes over all FE DOFs (reference
/// rows zero). Throws std::invalid_argument naming what is wrong with the input.
ModalBasis reduce(const fem::FEModel& fe, const ReductionSpec& spec);

}  // namespace flexcond::reduction
