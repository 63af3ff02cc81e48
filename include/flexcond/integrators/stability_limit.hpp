#pragma once
// Stability limits of the explicit methods, from the linearised elastic motion of each body at
// a = 0: S a'' + D a' + K a = 0, with D and K the diagonal modal damping and stiffness and S the
// modal mass left when the reference coordinates y = (u, omega) follow the modes as freely as
// the joints allow: S = min over y of [y; a]^T M [y; a] / |a|^2 in the quadratic-form sense. With
// the reference free S = I - M_ya^T M_yy^-1 M_ya (the free-reference modal mass); a joint to
// ground holds part of y (a point: u from omega and a; a fixed joint: all of y), which only makes
// S larger. Joints between bodies, user joints and stiffness from joint forces, gravity or
// rotation are not included (they are treated as free, which is safe). The bound, proven for any
// eigenpair (lambda, x) from the real Rayleigh quotients s = x*Sx, d = x*Dx, k = x*Kx of
// lambda^2 s + lambda d + k = 0:
//   underdamped (d^2 < 4sk): |lambda| = sqrt(k/s) <= omega_max = sqrt(lambda_max(S^-1 K));
//     if its ratio d / (2 sqrt(ks)) exceeds 0.3 then also |lambda| < (d/s) / 0.6 <= mu / 0.6;
//   overdamped: lambda is real, |lambda| <= d/s <= mu = lambda_max(S^-1 D).
// RK4's region reaches 2.83 on the imaginary axis, at least 2.83 up to a ratio of 0.3, 2.785 on
// the negative real axis and at least 2.616 anywhere in the left half-plane (at a ratio of 0.54).
// So h is stable below min(2.78 / omega_max, 2.61 / min(omega_max, mu / 0.6), 2.78 / mu).
// Computed in double whatever the scene's scalar, once, when an integrator is made, with no
// eigen-solver: lambda_max(S^-1 X) for diagonal X >= 0 is bounded from above by a trace of a
// power (max_generalized_eigenvalue); omega_max is also capped by the model's max_frequency.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include <Eigen/Cholesky>

#include "flexcond/effects/damping.hpp"
#include "flexcond/system/scene.hpp"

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

namespace detail {

/// S = T_a^T M T_a - (T_a^T M T_f)(T_f^T M T_f)^-1 (T_f^T M T_a) for the body coordinates
/// [u; omega; a] = T_f f + T_a a: the modal mass with the F free reference coordinates f chosen
/// to minimise the kinetic energy. M is the undeformed mass matrix of the body.
template <int F, class Model>
Eigen::Matrix<double, Model::nm, Model::nm> held_modal_mass(const Model& m, const Eigen::Matrix<double, 6, F>& T_f,
                                                             const Eigen::Matrix<double, 6, Model::nm>& y_a) noexcept {
  constexpr int nm = Model::nm;
  Eigen::Matrix<double, 6, 6> Myy;
  Myy << static_cast<double>(m.mass) * Eigen::Matrix3d::Identity(), m.C0.template cast<double>(),
      m.C0.transpose().template cast<double>(), m.J0.template cast<double>();
  Eigen::Matrix<double, 6, nm> Mya;
  Mya << m.M_ua.template cast<double>(), m.H0.template cast<double>();
  // [y; a] = [T_f; 0] f + [y_a; I] a
  const Eigen::Matrix<double, 6, nm> My_a = Myy * y_a + Mya;
  Eigen::Matrix<double, nm, nm> S = Eigen::Matrix<double, nm, nm>::Identity() + y_a.transpose() * My_a + Mya.transpose() * y_a;
  if constexpr (F > 0) {
    const Eigen::Matrix<double, F, F> Mff = T_f.transpose() * Myy * T_f;
    const Eigen::Matrix<double, F, nm> Mfa = T_f.transpose() * My_a;
    S -= Mfa.transpose() * Mff.ldlt().solve(Mfa);
  }
  return (0.5 * (S + S.transpose())).eval();
}

/// Bounds {omega_max^2, mu} from one modal mass S (infinite if S is not positive definite).
template <class Model>
std::pair<double, double> rate_bounds(const Model& m, const Eigen::Matrix<double, Model::nm, Model::nm>& S,
                                      const typename Model::ModalVector& damping) noexcept {
  return {max_generalized_eigenvalue<Model::nm>(S, m.omega2.template cast<double>()),
          max_generalized_eigenvalue<Model::nm>(S, damping.template cast<double>())};
}

}  // namespace detail

