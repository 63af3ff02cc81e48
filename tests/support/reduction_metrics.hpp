#pragma once
// Measures of a reduced basis against the full FE model, shared by tests and examples.
#include <Eigen/Dense>

#include "flexcond/reduction/modal_basis.hpp"
#include "support/dense_fe.hpp"

namespace flexcond::test {

/// Relative error of the first n reduced eigenvalues against the full model clamped at `ref`.
inline Eigen::VectorXd eigenvalue_errors(const reduction::ModalBasis& mb, const DenseModes& full, int n) {
  Eigen::VectorXd e(n);
  for (int i = 0; i < n; ++i) e[i] = (mb.omega2[i] - full.lambda[i]) / full.lambda[i];
  return e;
}

/// Interface compliance: 6x6 tip flexibility of the basis, Phi_b diag(omega2)^-1 Phi_b^T, against
/// the full model's K^-1 block; relative error in the Frobenius norm.
inline double interface_compliance_error(const fem::FEModel& fe, const reduction::ModalBasis& mb, int ref, int node) {
  Eigen::Matrix<double, 6, 6> full;
  for (int d = 0; d < 6; ++d) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(fe.num_dofs());
    f[6 * node + d] = 1.0;
    full.col(d) = dense_static(fe, {ref}, f).segment<6>(6 * node);
  }
  const Eigen::MatrixXd Pb = mb.Phi.middleRows(6 * node, 6);
  const Eigen::Matrix<double, 6, 6> red = Pb * mb.omega2.cwiseInverse().asDiagonal() * Pb.transpose();
  return (red - full).norm() / full.norm();
}

/// Relative error of one diagonal tip compliance entry (DOF d of `node`) of the basis.
inline double tip_compliance_error(const fem::FEModel& fe, const reduction::ModalBasis& mb, int ref, int node, int d) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(fe.num_dofs());
  f[6 * node + d] = 1.0;
  const double full = dense_static(fe, {ref}, f)[6 * node + d];
  const Eigen::VectorXd p = mb.Phi.row(6 * node + d).transpose();
  const double red = p.dot(mb.omega2.cwiseInverse().asDiagonal() * p);
  return (red - full) / full;
}

}  // namespace flexcond::test
