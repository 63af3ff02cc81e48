// Inertia invariants of a reduced body (declared in flexcond/reduction/inertia_invariants.hpp).
#include "flexcond/reduction/inertia_invariants.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexcond::reduction {

body::ReducedBody reduced_body(const fem::FEModel& fe, const ModalBasis& basis, const std::vector<AttachmentSpec>& nodes,
                               int nm, const BodyModelOptions& opt) {
  using Eigen::MatrixXd;
  if (nm < 0) throw std::invalid_argument("flexcond: a body's mode count must be >= 0, got " + std::to_string(nm));
  if (nm > 0 && basis.num_modes() < nm)
    throw std::invalid_argument("flexcond: body needs " + std::to_string(nm) + " modes but the basis has " +
                                std::to_string(basis.num_modes()));
  if (basis.Phi.rows() != fe.num_dofs() && nm > 0)
    throw std::invalid_argument("flexcond: modal basis and FE model have different DOF counts");
  if (!(opt.damping_ratio >= 0.0))
    throw std::invalid_argument("flexcond: damping_ratio must be >= 0");
  const int n = fe.num_dofs(), nn = fe.num_nodes();
  const MatrixXd Phi = nm > 0 ? MatrixXd(basis.Phi.leftCols(nm)) : MatrixXd::Zero(n, 0);
  // Every solver relies on M_aa = I: refuse a basis that is not mass-orthonormal.
  if (nm > 0 && (Phi.transpose() * (fe.M * Phi) - MatrixXd::Identity(nm, nm)).norm() > 1e-8)
    throw std::invalid_argument("flexcond: modal basis is not mass-orthonormal (Phi^T M Phi != I); "
                                "orthonormalise it first (reduction::reduce does)");

  // w = Gamma_t u + Gamma_r(a) omega + Phi a_dot with Gamma_r(a) = Gamma_r0 + sum_j a_j Gamma_rj.
  // A translation-only node (a solid's) carries no rotation rows.
  MatrixXd Gt = MatrixXd::Zero(n, 3), Gr0 = MatrixXd::Zero(n, 3);
  Eigen::VectorXd X0 = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < nn; ++k) {
    const int i = fe.first_dof(k);
    Gt.block<3, 3>(i, 0).setIdentity();
    Gr0.block<3, 3>(i, 0) = -skew(fe.nodes[k]);
    if (fe.has_rotations(k)) Gr0.block<3, 3>(i + 3, 0).setIdentity();
    X0.segment<3>(i) = fe.nodes[k];
  }
  std::vector<MatrixXd> Grj(nm, MatrixXd::Zero(n, 3));
  for (int j = 0; j < nm; ++j)
    for (int k = 0; k < nn; ++k) {
      const int i = fe.first_dof(k);
      Grj[j].block<3, 3>(i, 0) = -skew(Phi.block<3, 1>(i, j));
    }

  const MatrixXd MGt = fe.M * Gt, MGr0 = fe.M * Gr0, MPhi = fe.M * Phi;
  body::ReducedBody m;
  m.nm = nm;
  const Matrix3d mI = Gt.transpose() * MGt;
  m.mass = mI.trace() / 3.0;
  m.first_moment = MGt.transpose() * X0;
  m.C0 = Gt.transpose() * MGr0;
  m.J0 = Gr0.transpose() * MGr0;
  m.M_ua = Gt.transpose() * MPhi;
  m.H0 = Gr0.transpose() * MPhi;
  m.C.resize(nm);
  m.J1.resize(nm);
  m.H.resize(nm);
  m.J2.assign(nm, body::Matrix9Xd::Zero(9, nm));
  std::vector<MatrixXd> MGrj(nm);
  for (int j = 0; j < nm; ++j) MGrj[j] = fe.M * Grj[j];
  for (int j = 0; j < nm; ++j) {
    m.C[j] = Gt.transpose() * MGrj[j];
    m.J1[j] = Gr0.transpose() * MGrj[j];
    m.H[j] = Grj[j].transpose() * MPhi;
    for (int i = 0; i < nm; ++i) {
      const Matrix3d J2_ij = Grj[i].transpose() * MGrj[j];
      m.J2[j].col(i) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(J2_ij.data());
    }
  }
  m.omega2 = basis.omega2.head(nm);
  m.damping = 2.0 * opt.damping_ratio * basis.omega().head(nm);
  if (nm > 0) {
    // Free-reference modal mass: Schur complement of the undeformed [u; omega] block.
    Matrix6d Myy;
    Myy << mI, m.C0, m.C0.transpose(), m.J0;
    body::Matrix6Xd Mya(6, nm);
    Mya << m.M_ua, m.H0;
    const MatrixXd S = MatrixXd::Identity(nm, nm) - Mya.transpose() * Myy.ldlt().solve(Mya);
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
    const bool at_point = a.interface_point >= 0;
    const std::string what = at_point ? "attachment at interface point " + std::to_string(a.interface_point)
                                      : "attachment node " + std::to_string(a.fe_node);
    if (at_point && a.interface_point >= static_cast<int>(basis.points.size()))
      throw std::invalid_argument("flexcond: " + what + ": the basis has " + std::to_string(basis.points.size()) +
                                  " interface points");
    if (!at_point && (a.fe_node < 0 || a.fe_node >= nn))
      throw std::invalid_argument("flexcond: " + what + " is not an FE node");
    if (!(a.frame.transpose() * a.frame - Matrix3d::Identity()).isZero(1e-9) || !(a.frame.determinant() > 0.0))
      throw std::invalid_argument("flexcond: frame of " + what + " is not a rotation matrix");
    body::ReducedBody::Node node;
    if (at_point) {
      const PointModes& p = basis.points[a.interface_point];
      node.s = p.position;
      node.Phi = p.rows.topLeftCorner(3, nm);
      node.Psi = nm > 0 ? MatrixXd(p.rows.bottomLeftCorner(3, nm)) : MatrixXd::Zero(3, 0);
    } else {
      const int i = fe.first_dof(a.fe_node);
      node.s = fe.nodes[a.fe_node];
      // No block of an n x 0 matrix: Eigen would offset its null data pointer (UBSan).
      node.Phi = nm > 0 ? MatrixXd(Phi.middleRows(i, 3)) : MatrixXd::Zero(3, 0);
      // A translation-only node has no rotation of its own: its frame turns with the body frame.
      node.Psi = nm > 0 && fe.has_rotations(a.fe_node) ? MatrixXd(Phi.middleRows(i + 3, 3)) : MatrixXd::Zero(3, nm);
    }
    node.frame = a.frame;
    m.nodes.push_back(node);
  }
  return m;
}

}  // namespace flexcond::reduction
