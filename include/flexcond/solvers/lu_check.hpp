#pragma once
// Regularity test of a dense LU factorisation, shared by the two dense solvers.
#include <Eigen/LU>

namespace flexcond::solvers::detail {

/// Smallest LU pivot relative to the largest: below ~eps the system is numerically singular.
inline bool lu_is_regular(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) noexcept {
  const double dmax = lu.matrixLU().diagonal().cwiseAbs().maxCoeff();
  const double dmin = lu.matrixLU().diagonal().cwiseAbs().minCoeff();
  return dmax > 0.0 && dmin > 1e-14 * dmax;
}

}  // namespace flexcond::solvers::detail
