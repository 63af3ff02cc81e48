#pragma once
// Regularity test of a dense LU factorisation, shared by the two dense solvers.
#include <Eigen/LU>

#include "flexcond/solvers/small_cholesky.hpp"

namespace flexcond::solvers::detail {

/// Smallest LU pivot relative to the largest: below ~eps the system is numerically singular
/// (the same relative tolerance as the block Cholesky pivots).
template <class S>
bool lu_is_regular(const Eigen::PartialPivLU<MatrixX<S>>& lu) noexcept {
  const S dmax = lu.matrixLU().diagonal().cwiseAbs().maxCoeff();
  const S dmin = lu.matrixLU().diagonal().cwiseAbs().minCoeff();
  return dmax > S(0) && dmin > relative_pivot_tolerance<S> * dmax;
}

}  // namespace flexcond::solvers::detail
