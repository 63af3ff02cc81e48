#pragma once
// The numerical core of the explicit methods' stability limit (integrators/stability_limit.hpp):
// bounds of the fastest rate of one body's linearised elastic motion S a'' + D a' + K a = 0, for
// the modal mass S its frame leaves when held in one way. Templated on the mode count only, in
// double whatever the scene's scalar, so every scene, body and joint of one mode count shares one
// instantiation, and the kernel library (core/precompiled_kernels.hpp) compiles the common ones.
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
template <int N>
double max_generalized_eigenvalue(const Eigen::Matrix<double, N, N>& S, const Eigen::Matrix<double, N, 1>& x) noexcept {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Eigen::Matrix<double, N, 1> xh = x.cwiseMax(0.0).cwiseSqrt();
  if (!(xh.maxCoeff() > 0.0)) return 0.0;
  const Eigen::LLT<Matrix> llt(S);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  Matrix A = xh.asDiagonal() * llt.solve(Matrix(xh.asDiagonal()));
  A = (0.5 * (A + A.transpose())).eval();
  double log_scale = 0.0;  // A^(2^k) = exp(log_scale) B, B kept at trace 1 before squaring
  for (int k = 0; k < 6; ++k) {
    const double t = A.trace();
    if (!(t > 0.0) || !std::isfinite(t)) return std::numeric_limits<double>::infinity();
    A /= t;
    log_scale = 2.0 * (log_scale + std::log(t));
    A = (A * A).eval();
  }
  return std::exp((log_scale + std::log(A.trace())) / 64.0);
}

/// How a joint to the ground holds a body's frame (stability_limit.hpp): not at all, at a
/// point (spherical, revolute: u follows omega and a), in rotation (prismatic: omega follows a,
/// u treated as free, which is safe), or whole (fixed).
enum class FrameHold { free, point, rotation, whole };

/// A body's undeformed mass matrix [M_yy, M_ya] and its diagonal modal stiffness and damping,
/// in double: what the rate bounds read of it.
template <int NM>
struct ModalRateInput {
  Eigen::Matrix<double, 6, 6> Myy;
  Eigen::Matrix<double, 6, NM> Mya;
  Eigen::Matrix<double, NM, 1> omega2, damping;
};

/// Where a joint holds the frame: the joint point p (body frame) and its mode rows, the
/// translation Phi_p = Phi - [C d]x Psi of the node moved by the offset C d, and the rotation Psi.
template <int NM>
struct HoldPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, NM> Phi_p = Eigen::Matrix<double, 3, NM>::Zero(), Psi = Eigen::Matrix<double, 3, NM>::Zero();
};

/// {omega_max^2, mu} = {lambda_max(S^-1 K), lambda_max(S^-1 D)} bounded from above, S the modal
/// mass with the body's reference coordinates held as `hold` says and otherwise chosen to
/// minimise the kinetic energy: for [y; a] = T_f f + [y_a; I] a,
/// S = T_a^T M T_a - (T_a^T M T_f)(T_f^T M T_f)^-1 (T_f^T M T_a). Infinite if S is not positive
/// definite.
template <int NM>
std::pair<double, double> held_rate_bounds(const ModalRateInput<NM>& in, FrameHold hold, const HoldPoint<NM>& at) noexcept {
  if constexpr (NM == 0) {
    return {0.0, 0.0};  // a rigid body has no elastic rate
  } else {
    using Rows = Eigen::Matrix<double, 6, NM>;
    Rows y_a = Rows::Zero();
    Eigen::Matrix<double, 6, 6> T_f = Eigen::Matrix<double, 6, 6>::Zero();
    int free_columns = 6;
    switch (hold) {
      case FrameHold::free:
        T_f.setIdentity();
        break;
      case FrameHold::point:  // u = p x omega - Phi_p a_dot; omega free
        T_f.template topLeftCorner<3, 3>() = skew(at.p);
        T_f.template bottomLeftCorner<3, 3>().setIdentity();
        y_a.template topRows<3>() = -at.Phi_p;
        free_columns = 3;
        break;
      case FrameHold::rotation:  // omega = -Psi a_dot; u free
        T_f.template topLeftCorner<3, 3>().setIdentity();
        y_a.template bottomRows<3>() = -at.Psi;
        free_columns = 3;
        break;
      case FrameHold::whole:  // omega = -Psi a_dot, u = p x omega - Phi_p a_dot
        y_a << -(skew(at.p) * at.Psi + at.Phi_p), -at.Psi;
        free_columns = 0;
        break;
    }
    // [y; a] = [T_f; 0] f + [y_a; I] a
    const Rows My_a = in.Myy * y_a + in.Mya;
    Eigen::Matrix<double, NM, NM> S =
        Eigen::Matrix<double, NM, NM>::Identity() + y_a.transpose() * My_a + in.Mya.transpose() * y_a;
    if (free_columns > 0) {
      // The unused columns of T_f are zero: a unit diagonal in M_ff keeps it invertible and
      // leaves their rows of M_fa zero, so they take nothing off S.
      Eigen::Matrix<double, 6, 6> Mff = T_f.transpose() * in.Myy * T_f;
      for (int c = free_columns; c < 6; ++c) Mff(c, c) = 1.0;
      const Eigen::Matrix<double, 6, NM> Mfa = T_f.transpose() * My_a;
      S -= Mfa.transpose() * Mff.ldlt().solve(Mfa);
    }
    S = (0.5 * (S + S.transpose())).eval();
    return {max_generalized_eigenvalue<NM>(S, in.omega2), max_generalized_eigenvalue<NM>(S, in.damping)};
  }
}

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_BODY)
// Only double: the bounds are computed in double for a scene of any scalar.
#define FLEXCOND_RATE_BOUND_KERNELS(NM, S)                                                         \
  FLEXCOND_KERNEL_LINKAGE template std::pair<double, double> held_rate_bounds<NM>(                 \
      const ModalRateInput<NM>&, FrameHold, const HoldPoint<NM>&) noexcept;
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_RATE_BOUND_KERNELS)
#undef FLEXCOND_RATE_BOUND_KERNELS
#endif

}  // namespace flexcond::integrators
