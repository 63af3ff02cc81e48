#pragma once
// Internal to flexcond::setup (not installed).
// The k lowest eigenpairs of K x = lambda M x on a partition block (K positive definite):
// dense generalized eigen-solve for small blocks, Spectra shift-invert Lanczos on a sparse
// LDL^T factorisation of K for large ones. Modes are M-orthonormal, eigenvalues ascending.
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <stdexcept>
#include <string>

#include "flexcond/reduction/fe_checks.hpp"
#include "flexcond/reduction/method.hpp"
#include "mode_canonicalization.hpp"

namespace flexcond::reduction {

struct Eigenpairs {
  Eigen::VectorXd lambda;  ///< omega^2, ascending
  Eigen::MatrixXd vectors;  ///< M-orthonormal columns
};

/// Sparse LDL^T of a symmetric positive definite stiffness block, equilibrated by the symmetric
/// Jacobi scaling D = diag(K)^-1/2. A fine beam mesh has cond(K) ~ (L/h)^4: unscaled, a
/// 2000-element link loses ~1e-3 of its first eigenvalue to round-off; scaled, ~1e-5.
class StiffnessFactor {
 public:
  explicit StiffnessFactor(const SparseMatrix& K) : d_(K.diagonal().cwiseAbs().cwiseMax(1e-300).cwiseSqrt().cwiseInverse()) {
    ldlt_.compute(SparseMatrix(d_.asDiagonal() * K * d_.asDiagonal()));
    positive_ = ldlt_.info() == Eigen::Success && (K.rows() == 0 || ldlt_.vectorD().minCoeff() > 0.0);
  }
  bool positive_definite() const noexcept { return positive_; }
  Eigen::Index rows() const noexcept { return d_.size(); }
  template <class Rhs>
  Eigen::MatrixXd solve(const Eigen::MatrixBase<Rhs>& b) const {
    return d_.asDiagonal() * Eigen::MatrixXd(ldlt_.solve(Eigen::MatrixXd(d_.asDiagonal() * b)));
  }

 private:
  Eigen::VectorXd d_;
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  bool positive_ = false;
};

namespace detail {
/// Spectra's shift-invert operator on an existing stiffness factor (shift 0: the lowest modes).
class ZeroShiftInvert {
 public:
  using Scalar = double;
  explicit ZeroShiftInvert(const StiffnessFactor& K) : K_(K) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.rows(); }
  void set_shift(double sigma) {
    if (sigma != 0.0) throw std::logic_error("flexcond: ZeroShiftInvert supports shift 0 only");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xv(x, rows());
    Eigen::Map<Eigen::VectorXd> yv(y, rows());
    yv = K_.solve(xv);
  }

 private:
  const StiffnessFactor& K_;
};
}  // namespace detail

/// k lowest eigenpairs of (K, M). Throws when k exceeds the block size or K is not PD.
/// K_factor: the factor of K (reused by the caller for static modes and residual flexibility).
inline Eigenpairs lowest_modes(const SparseMatrix& K, const SparseMatrix& M, const StiffnessFactor& K_factor, int k,
                               EigenSolver solver = EigenSolver::automatic) {
  const int n = static_cast<int>(K.rows());
  if (k < 0 || k > n)
    throw std::invalid_argument("flexcond: asked for " + std::to_string(k) + " modes but the block has only " +
                                std::to_string(n) + " DOFs");
  Eigenpairs out;
  if (k == 0) {
    out.lambda.resize(0);
    out.vectors.resize(n, 0);
    return out;
  }
  const bool dense = solver == EigenSolver::dense ||
                     (solver == EigenSolver::automatic && (n <= 1200 || 3 * k >= n));
  if (dense) {
    // Inverse form (M, K): its eigenvalues 1/lambda put the lowest modes at the top of the
    // spectrum, where a dense symmetric solver is accurate relative to them. The direct form
    // (K, M) would give them an absolute error of eps * lambda_max, often 1e-5 relative.
    // Jacobi scaling as in StiffnessFactor keeps the Cholesky of K accurate.
    const Eigen::VectorXd d = K.diagonal().cwiseAbs().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd Kd = d.asDiagonal() * Eigen::MatrixXd(K) * d.asDiagonal();
    const Eigen::MatrixXd Md = d.asDiagonal() * Eigen::MatrixXd(M) * d.asDiagonal();
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Md, Kd);
    if (es.info() != Eigen::Success)
      throw std::runtime_error("flexcond: dense generalized eigen-solve failed (K not positive definite?)");
    out.lambda.resize(k);
    out.vectors.resize(n, k);
    for (int i = 0; i < k; ++i) {
      const double mu = es.eigenvalues()[n - 1 - i];
      out.lambda[i] = 1.0 / mu;
      out.vectors.col(i) = d.asDiagonal() * es.eigenvectors().col(n - 1 - i) / std::sqrt(mu);  // x^T M x = 1
    }
  } else {
    // A few guard vectors beyond k make Lanczos resolve clusters (repeated pairs) at the cut.
    const int nev = std::min(n - 1, k + 4);
    const int ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    detail::ZeroShiftInvert op(K_factor);
    Spectra::SparseSymMatProd<double> bop(M);
    Spectra::SymGEigsShiftSolver<detail::ZeroShiftInvert, Spectra::SparseSymMatProd<double>,
                                 Spectra::GEigsMode::ShiftInvert>
        eigs(op, bop, nev, ncv, 0.0);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12, Spectra::SortRule::SmallestAlge);
    if (eigs.info() != Spectra::CompInfo::Successful)
      throw std::runtime_error("flexcond: sparse eigen-solve (Spectra) did not converge");
    out.lambda = eigs.eigenvalues().head(k);
    out.vectors = eigs.eigenvectors().leftCols(k);
  }
  canonicalize_modes(out.vectors, out.lambda);
  return out;
}

}  // namespace flexcond::reduction
