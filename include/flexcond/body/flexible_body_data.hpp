#pragma once
// Per-run workspace of one flexible body (Pinocchio's Model/Data split): the configuration-
// dependent mass blocks and forces of Eq. (1)-(2), refreshed by body_dynamics() each evaluation.
// The condensed blocks belong to the solver that forms them (solvers/body_condensation.hpp).
#include "flexcond/body/flexible_body_model.hpp"

namespace flexcond::body {

template <int NM, class S = double>
struct FlexibleBodyData {
  using ModalVector = Eigen::Matrix<S, NM, 1>;
  using CouplingMatrix = Eigen::Matrix<S, 6, NM>;     ///< M_ya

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

};

}  // namespace flexcond::body
