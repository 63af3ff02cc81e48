// Orthonormalisation of a reduced basis (declared in flexcond/reduction/orthonormalize.hpp).
#include "flexcond/reduction/orthonormalize.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexcond::reduction {

OrthonormalBasis orthonormalize(const Eigen::MatrixXd& M_bar, const Eigen::MatrixXd& K_bar,
                                       const OrthonormalizationOptions& opt) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const Eigen::Index n = M_bar.rows();
  OrthonormalBasis out;
  out.X.resize(n, 0);
  if (n == 0) return out;
  if (!M_bar.allFinite() || !K_bar.allFinite() || !(M_bar.diagonal().minCoeff() > 0.0))
    throw std::invalid_argument("flexcond: reduced mass matrix is not positive (or not finite)");

  const VectorXd s = M_bar.diagonal().cwiseSqrt().cwiseInverse();
  const MatrixXd M_hat = s.asDiagonal() * M_bar * s.asDiagonal();
  const VectorXd mh = Eigen::SelfAdjointEigenSolver<MatrixXd>(M_hat, Eigen::EigenvaluesOnly).eigenvalues();
  out.report.mass_condition =
      mh.minCoeff() > 0.0 ? mh.maxCoeff() / mh.minCoeff() : std::numeric_limits<double>::infinity();

  // Pivoted LDL^T: pivot i of P M_hat P^T is original column perm[i].
  const Eigen::LDLT<MatrixXd> ldlt(M_hat);
  // Applying the transpositions to 0..n-1 gives perm[i] = original index of pivot i (no
  // PermutationMatrix copy: GCC 12 -O3 reports a false use-after-free inside that one).
  Eigen::VectorXi perm = Eigen::VectorXi::LinSpaced(n, 0, static_cast<int>(n) - 1);
  perm = ldlt.transpositionsP() * perm;
  std::vector<int> kept;
  for (Eigen::Index i = 0; i < n; ++i)
    if (ldlt.vectorD()[i] > opt.dependence_tol) kept.push_back(perm[i]);
  std::sort(kept.begin(), kept.end());
  const Eigen::Index m = static_cast<Eigen::Index>(kept.size());
  out.report.removed = static_cast<int>(n - m);
  if (out.report.removed > 0 && opt.policy == DependencePolicy::reject)
    throw std::invalid_argument("flexcond: reduced basis has " + std::to_string(out.report.removed) +
                                " near-dependent directions (cond(M_bar) = " +
                                std::to_string(out.report.mass_condition) + ")");
  MatrixXd M_w(m, m), K_w(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      M_w(i, j) = M_bar(kept[i], kept[j]);
      K_w(i, j) = K_bar(kept[i], kept[j]);
    }

  // Inverse form: K_w = L L^T, C = L^-1 M_w L^-T, C z = mu z, lambda = 1/mu, x = L^-T z.
  const Eigen::LLT<MatrixXd> kl(K_w);
  if (kl.info() != Eigen::Success)
    throw std::invalid_argument("flexcond: reduced stiffness matrix is not positive definite");
  const MatrixXd LinvM = kl.matrixL().solve(M_w);
  MatrixXd C = kl.matrixL().solve(LinvM.transpose());
  C = (0.5 * (C + C.transpose())).eval();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> es(C);
  MatrixXd XA(m, m);
  for (Eigen::Index i = 0; i < m; ++i) XA.col(i) = es.eigenvectors().col(m - 1 - i);  // mu descending
  XA = kl.matrixU().solve(XA).eval();
  for (Eigen::Index i = 0; i < m; ++i) XA.col(i) /= std::sqrt(XA.col(i).dot(M_w * XA.col(i)));

  // Gram-Schmidt in M_w, low modes first: X = XA R^-T with G = XA^T M_w XA = R R^T (G ~ I).
  const MatrixXd G = XA.transpose() * M_w * XA;
  const Eigen::LLT<MatrixXd> gl(G);
  const MatrixXd Xw = gl.matrixL().solve(XA.transpose()).transpose();
  VectorXd w2_raw(m);
  for (Eigen::Index i = 0; i < m; ++i) w2_raw[i] = Xw.col(i).dot(K_w * Xw.col(i));
  // Equal eigenvalues may come out one ulp out of order: a stable sort makes them ascending.
  std::vector<Eigen::Index> order(m);
  for (Eigen::Index i = 0; i < m; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return w2_raw[a] < w2_raw[b]; });
  VectorXd w2(m);
  MatrixXd Xs(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    w2[i] = w2_raw[order[i]];
    Xs.col(i) = Xw.col(order[i]);
  }

  const Eigen::Index keep = opt.max_modes >= 0 ? std::min<Eigen::Index>(opt.max_modes, m) : m;
  out.report.truncated = static_cast<int>(m - keep);
  out.omega2 = w2.head(keep);
  out.X = MatrixXd::Zero(n, keep);
  for (Eigen::Index i = 0; i < m; ++i) out.X.row(kept[i]) = Xs.row(i).head(keep);
  return out;
}

}  // namespace flexcond::reduction
