#pragma once
// Orthonormalisation of a reduced basis (theory brief section 4): eigen-solve of (K_bar, M_bar)
// so the final modes have M_aa = I and K_aa = diag(omega^2), ascending.
//
// Near-dependent basis vectors make M_bar (and K_bar) nearly singular. They are found by a
// pivoted LDL^T of the unit-diagonal scaled M_bar (largest remaining pivot first), and the
// dependent columns are dropped, not mixed, so the remaining columns keep their accuracy.
// The eigen-solve is done in inverse form (M_bar, K_bar) so the low modes, the ones that
// matter, are accurate relative to their own size although omega^2 spans 10 decades; a
// Gram-Schmidt pass in M_bar (low modes first) then restores exact M-orthonormality.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Core>

namespace flexcond::reduction {

enum class DependencePolicy { remove, reject };

struct OrthonormalizationOptions {
  double dependence_tol = 1e-10;  ///< pivots of the scaled M_bar below this count as dependent
  DependencePolicy policy = DependencePolicy::remove;
  int max_modes = -1;             ///< keep only the lowest n (-1: all)
};

struct OrthonormalizationReport {
  double mass_condition = 1.0;  ///< condition number of the unit-diagonal scaled M_bar
  int removed = 0;              ///< near-dependent directions removed
  int truncated = 0;            ///< highest modes dropped by max_modes
};

struct OrthonormalBasis {
  Eigen::MatrixXd X;        ///< reduced eigenvectors: X^T M_bar X = I (rows: all reduced coordinates)
  Eigen::VectorXd omega2;   ///< X^T K_bar X = diag(omega2), ascending
  OrthonormalizationReport report;
};

/// The orthonormal modes of (K_bar, M_bar), ascending; throws std::invalid_argument for a mass
/// that is not positive, a stiffness that is not positive definite, or (policy reject) a basis
/// with near-dependent directions.
OrthonormalBasis orthonormalize(const Eigen::MatrixXd& M_bar, const Eigen::MatrixXd& K_bar,
                                const OrthonormalizationOptions& opt = {});

}  // namespace flexcond::reduction
