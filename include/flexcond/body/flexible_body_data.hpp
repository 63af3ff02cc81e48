#pragma once
// Per-run workspace of one flexible body (Pinocchio's Model/Data split): the configuration-
// dependent mass blocks and forces of Eq. (1)-(2), refreshed by body_dynamics() each evaluation,
// plus the stacked constraint blocks of the joints attached to the body.
#include "flexcond/body/flexible_body_model.hpp"

namespace flexcond::body {

template <int NM, class S = double>
struct FlexibleBodyData {
  using ModalVector = Eigen::Matrix<S, NM, 1>;
  using CouplingMatrix = Eigen::Matrix<S, 6, NM>;     ///< M_ya
  using ConstraintRowsY = Eigen::Matrix<S, Eigen::Dynamic, 6>;
  using ConstraintRowsA = Eigen::Matrix<S, Eigen::Dynamic, NM>;

  // Kinematic state of the current evaluation, kept for the joints.
  Vector3<S> r = Vector3<S>::Zero();      ///< frame origin (global)
  Vector3<S> rdot = Vector3<S>::Zero();
  Matrix3<S> A = Matrix3<S>::Identity();  ///< body -> global rotation
  ModalVector a = ModalVector::Zero();
  Vector3<S> w = Vector3<S>::Zero();      ///< angular velocity omega' (body frame)
  ModalVector adot = ModalVector::Zero();
  Matrix6<S> M_yy = Matrix6<S>::Zero();   ///< [m I, A M_uw; ., M_ww(a)]
  CouplingMatrix M_ya = CouplingMatrix::Zero();  ///< [A M_ua; M_wa(a)]
  Vector6<S> f_y = Vector6<S>::Zero();    ///< applied + quadratic velocity forces on y
  ModalVector f_a = ModalVector::Zero();  ///< ... on a, minus elastic and damping forces

  // Second condensation (Eq. 1): M_i = M_yy - M_ya M_ya^T (M_aa = I), f_i = f_y - M_ya f_a.
  Matrix6<S> condensed_mass = Matrix6<S>::Zero();
  Eigen::LLT<Matrix6<S>> condensed_mass_llt;
  Vector6<S> condensed_force = Vector6<S>::Zero();

  // Rows of every joint that acts on this body, stacked in the order the scene assigns.
  ConstraintRowsY Phi_y;      ///< d(constraint)/d y_i
  ConstraintRowsA Phi_a;      ///< d(constraint)/d a_i
  ConstraintRowsY Phi_bar;    ///< Phi_y - Phi_a M_ya^T (rows x 6)
  Eigen::Matrix<S, 6, Eigen::Dynamic> Minv_Phi_bar_T;  ///< M_i^-1 Phi_bar^T
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> Phi_a_Phi_a_T;  ///< -N_bar contribution of this body
  Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic> local_schur;  ///< Phi_bar M_i^-1 Phi_bar^T + Phi_a Phi_a^T
  Eigen::Matrix<S, Eigen::Dynamic, 1> lambda_local;  ///< multipliers of the attached rows
  Eigen::Matrix<S, Eigen::Dynamic, 1> rhs_local;     ///< Phi_bar M_i^-1 f_i + Phi_a f_a

  // Results: reference accelerations alpha = [r_ddot; omega_dot'] and modal accelerations.
  Vector6<S> alpha = Vector6<S>::Zero();
  ModalVector a_ddot = ModalVector::Zero();

  void resize_constraints(int rows) {
    Phi_y.setZero(rows, 6);
    Phi_a.setZero(rows, NM);
    Phi_bar.setZero(rows, 6);
    Minv_Phi_bar_T.setZero(6, rows);
    Phi_a_Phi_a_T.setZero(rows, rows);
    local_schur.setZero(rows, rows);
    lambda_local.setZero(rows);
    rhs_local.setZero(rows);
  }
};

}  // namespace flexcond::body
