#pragma once
// Independent dense reference solves on a full FE model for the tests: eigenpairs and statics
// with chosen DOFs clamped, straight from Eigen, not through flexcond's reduction code.
#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "flexcond/fem/assembly.hpp"

namespace flexcond::test {

/// Free DOF indices after clamping every DOF of `clamped_nodes`.
inline std::vector<int> free_dofs(const fem::FEModel& fe, const std::vector<int>& clamped_nodes) {
  std::vector<int> out;
  for (int i = 0; i < fe.num_dofs(); ++i)
    if (std::find(clamped_nodes.begin(), clamped_nodes.end(), i / 6) == clamped_nodes.end()) out.push_back(i);
  return out;
}

inline Eigen::MatrixXd restrict(const Eigen::MatrixXd& A, const std::vector<int>& idx) {
  Eigen::MatrixXd out(idx.size(), idx.size());
  for (std::size_t i = 0; i < idx.size(); ++i)
    for (std::size_t j = 0; j < idx.size(); ++j) out(i, j) = A(idx[i], idx[j]);
  return out;
}

struct DenseModes {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd vectors;  ///< over the full DOF set, zero on clamped DOFs
};

inline DenseModes dense_modes(const fem::FEModel& fe, const std::vector<int>& clamped_nodes) {
  const std::vector<int> f = free_dofs(fe, clamped_nodes);
  const Eigen::MatrixXd K = restrict(Eigen::MatrixXd(fe.K), f), M = restrict(Eigen::MatrixXd(fe.M), f);
  DenseModes out;
  out.vectors = Eigen::MatrixXd::Zero(fe.num_dofs(), f.size());
  if (clamped_nodes.empty()) {  // K singular: direct form (rigid modes at zero)
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
    out.lambda = es.eigenvalues();
    for (std::size_t i = 0; i < f.size(); ++i) out.vectors.row(f[i]) = es.eigenvectors().row(i);
    return out;
  }
  // A dense symmetric solve is accurate relative to the largest eigenvalue of the pencil it
  // sees: the inverse form (M, K) for the low half of the spectrum, the direct form for the
  // high half (split at the geometric mean). Each eigenvalue comes from its accurate form.
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> inv(M, K), dir(K, M);
  const Eigen::Index n = static_cast<Eigen::Index>(f.size());
  const double split = std::sqrt(dir.eigenvalues()[0] * dir.eigenvalues()[n - 1]);
  out.lambda.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double mu = inv.eigenvalues()[n - 1 - j];
    const bool low = 1.0 / mu < split;
    out.lambda[j] = low ? 1.0 / mu : dir.eigenvalues()[j];
    for (Eigen::Index i = 0; i < n; ++i)
      out.vectors(f[i], j) = low ? inv.eigenvectors()(i, n - 1 - j) / std::sqrt(mu) : dir.eigenvectors()(i, j);
  }
  return out;
}

/// Static displacement u over the full DOF set for load f with `clamped_nodes` fixed.
inline Eigen::VectorXd dense_static(const fem::FEModel& fe, const std::vector<int>& clamped_nodes,
                                    const Eigen::VectorXd& f_full) {
  const std::vector<int> f = free_dofs(fe, clamped_nodes);
  const Eigen::MatrixXd K = restrict(Eigen::MatrixXd(fe.K), f);
  Eigen::VectorXd rhs(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) rhs[i] = f_full[f[i]];
  const Eigen::VectorXd u = K.ldlt().solve(rhs);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(fe.num_dofs());
  for (std::size_t i = 0; i < f.size(); ++i) out[f[i]] = u[i];
  return out;
}

/// Which DOF family dominates a mode: 0..5 = u_x, u_y, u_z, th_x, th_y, th_z (by M-weighted share
/// of the translations for bending, rotations for torsion).
inline int dominant_family(const Eigen::VectorXd& v) {
  Eigen::Matrix<double, 6, 1> share = Eigen::Matrix<double, 6, 1>::Zero();
  for (Eigen::Index i = 0; i < v.size(); ++i) share[i % 6] += v[i] * v[i];
  // Bending rotations follow the deflections; compare translations first, torsion by th_x.
  Eigen::Index best = 0;
  Eigen::Matrix<double, 4, 1> fam(share[0], share[1], share[2], share[3]);
  fam.maxCoeff(&best);
  return static_cast<int>(best);
}

}  // namespace flexcond::test
