#pragma once
// Set-up wing -> run-time wing: turns an FE model and its orthonormal modal basis into a
// FlexibleBodyModel<NM>. The inertia invariants are the coefficients of T = 1/2 w^T M_FE w
// expanded in the modal coordinates (theory brief section 5), computed once here.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/reduction/modal_basis.hpp"

namespace flexcond::reduction {

struct AttachmentSpec {
  int fe_node;                                  ///< FE node index
  Matrix3d frame = Matrix3d::Identity();        ///< node frame C_k (columns: axes in the body frame)
};

struct BodyModelOptions {
  double damping_ratio = 0.0;  ///< modal damping zeta: D_aa = diag(2 zeta omega)
};

/// Body model with the lowest NM modes of `basis`. The FE coordinates are the body frame.
template <int NM>
body::FlexibleBodyModel<NM, double> make_body_model(const fem::FEModel& fe, const ModalBasis& basis,
                                                    const std::vector<AttachmentSpec>& nodes,
                                                    const BodyModelOptions& opt = {}) {
  using Eigen::MatrixXd;
  if (NM > 0 && basis.num_modes() < NM)
    throw std::invalid_argument("flexcond: body needs " + std::to_string(NM) + " modes but the basis has " +
                                std::to_string(basis.num_modes()));
  if (basis.Phi.rows() != fe.num_dofs() && NM > 0)
    throw std::invalid_argument("flexcond: modal basis and FE model have different DOF counts");
  if (!(opt.damping_ratio >= 0.0))
    throw std::invalid_argument("flexcond: damping_ratio must be >= 0");
  const int n = fe.num_dofs(), nn = fe.num_nodes();
  const MatrixXd Phi = NM > 0 ? MatrixXd(basis.Phi.leftCols(NM)) : MatrixXd::Zero(n, 0);
  // Every solver relies on M_aa = I: refuse a basis that is not mass-orthonormal.
  if (NM > 0 && (Phi.transpose() * (fe.M * Phi) - MatrixXd::Identity(NM, NM)).norm() > 1e-8)
    throw std::invalid_argument("flexcond: modal basis is not mass-orthonormal (Phi^T M Phi != I); "
                                "orthonormalise it first (reduction::reduce does)");

  MatrixXd Gt = MatrixXd::Zero(n, 3), Gr0 = MatrixXd::Zero(n, 3);
  Eigen::VectorXd X0 = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < nn; ++k) {
    Gt.block<3, 3>(6 * k, 0).setIdentity();
    Gr0.block<3, 3>(6 * k, 0) = -skew(fe.nodes[k]);
    Gr0.block<3, 3>(6 * k + 3, 0).setIdentity();
    X0.segment<3>(6 * k) = fe.nodes[k];
  }
  std::vector<MatrixXd> Grj(NM, MatrixXd::Zero(n, 3));
  for (int j = 0; j < NM; ++j)
    for (int k = 0; k < nn; ++k) Grj[j].block<3, 3>(6 * k, 0) = -skew(Phi.block<3, 1>(6 * k, j));

  const MatrixXd MGt = fe.M * Gt, MGr0 = fe.M * Gr0, MPhi = fe.M * Phi;
  body::FlexibleBodyModel<NM, double> m;
  const Matrix3d mI = Gt.transpose() * MGt;
  m.mass = mI.trace() / 3.0;
  m.first_moment = MGt.transpose() * X0;
  m.C0 = Gt.transpose() * MGr0;
  m.J0 = Gr0.transpose() * MGr0;
  if constexpr (NM > 0) {
    m.M_ua = Gt.transpose() * MPhi;
    m.H0 = Gr0.transpose() * MPhi;
  }
  std::vector<MatrixXd> MGrj(NM);
  for (int j = 0; j < NM; ++j) MGrj[j] = fe.M * Grj[j];
  for (int j = 0; j < NM; ++j) {
    m.C[j] = Gt.transpose() * MGrj[j];
    m.J1[j] = Gr0.transpose() * MGrj[j];
    m.H[j] = Grj[j].transpose() * MPhi;
    if constexpr (NM > 0)
      for (int i = 0; i < NM; ++i) {
        const Matrix3d J2_ij = Grj[i].transpose() * MGrj[j];
        m.J2[j].col(i) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(J2_ij.data());
      }
  }
  if constexpr (NM > 0) {
    m.omega2 = basis.omega2.head(NM);
    m.damping = 2.0 * opt.damping_ratio * basis.omega().head(NM);
    // Free-reference modal mass: Schur complement of the undeformed [u; omega] block.
    Matrix6d Myy;
    Myy << mI, m.C0, m.C0.transpose(), m.J0;
    Eigen::Matrix<double, 6, NM> Mya;
    Mya << m.M_ua, m.H0;
    const MatrixXd S = MatrixXd::Identity(NM, NM) - Mya.transpose() * Myy.ldlt().solve(Mya);
    // The generalized eigen-solver does not report a failed factorisation of S: check it here.
    if (Eigen::LLT<MatrixXd>(S).info() != Eigen::Success)
      throw std::invalid_argument("flexcond: free-reference modal mass I - M_ya^T M_yy^-1 M_ya is not positive definite");
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> free_modes(MatrixXd(m.omega2.asDiagonal()), S,
                                                                         Eigen::EigenvaluesOnly);
    const double lambda_max = free_modes.eigenvalues().maxCoeff();
    if (free_modes.info() != Eigen::Success || !std::isfinite(lambda_max))
      throw std::invalid_argument("flexcond: free-reference modal frequencies could not be computed");
    m.max_frequency = std::sqrt(std::max(0.0, lambda_max));
  }
  if (nodes.size() > static_cast<std::size_t>(body::max_attachment_nodes))
    throw std::invalid_argument("flexcond: body has " + std::to_string(nodes.size()) +
                                " attachment nodes, more than FLEXCOND_MAX_ATTACHMENT_NODES (" +
                                std::to_string(body::max_attachment_nodes) + "); define it higher");
  for (const AttachmentSpec& a : nodes) {
    if (a.fe_node < 0 || a.fe_node >= nn)
      throw std::invalid_argument("flexcond: attachment node " + std::to_string(a.fe_node) + " is not an FE node");
    if (!(a.frame.transpose() * a.frame - Matrix3d::Identity()).isZero(1e-9) || !(a.frame.determinant() > 0.0))
      throw std::invalid_argument("flexcond: attachment frame of node " + std::to_string(a.fe_node) +
                                  " is not a rotation matrix");
    typename body::FlexibleBodyModel<NM, double>::Node node;
    node.s = fe.nodes[a.fe_node];
    if constexpr (NM > 0) {
      node.Phi = Phi.block<3, NM>(6 * a.fe_node, 0);
      node.Psi = Phi.block<3, NM>(6 * a.fe_node + 3, 0);
    }
    node.frame = a.frame;
    m.nodes.push_back(node);
  }
  return m;
}

}  // namespace flexcond::reduction
