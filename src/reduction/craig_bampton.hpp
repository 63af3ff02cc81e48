#pragma once
// Internal to flexcond::setup (not installed).
// Craig-Bampton reduction and its Enhanced (ECB, Kim & Lee 2015) dynamic correction: the first
// dynamic condensation, residual fixed-interface modes condensed into the kept coordinates
// u_bar = [q_d; u_b] (N_d kept fixed-interface modes, N_b boundary DOFs).
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "flexcond/reduction/dof_partition.hpp"
#include "interior_modes.hpp"

namespace flexcond::reduction {

/// Reduced model: M_bar, K_bar (N_d+N_b square) and the basis T over the interior and boundary
/// DOFs in partition order [s; b] (reference rows are zero and not stored).
struct ReducedModel {
  Eigen::MatrixXd M_bar, K_bar, T;
};

namespace detail {
inline Eigen::MatrixXd symmetrized(const Eigen::MatrixXd& A) { return 0.5 * (A + A.transpose()); }

inline void require_positive_definite(const StiffnessFactor& f) {
  if (!f.positive_definite())
    throw std::invalid_argument(
        "flexcond: stiffness matrix K is indefinite or singular on the interior DOFs "
        "(is the reference node fixing every rigid motion?)");
}
}  // namespace detail

/// The [s, b] part of a partitioned symmetric matrix as one sparse matrix.
inline SparseMatrix assemble_blocks(const PartitionedMatrix& P) {
  const int ns = static_cast<int>(P.ss.rows()), nb = static_cast<int>(P.bb.rows());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(P.ss.nonZeros() + 2 * P.sb.nonZeros() + P.bb.nonZeros());
  auto add = [&](const SparseMatrix& A, int r0, int c0, bool mirror) {
    for (int c = 0; c < A.outerSize(); ++c)
      for (SparseMatrix::InnerIterator it(A, c); it; ++it) {
        t.emplace_back(r0 + it.row(), c0 + it.col(), it.value());
        if (mirror) t.emplace_back(c0 + it.col(), r0 + it.row(), it.value());
      }
  };
  add(P.ss, 0, 0, false);
  add(P.sb, 0, ns, true);
  add(P.bb, ns, ns, false);
  SparseMatrix A(ns + nb, ns + nb);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

/// K must be positive semidefinite with every rigid motion fixed by the reference node: its
/// block without the reference DOFs positive definite, and the reference node's condensed
/// stiffness K_rr - K_rf K_ff^-1 K_fr positive semidefinite (zero for a free body).
inline void check_stiffness_definite(const SparseMatrix& K, const DofPartition& p) {
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P = p.permutation();
  const SparseMatrix Kp = P * K * P.transpose();
  const int nf = p.num_dofs - 6;
  const SparseMatrix K_ff = Kp.topLeftCorner(nf, nf);
  const StiffnessFactor f(K_ff);
  if (!f.positive_definite())
    throw std::invalid_argument(
        "flexcond: stiffness matrix K is indefinite or singular without the reference DOFs "
        "(is the reference node fixing every rigid motion?)");
  const Eigen::MatrixXd K_fr = Eigen::MatrixXd(Kp.block(0, nf, nf, 6));
  const Eigen::Matrix<double, 6, 6> S = Eigen::MatrixXd(Kp.bottomRightCorner(6, 6)) - K_fr.transpose() * f.solve(K_fr);
  const double scale = Kp.bottomRightCorner(6, 6).norm();
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(0.5 * (S + S.transpose())).eigenvalues().minCoeff() <
      -1e-8 * scale)
    throw std::invalid_argument("flexcond: stiffness matrix K is indefinite (negative energy for a rigid motion)");
}

/// CB (enhanced = false) or ECB (enhanced = true) with k kept fixed-interface modes.
/// Theory brief sections 2-3; K_bar from the closed forms, M_bar = T^T M T.
inline ReducedModel craig_bampton(const PartitionedMatrix& M, const PartitionedMatrix& K, int k, bool enhanced,
                                  EigenSolver solver = EigenSolver::automatic) {
  using Eigen::MatrixXd;
  const int ns = static_cast<int>(K.ss.rows()), nb = static_cast<int>(K.bb.rows());
  const StiffnessFactor Kss(K.ss);
  detail::require_positive_definite(Kss);
  const Eigenpairs fixed = lowest_modes(K.ss, M.ss, Kss, k, solver);

  // Static constraint modes Psi_c = -K_ss^-1 K_sb.
  const MatrixXd K_sb = MatrixXd(K.sb);
  const MatrixXd Psi_c = -Kss.solve(K_sb);
  const MatrixXd& Phi_d = fixed.vectors;
  const MatrixXd M_tilde = M.ss * Psi_c + MatrixXd(M.sb);  // M~_sb = M_ss Psi_c + M_sb

  const int nr = k + nb;
  ReducedModel out;
  out.T = MatrixXd::Zero(ns + nb, nr);
  out.T.topLeftCorner(ns, k) = Phi_d;
  out.T.topRightCorner(ns, nb) = Psi_c;
  out.T.bottomRightCorner(nb, nb).setIdentity();
  // Stiffness in closed form: forming T^T K T would cancel K_ss Psi_c against K_sb.
  out.K_bar = MatrixXd::Zero(nr, nr);
  out.K_bar.topLeftCorner(k, k) = fixed.lambda.asDiagonal();
  out.K_bar.bottomRightCorner(nb, nb) = detail::symmetrized(MatrixXd(K.bb) + K_sb.transpose() * Psi_c);  // K^_bb
  // Mass as the explicit product: M has no such cancellation, and the body's inertia
  // invariants are later formed from Phi and the FE mass, so M_aa = I must hold for exactly
  // this product (the closed form leans on Phi_d^T M_ss F_rs = 0, true only to eigen-solve accuracy).
  const SparseMatrix M_full = assemble_blocks(M);
  out.M_bar = detail::symmetrized(out.T.transpose() * (M_full * out.T));
  // With every interior mode kept there is no residual mode to condense (F_rs = 0 exactly;
  // forming it would only add the round-off of K_ss^-1 - Phi Lambda^-1 Phi^T).
  if (!enhanced || nb == 0 || k == ns) return out;

  // Residual flexibility applied to M~_sb without residual modes: F_rs = K_ss^-1 - Phi_d Lambda_d^-1 Phi_d^T.
  const MatrixXd F_M = Kss.solve(M_tilde) - Phi_d * (fixed.lambda.cwiseInverse().asDiagonal() * (Phi_d.transpose() * M_tilde));
  // O'Callahan's eigenvalue estimate: lambda u_bar ~ M_bar0^-1 K_bar0 u_bar, boundary rows only.
  const Eigen::LDLT<MatrixXd> M0(out.M_bar);
  const MatrixXd Y = M0.solve(out.K_bar).bottomRows(nb);
  const MatrixXd A = M_tilde.transpose() * F_M;  // A = M~^T F_rs M~
  // K_bar_ECB = K_bar0 + Y^T A Y (closed form); T_ECB = T_0 + [F_rs M~_sb Y; 0].
  out.K_bar = detail::symmetrized(out.K_bar + Y.transpose() * A * Y);
  out.T.topRows(ns) += F_M * Y;
  out.M_bar = detail::symmetrized(out.T.transpose() * (M_full * out.T));
  return out;
}

/// Normal-mode reduction: the k lowest modes of the body clamped at its reference node only.
inline ReducedModel normal_modes(const PartitionedMatrix& M, const PartitionedMatrix& K, int k,
                                 EigenSolver solver = EigenSolver::automatic) {
  // Interior and boundary together form the free block.
  const SparseMatrix Kf = assemble_blocks(K), Mf = assemble_blocks(M);
  const StiffnessFactor Kff(Kf);
  detail::require_positive_definite(Kff);
  const Eigenpairs modes = lowest_modes(Kf, Mf, Kff, k, solver);
  ReducedModel out;
  out.M_bar = Eigen::MatrixXd::Identity(k, k);
  out.K_bar = modes.lambda.asDiagonal();
  out.T = modes.vectors;
  return out;
}

}  // namespace flexcond::reduction