namespace detail {

/// The bounds {omega_max^2, mu} lowered to those of the modal mass a joint holding body B to
/// the ground leaves (none for a joint between bodies or a user joint).
template <int B, class Model, class JointT>
void tighten_by_ground_joint(const Model& m, const JointT& joint, const typename Model::ModalVector& damping, double& w2,
                             double& mu) noexcept {
  constexpr int nm = Model::nm;
  using Rows = Eigen::Matrix<double, 6, nm>;
  if constexpr (requires { JointT::kind; joint.offset_i; joint.offset_j; }) {
    constexpr bool on_i = JointT::body_i == B && JointT::body_j == joints::ground;
    constexpr bool on_j = JointT::body_j == B && JointT::body_i == joints::ground;
    if constexpr (on_i || on_j) {
      const int k = on_i ? joint.node_i : joint.node_j;
      if (k < 0 || k >= m.num_nodes()) return;
      const auto& node = m.nodes[k];
      // The joint point p = s + C d (d the offset in the node frame) moves with the node's small
      // rotation: Phi_p = Phi - [C d]x Psi (joints/joint.hpp, offset_point).
      const Eigen::Vector3d d =
          node.frame.template cast<double>() * (on_i ? joint.offset_i : joint.offset_j).template cast<double>();
      const Eigen::Vector3d p = node.s.template cast<double>() + d;
      const Eigen::Matrix<double, 3, nm> Psi = node.Psi.template cast<double>();
      const Eigen::Matrix<double, 3, nm> Phi_p = node.Phi.template cast<double>() - skew(d) * Psi;
      Eigen::Matrix<double, nm, nm> S;
      if constexpr (JointT::kind == joints::JointKind::fixed) {
        // omega = -Psi a_dot, u = p x omega - Phi_p a_dot: nothing free.
        Rows y_a;
        y_a << -(skew(p) * Psi + Phi_p), -Psi;
        S = held_modal_mass<0>(m, Eigen::Matrix<double, 6, 0>(), y_a);
      } else if constexpr (JointT::kind == joints::JointKind::prismatic) {
        // The rotation held, omega = -Psi a_dot; u treated as free (safe).
        Eigen::Matrix<double, 6, 3> T_f = Eigen::Matrix<double, 6, 3>::Zero();
        T_f.template topRows<3>().setIdentity();
        Rows y_a = Rows::Zero();
        y_a.template bottomRows<3>() = -Psi;
        S = held_modal_mass<3>(m, T_f, y_a);
      } else {
        // Spherical, revolute: the point held, u = p x omega - Phi_p a_dot; omega free.
        Eigen::Matrix<double, 6, 3> T_f;
        T_f << skew(p), Eigen::Matrix3d::Identity();
        Rows y_a = Rows::Zero();
        y_a.template topRows<3>() = -Phi_p;
        S = held_modal_mass<3>(m, T_f, y_a);
      }
      const std::pair<double, double> held = rate_bounds(m, S, damping);
      w2 = std::min(w2, held.first);
      mu = std::min(mu, held.second);
    }
  }
}

}  // namespace detail

/// {omega_max, mu} of body B of the scene: the smallest bounds from its free reference and from
/// each joint that holds it to the ground, at a = 0, with D its whole modal damping (the model's
/// and the scene's damping effects, effects/damping.hpp). {0, 0} for a rigid body.
template <int B, class SceneT>
std::pair<double, double> elastic_rate_bounds(const SceneT& scene) noexcept {
  const auto& body = system::hana::at_c<B>(scene.bodies);
  using Model = std::decay_t<decltype(body)>;
  if constexpr (Model::nm == 0) {
    return {0.0, 0.0};
  } else {
    using Rows = Eigen::Matrix<double, 6, Model::nm>;
    const typename Model::ModalVector damping = effects::total_modal_damping<B>(scene);
    const std::pair<double, double> free_bounds = detail::rate_bounds(
        body, detail::held_modal_mass<6>(body, Eigen::Matrix<double, 6, 6>::Identity(), Rows::Zero()), damping);
    double w2 = free_bounds.first, mu = free_bounds.second;
    static_for<SceneT::num_joints>([&](auto jc) {
      detail::tighten_by_ground_joint<B>(body, system::hana::at_c<decltype(jc)::value>(scene.joints), damping, w2, mu);
    });
    return {std::min(static_cast<double>(body.max_frequency), std::sqrt(w2)), mu};
  }
}

/// Largest stable RK4 step for the scene (infinity for a rigid scene), from the bound above.
template <class SceneT>
double rk4_step_limit(const SceneT& scene) noexcept {
  double h = std::numeric_limits<double>::infinity();
  static_for<SceneT::num_bodies>([&](auto bc) {
    const std::pair<double, double> bounds = elastic_rate_bounds<decltype(bc)::value>(scene);
    const double w = bounds.first, mu = bounds.second;
    if (w > 0.0) h = std::min({h, 2.78 / w, 2.61 / std::min(w, mu / 0.6)});
    if (mu > 0.0) h = std::min(h, 2.78 / mu);
  });
  return h;
}

}  // namespace flexcond::integrators
