#pragma once
// Internal to flexcond::setup (not installed).
// A unique representative for every computed mode set, so the same input gives bitwise the same
// basis: inside a cluster of equal eigenvalues (e.g. the two bending planes of a square section)
// the basis is rotated so its pivot rows are lower triangular, then each mode's largest entry
// is made positive. Rotations inside a cluster keep M-orthonormality.
#include <Eigen/Dense>

namespace flexcond::reduction {

/// V: modes as columns (M-orthonormal), lambda: ascending eigenvalues. rel_tol: relative gap
/// below which consecutive eigenvalues count as one cluster.
inline void canonicalize_modes(Eigen::MatrixXd& V, const Eigen::VectorXd& lambda, double rel_tol = 1e-9) {
  const Eigen::Index n = V.cols();
  Eigen::Index start = 0;
  while (start < n) {
    Eigen::Index end = start + 1;
    while (end < n && std::abs(lambda[end] - lambda[start]) <= rel_tol * std::max(std::abs(lambda[end]), 1e-300))
      ++end;
    const Eigen::Index m = end - start;
    if (m > 1) {
      // Pivot rows: column-pivoted QR of V_c^T picks the m rows that best separate the cluster.
      const Eigen::MatrixXd Vc = V.middleCols(start, m);
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_rows(Vc.transpose());
      Eigen::MatrixXd B(m, m);
      for (Eigen::Index i = 0; i < m; ++i) B.row(i) = Vc.row(qr_rows.colsPermutation().indices()[i]);
      // B^T = Q R  =>  B Q = R^T is lower triangular.
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B.transpose());
      const Eigen::MatrixXd Q = qr.householderQ();
      V.middleCols(start, m) = Vc * Q;
    }
    start = end;
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index imax = 0;
    V.col(j).cwiseAbs().maxCoeff(&imax);
    if (V(imax, j) < 0.0) V.col(j) = -V.col(j);
  }
}

}  // namespace flexcond::reduction
