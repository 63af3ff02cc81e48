#pragma once
// Flop estimates of the step's kernels (a multiply-add counts 2), from the operation counts of
// the code with n modes and R joint rows per body, r rows per joint. Estimates, not measurements:
// they turn a time into an achieved GFLOP/s and show how each kernel's work grows.
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/solvers/conventional_sparse.hpp"

#include <cstdint>
#include <vector>

namespace flexcond::bench {

/// system::evaluate: inertia blocks and their rates (O(n^2) from the J2 invariants), quadratic
/// velocity forces, gravity, and the joints' node kinematics (O(n) per row).
template <class SceneT>
double evaluate_flops() {
  double f = 0.0;
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const double n = SceneT::nm[b];
    f += 60.0 * n * n + 160.0 * n + 600.0;
  }
  for (int j = 0; j < SceneT::num_joints; ++j) {
    const double n = SceneT::nm_of(SceneT::side_i[j]) + SceneT::nm_of(SceneT::side_j[j]);
    f += 40.0 * n + 400.0;
  }
  return f;
}

/// Condensation and factorisation of the structured solver (per body: M_i, its Cholesky,
/// Phi_bar, M_i^-1 Phi_bar^T and the local Schur blocks Y_p^T Y_q + N_bar (p, q), formed for the
/// attachment pairs p >= q only; per joint: the block Cholesky). Gram-form bodies (P = 6 x
/// attached joints node rows): M_i from the 3 x n rotational coupling, Phi_bar through N M_ya^T
/// (P x 6), N_bar (p, q) = Ca_p G_pq Ca_q^T from the 6 x 6 node-pair blocks, independent of n.
template <class SceneT, solvers::CondensationForm F = solvers::CondensationForm::automatic>
double structured_factor_flops() {
  double f = 0.0;
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const double n = SceneT::nm[b], R = SceneT::body_rows(b), P = 6.0 * SceneT::num_attached(b);
    double pairs = 0.0, pair_rows = 0.0;  // sums over the pairs p >= q of R_p R_q and of R_p
    const auto attached = SceneT::attached_joints(b);
    for (int k = 0; k < SceneT::num_attached(b); ++k)
      for (int l = 0; l <= k; ++l) {
        const double rk = SceneT::rows[static_cast<std::size_t>(attached[static_cast<std::size_t>(k)])];
        const double rl = SceneT::rows[static_cast<std::size_t>(attached[static_cast<std::size_t>(l)])];
        pairs += rk * rl;
        pair_rows += rk;
      }
    if (solvers::takes_gram(SceneT::nm[b], SceneT::num_attached(b), F))
      f += 36.0 * n + 6.0 * P * n + 18.0 * P + 72.0 * R + 72.0 * pair_rows + 12.0 * pairs + 72.0 * R + 12.0 * pairs + 150.0;
    else
      f += 72.0 * n + 12.0 * R * n + 2.0 * pairs * n + 72.0 * R + 12.0 * pairs + 150.0;
  }
  for (int j = 0; j < SceneT::num_joints; ++j) {
    const double r = SceneT::rows[j];
    f += 3.0 * r * r * r;
  }
  return f;
}

template <class SceneT, solvers::CondensationForm F = solvers::CondensationForm::automatic>
double structured_substitute_flops() {
  double f = 0.0;
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const double n = SceneT::nm[b], R = SceneT::body_rows(b), P = 6.0 * SceneT::num_attached(b);
    if (solvers::takes_gram(SceneT::nm[b], SceneT::num_attached(b), F))
      f += 24.0 * n + 4.0 * P * n + 48.0 * R + 150.0;
    else
      f += 24.0 * n + 4.0 * R * n + 24.0 * R + 150.0;
  }
  for (int j = 0; j < SceneT::num_joints; ++j) {
    const double r = SceneT::rows[j];
    f += 6.0 * r * r;
  }
  return f;
}

template <class SceneT>
double factor_flops() { return structured_factor_flops<SceneT>(); }
template <class SceneT>
double substitute_flops() { return structured_substitute_flops<SceneT>(); }

/// Flops of one sparse LU factor + substitute of A in the orderings of `lu` (Eigen::SparseLU after
/// a factorisation: it factors P_r A P_c^-1 with P_c = colsPermutation(), SparseLU.h), counted by a symbolic elimination of the permuted pattern:
/// column k of L with c_k entries below the diagonal and row k of U with r_k right of it cost c_k
/// divisions and 2 c_k r_k for the update; the substitutions 2 (nnz(L) + nnz(U)). The supernodal
/// code does this arithmetic (and some on explicit zeros inside its supernodes): a lower bound.
template <class SparseMatrixT, class LU>
double sparse_lu_flops(const SparseMatrixT& A, const LU& lu) {
  using Pattern = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  const Pattern P = A.template cast<double>();
  const Pattern B = (lu.rowsPermutation() * P) * lu.colsPermutation().inverse();
  const int m = static_cast<int>(B.rows()), words = (m + 63) / 64;
  std::vector<std::uint64_t> bits(static_cast<std::size_t>(m) * words, 0);
  auto row = [&](int i) { return bits.data() + static_cast<std::size_t>(i) * words; };
  auto test = [&](int i, int j) { return (row(i)[j / 64] >> (j % 64)) & 1u; };
  for (int c = 0; c < B.outerSize(); ++c)
    for (Pattern::InnerIterator it(B, c); it; ++it) row(static_cast<int>(it.row()))[c / 64] |= std::uint64_t(1) << (c % 64);
  double flops = 0.0, nnz = 0.0;
  for (int k = 0; k < m; ++k) {
    double r = 0.0;
    for (int j = k + 1; j < m; ++j) r += static_cast<double>(test(k, j));
    double c = 0.0;
    for (int i = k + 1; i < m; ++i)
      if (test(i, k)) {
        ++c;
        for (int w = 0; w < words; ++w) row(i)[w] |= row(k)[w];  // fill of row i by row k
      }
    flops += c + 2.0 * c * r;
    nnz += c + r + 1.0;
  }
  return flops + 2.0 * nnz;
}

/// One factor + substitute of solver S: dense LU (2/3 m^3 + 2 m^2) for the dense ones; 0 for the
/// sparse LU, whose count depends on its orderings (sparse_lu_flops, after a factorisation).
template <class SceneT, class S>
double solve_flops() {
  if constexpr (std::is_same_v<S, solvers::ConventionalSparse<SceneT>>) {
    return 0.0;
  } else if constexpr (std::is_same_v<S, solvers::Conventional<SceneT>>) {
    const double m = SceneT::nv + SceneT::nc;
    return 2.0 / 3.0 * m * m * m + 2.0 * m * m;
  } else if constexpr (std::is_same_v<S, solvers::CondensedDense<SceneT>>) {
    const double m = 6.0 * SceneT::num_bodies + SceneT::nc;
    return structured_factor_flops<SceneT>() + 2.0 / 3.0 * m * m * m + 2.0 * m * m;
  } else {
    return structured_factor_flops<SceneT>() + structured_substitute_flops<SceneT>();
  }
}

}  // namespace flexcond::bench
