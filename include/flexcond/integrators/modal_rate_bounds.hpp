#pragma once
// The numerical core of the explicit methods' stability limit (integrators/stability_limit.hpp):
// bounds of the fastest rate of one body's linearised elastic motion S a'' + D a' + K a = 0, for
// the modal mass S its frame leaves when held in one way. Set-up arithmetic of the run-time wing,
// done once when an integrator is made: sized at run time and in double whatever the scene's
// scalar, so one instantiation serves every scene, body, joint and mode count, and the kernel
// library (core/precompiled_kernels.hpp) compiles it.
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>

#include "flexcond/core/precompiled_kernels.hpp"
#include "flexcond/core/types.hpp"

namespace flexcond::integrators {

/// An upper bound of lambda_max(S^-1 X), S symmetric positive definite, X = diag(x) >= 0:
/// lambda_max(A) of A = X^1/2 S^-1 X^1/2 is at most trace(A^p)^(1/p) <= n^(1/p) lambda_max(A);
/// p = 64 by six squarings, so the bound is at most 7 % high (n <= 64). Infinity if S is not
/// positive definite.
template <class S = double>
S max_generalized_eigenvalue(const Eigen::Ref<const MatrixX<S>>& M, const Eigen::Ref<const VectorX<S>>& x) {
  const VectorX<S> xh = x.cwiseMax(S(0)).cwiseSqrt();
  if (xh.size() == 0 || !(xh.maxCoeff() > S(0))) return S(0);
  const Eigen::LLT<MatrixX<S>> llt(M);
  if (llt.info() != Eigen::Success) return std::numeric_limits<S>::infinity();
  MatrixX<S> A = xh.asDiagonal() * llt.solve(MatrixX<S>(xh.asDiagonal()));
  A = (S(0.5) * (A + A.transpose())).eval();
  S log_scale = S(0);  // A^(2^k) = exp(log_scale) B, B kept at trace 1 before squaring
  for (int k = 0; k < 6; ++k) {
    const S t = A.trace();
    if (!(t > S(0)) || !std::isfinite(t)) return std::numeric_limits<S>::infinity();
    A /= t;
    log_scale = S(2) * (log_scale + std::log(t));
    A = (A * A).eval();
  }
  return std::exp((log_scale + std::log(A.trace())) / S(64));
}

/// How a joint to the ground holds a body's frame (stability_limit.hpp): not at all, at a
/// point (spherical, revolute: u follows omega and a), in rotation (prismatic: omega follows a,
/// u treated as free, which is safe), or whole (fixed).
enum class FrameHold { free, point, rotation, whole };

/// What the rate bounds read of a body with n modes: its undeformed mass matrix [M_yy, M_ya]
/// (6 x 6, 6 x n) and its diagonal modal stiffness and damping (n).
template <class S = double>
struct ModalRateInput {
  Eigen::Matrix<S, 6, 6> Myy = Eigen::Matrix<S, 6, 6>::Zero();
  MatrixX<S> Mya;
  VectorX<S> omega2, damping;
};

/// Where a joint holds the frame: the joint point p (body frame) and its mode rows (3 x n), the
/// translation Phi_p = Phi - [C d]x Psi of the node moved by the offset C d, and the rotation Psi.
template <class S = double>
struct HoldPoint {
  Vector3<S> p = Vector3<S>::Zero();
  MatrixX<S> Phi_p, Psi;
};

/// {omega_max^2, mu} = {lambda_max(S^-1 K), lambda_max(S^-1 D)} bounded from above, S the modal
/// mass with the body's reference coordinates held as `hold` says and otherwise chosen to
/// minimise the kinetic energy: for [y; a] = T_f f + [y_a; I] a,
/// S = T_a^T M T_a - (T_a^T M T_f)(T_f^T M T_f)^-1 (T_f^T M T_a). Infinite if S is not positive
/// definite. Run once when an integrator is made, not per step: its matrices are sized at run
/// time, so one instantiation serves every mode count (and allocates).
template <class S = double>
std::pair<S, S> held_rate_bounds(const ModalRateInput<S>& in, FrameHold hold, const HoldPoint<S>& at) {
  const Eigen::Index n = in.Mya.cols();
  if (n == 0) return {S(0), S(0)};  // a rigid body has no elastic rate
  MatrixX<S> y_a = MatrixX<S>::Zero(6, n);
  Eigen::Matrix<S, 6, 6> T_f = Eigen::Matrix<S, 6, 6>::Zero();
  int free_columns = 6;
  switch (hold) {
    case FrameHold::free:
      T_f.setIdentity();
      break;
    case FrameHold::point:  // u = p x omega - Phi_p a_dot; omega free
      T_f.template topLeftCorner<3, 3>() = skew(at.p);
      T_f.template bottomLeftCorner<3, 3>().setIdentity();
      y_a.topRows(3) = -at.Phi_p;
      free_columns = 3;
      break;
    case FrameHold::rotation:  // omega = -Psi a_dot; u free
      T_f.template topLeftCorner<3, 3>().setIdentity();
      y_a.bottomRows(3) = -at.Psi;
      free_columns = 3;
      break;
    case FrameHold::whole:  // omega = -Psi a_dot, u = p x omega - Phi_p a_dot
      y_a.topRows(3) = -(skew(at.p) * at.Psi + at.Phi_p);
      y_a.bottomRows(3) = -at.Psi;
      free_columns = 0;
      break;
  }
  // [y; a] = [T_f; 0] f + [y_a; I] a
  const MatrixX<S> My_a = in.Myy * y_a + in.Mya;
  MatrixX<S> M = MatrixX<S>::Identity(n, n) + y_a.transpose() * My_a + in.Mya.transpose() * y_a;
  if (free_columns > 0) {
    // The unused columns of T_f are zero: a unit diagonal in M_ff keeps it invertible and
    // leaves their rows of M_fa zero, so they take nothing off S.
    Eigen::Matrix<S, 6, 6> Mff = T_f.transpose() * in.Myy * T_f;
    for (int c = free_columns; c < 6; ++c) Mff(c, c) = S(1);
    const MatrixX<S> Mfa = T_f.transpose() * My_a;
    M -= Mfa.transpose() * Mff.ldlt().solve(Mfa);
  }
  M = (S(0.5) * (M + M.transpose())).eval();
  return {max_generalized_eigenvalue<S>(M, in.omega2), max_generalized_eigenvalue<S>(M, in.damping)};
}

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_BODY)
// Only double: the bounds are computed in double for a scene of any scalar.
FLEXCOND_KERNEL_LINKAGE template double max_generalized_eigenvalue<double>(const Eigen::Ref<const MatrixX<double>>&,
                                                                           const Eigen::Ref<const VectorX<double>>&);
FLEXCOND_KERNEL_LINKAGE template std::pair<double, double> held_rate_bounds<double>(const ModalRateInput<double>&, FrameHold,
                                                                                   const HoldPoint<double>&);
#endif

}  // namespace flexcond::integrators
