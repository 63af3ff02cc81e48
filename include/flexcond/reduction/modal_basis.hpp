#pragma once
// One entry point for the first dynamic condensation: FE model -> orthonormal modal basis over
// all FE DOFs, ready to become a flexible body (its mode matrix Phi, omega^2, attachment rows).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Core>
#include <string>
#include <vector>

#include "flexcond/fem/fe_model.hpp"
#include "flexcond/fem/interface_point.hpp"
#include "flexcond/reduction/method.hpp"
#include "flexcond/reduction/orthonormalize.hpp"

namespace flexcond::reduction {

/// With interface points, reference_node and boundary_nodes are indices into the points.
struct ReductionSpec {
  Method method = Method::enhanced_craig_bampton;
  int reference_node = 0;            ///< clamped to the body frame (a node with 6 DOFs, or a point)
  std::vector<int> boundary_nodes;   ///< joint and load points (all 6 DOFs each)
  int kept_modes = 4;                ///< fixed-interface (CB/ECB) or normal modes kept
  EigenSolver solver = EigenSolver::automatic;
  OrthonormalizationOptions orthonormalization{};
};

/// An interface point of the basis: its position and the rows [Phi_p; Psi_p] of its motion.
struct PointModes {
  std::string name;
  Vector3d position = Vector3d::Zero();
  Eigen::Matrix<double, 6, Eigen::Dynamic> rows;
};

struct ModalBasis {
  Eigen::MatrixXd Phi;     ///< n_dof x n mode matrix, Phi^T M Phi = I
  Eigen::VectorXd omega2;  ///< Phi^T K Phi = diag(omega2), ascending
  OrthonormalizationReport report;
  std::vector<PointModes> points;  ///< the interface points the basis was reduced with
  int num_modes() const noexcept { return static_cast<int>(omega2.size()); }
  /// Natural frequencies omega = sqrt(omega^2) in rad/s (clamped at zero for round-off).
  Eigen::VectorXd omega() const { return omega2.cwiseMax(0.0).cwiseSqrt(); }
  Eigen::VectorXd frequencies_hz() const { return omega() / (2.0 * 3.14159265358979323846); }
};

/// The first dynamic condensation of `fe` as `spec` asks: check the model, partition it, reduce
/// (normal modes, CB or ECB), orthonormalise, and spread the modes over all FE DOFs (reference
/// rows zero). Throws std::invalid_argument naming what is wrong with the input.
ModalBasis reduce(const fem::FEModel& fe, const ReductionSpec& spec);

/// The same with interface points (reduction/interface_coupling.hpp): spec.reference_node and
/// spec.boundary_nodes index `points`; the other points are output points, interior to the
/// reduction. Phi spans the FE DOFs (u = T q) and `points` holds every point's rows. The model
/// must be a free body (K leaves the six rigid motions free).
ModalBasis reduce(const fem::FEModel& fe, const std::vector<fem::InterfacePoint>& points, const ReductionSpec& spec);

}  // namespace flexcond::reduction
