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
  // First A = U D U^T (U unit lower), whose pivots wait for one division each, not for a square
  // root and a division: below the diagonal A keeps w_ij = u_ij d_j, u holds u_ij.
  S u[R][R];
  S inv_d[R];
  for (int j = 0; j < R; ++j) {
    S d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * u[j][k];
    if (!(d > relative_pivot_tolerance<S> * dmax)) {
      if (failed_row) *failed_row = j;
      return false;
    }
    A(j, j) = d;
    inv_d[j] = S(1) / d;
    for (int i = j + 1; i < R; ++i) {
      S s = A(i, j);
      for (int k = 0; k < j; ++k) s -= A(i, k) * u[j][k];
      A(i, j) = s;
      u[i][j] = s * inv_d[j];
    }
  }
  // Then L = U D^1/2: L_ij = w_ij / sqrt(d_j), the square roots independent of each other.
  for (int j = 0; j < R; ++j) {
    const S l = std::sqrt(A(j, j)), inv = l * inv_d[j];
    A(j, j) = l;
    if (inverse_diagonal) inverse_diagonal[j] = inv;
    for (int i = j + 1; i < R; ++i) A(i, j) *= inv;
  }
  return true;
}
/// The substitutions finish each row with `finish(i, s)`: s / L(i, i), or s times the inverse
/// diagonal that cholesky_in_place can keep (the overloads below), one loop for both.
/// y <- L^-1 y (forward substitution), L lower R x R.
template <int R, class Blk, class Vec, class Finish>
void forward_substitute_with(const Blk& L, Vec&& y, const Finish& finish) noexcept {
  for (int i = 0; i < R; ++i) {
    ScalarOf<Vec> s = y[i];
    for (int k = 0; k < i; ++k) s -= L(i, k) * y[k];
    y[i] = finish(i, s);
  }
}
/// x <- L^-T x (back substitution with the transpose).
template <int R, class Blk, class Vec, class Finish>
void backward_substitute_with(const Blk& L, Vec&& x, const Finish& finish) noexcept {
  for (int i = R - 1; i >= 0; --i) {
    ScalarOf<Vec> s = x[i];
    for (int k = i + 1; k < R; ++k) s -= L(k, i) * x[k];
    x[i] = finish(i, s);
  }
}
/// X <- X L^-T for X with C rows: each row solved forward against L.
template <int C, int R, class Blk, class X, class Finish>
void solve_right_transpose_with(const Blk& L, X&& x, const Finish& finish) noexcept {
  for (int r = 0; r < C; ++r)
    for (int i = 0; i < R; ++i) {
      ScalarOf<X> s = x(r, i);
      for (int k = 0; k < i; ++k) s -= L(i, k) * x(r, k);
      x(r, i) = finish(i, s);
    }
}

/// Dividing by the diagonal of L.
template <int R, class Blk, class Vec>
void forward_substitute(const Blk& L, Vec&& y) noexcept {
  forward_substitute_with<R>(L, y, [&](int i, ScalarOf<Vec> s) { return s / L(i, i); });
}
template <int R, class Blk, class Vec>
void backward_substitute(const Blk& L, Vec&& x) noexcept {
  backward_substitute_with<R>(L, x, [&](int i, ScalarOf<Vec> s) { return s / L(i, i); });
}
template <int C, int R, class Blk, class X>
void solve_right_transpose(const Blk& L, X&& x) noexcept {
  solve_right_transpose_with<C, R>(L, x, [&](int i, ScalarOf<X> s) { return s / L(i, i); });
}
/// Multiplying by its inverse diagonal (cholesky_in_place's inverse_diagonal).
template <int R, class Blk, class Inv, class Vec>
void forward_substitute(const Blk& L, const Inv& inverse_diagonal, Vec&& y) noexcept {
  forward_substitute_with<R>(L, y, [&](int i, ScalarOf<Vec> s) { return s * inverse_diagonal[i]; });
}
template <int R, class Blk, class Inv, class Vec>
void backward_substitute(const Blk& L, const Inv& inverse_diagonal, Vec&& x) noexcept {
  backward_substitute_with<R>(L, x, [&](int i, ScalarOf<Vec> s) { return s * inverse_diagonal[i]; });
}
template <int C, int R, class Blk, class Inv, class X>
void solve_right_transpose(const Blk& L, const Inv& inverse_diagonal, X&& x) noexcept {
  solve_right_transpose_with<C, R>(L, x, [&](int i, ScalarOf<X> s) { return s * inverse_diagonal[i]; });
}
}  // namespace detail

}  // namespace flexcond::solvers
