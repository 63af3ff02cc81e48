#pragma once
// Cholesky factorisation and substitutions for small fixed-size blocks (R <= 6 here): plain loops
// over compile-time bounds, which the compiler unrolls, instead of Eigen's blocked kernels
// (triangular_solve_matrix) that it picks for matrix right-hand sides.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "flexcond/core/types.hpp"

namespace flexcond::solvers {

namespace detail {
template <class Blk>
using ScalarOf = typename std::decay_t<Blk>::Scalar;

/// Smallest accepted pivot relative to the largest diagonal entry: 1e-14 in double (~45 eps);
/// in float 1e-14 is far below the rounding of the pivots themselves, so there it is 32 eps.
template <class S>
inline constexpr S relative_pivot_tolerance = tolerance_for<S>(1e-14, 32.0);

/// In-place lower Cholesky of a fixed R x R block. False when a pivot is not positive relative to
/// the block's scale (near-dependent rows leave a tiny positive pivot: rejected as singular);
/// then *failed_row, if given, is the row of that pivot.
/// inverse_diagonal (R entries), if given, receives 1 / L(j, j) for the substitutions that
/// multiply by it (below) instead of dividing: a division's latency is that of several
/// multiply-adds, and in a substitution every row waits for the one before.
template <int R, class Blk>
bool cholesky_in_place(Blk&& A, int* failed_row = nullptr, ScalarOf<Blk>* inverse_diagonal = nullptr) noexcept {
  using S = ScalarOf<Blk>;
  S dmax = S(0);
  for (int j = 0; j < R; ++j) dmax = std::max(dmax, S(std::abs(A(j, j))));
  for (int j = 0; j < R; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > relative_pivot_tolerance<S> * dmax)) {
      if (failed_row) *failed_row = j;
      return false;
    }
    const S l = std::sqrt(d), inv = S(1) / l;
    A(j, j) = l;
    if (inverse_diagonal) inverse_diagonal[j] = inv;
    for (int i = j + 1; i < R; ++i) {
      S s = A(i, j);
      for (int k = 0; k < j; ++k) s -= A(i, k) * A(j, k);
      A(i, j) = s * inv;
    }
  }
  return true;
}
/// y <- L^-1 y (forward substitution), L lower R x R.
template <int R, class Blk, class Vec>
void forward_substitute(const Blk& L, Vec&& y) noexcept {
  for (int i = 0; i < R; ++i) {
    ScalarOf<Vec> s = y[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * y[k];
    y[i] = s / L(i, i);
  }
}
/// x <- L^-T x (back substitution with the transpose).
template <int R, class Blk, class Vec>
void backward_substitute(const Blk& L, Vec&& x) noexcept {
  for (int i = R - 1; i >= 0; --i) {
    ScalarOf<Vec> s = x[i];
    for (int k = i + 1; k < R; ++k) s -= L(k, i) * x[k];
    x[i] = s / L(i, i);
  }
}
/// The same two with the inverse diagonal of L (cholesky_in_place's inverse_diagonal).
template <int R, class Blk, class Inv, class Vec>
void forward_substitute(const Blk& L, const Inv& inverse_diagonal, Vec&& y) noexcept {
  for (int i = 0; i < R; ++i) {
    ScalarOf<Vec> s = y[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * y[k];
    y[i] = s * inverse_diagonal[i];
  }
}
template <int R, class Blk, class Inv, class Vec>
void backward_substitute(const Blk& L, const Inv& inverse_diagonal, Vec&& x) noexcept {
  for (int i = R - 1; i >= 0; --i) {
    ScalarOf<Vec> s = x[i];
    for (int k = i + 1; k < R; ++k) s -= L(k, i) * x[k];
    x[i] = s * inverse_diagonal[i];
  }
}
/// X <- X L^-T with the inverse diagonal of L.
template <int C, int R, class Blk, class Inv, class X>
void solve_right_transpose(const Blk& L, const Inv& inverse_diagonal, X&& x) noexcept {
  for (int r = 0; r < C; ++r)
    for (int i = 0; i < R; ++i) {
      ScalarOf<X> s = x(r, i);
      for (int k = 0; k < i; ++k) s -= L(i, k) * x(r, k);
      x(r, i) = s * inverse_diagonal[i];
    }
}
/// X <- X L^-T for X with C rows: each row solved forward against L.
template <int C, int R, class Blk, class X>
void solve_right_transpose(const Blk& L, X&& x) noexcept {
  for (int r = 0; r < C; ++r)
    for (int i = 0; i < R; ++i) {
      ScalarOf<X> s = x(r, i);
      for (int k = 0; k < i; ++k) s -= L(i, k) * x(r, k);
      x(r, i) = s / L(i, i);
    }
}
}  // namespace detail

}  // namespace flexcond::solvers
