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
// Computed in double whatever the scene's scalar, once, when an integrator is made (with
// matrices sized at run time, modal_rate_bounds.hpp: it allocates then, never in a step), with no
// eigen-solver: lambda_max(S^-1 X) for diagonal X >= 0 is bounded from above by a trace of a
// power (max_generalized_eigenvalue); omega_max is also capped by the model's max_frequency.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "flexcond/effects/damping.hpp"
#include "flexcond/integrators/modal_rate_bounds.hpp"
#include "flexcond/system/scene.hpp"

namespace flexcond::integrators {

namespace detail {

/// What the rate bounds read of body model m, in double, with D its whole modal damping.
template <class Model>
ModalRateInput<double> modal_rate_input(const Model& m, const typename Model::ModalVector& damping) {
  ModalRateInput<double> in;
  in.Mya.resize(6, Model::nm);
  in.Myy << static_cast<double>(m.mass) * Eigen::Matrix3d::Identity(), m.C0.template cast<double>(),
      m.C0.transpose().template cast<double>(), m.J0.template cast<double>();
  in.Mya << m.M_ua.template cast<double>(), m.H0.template cast<double>();
  in.omega2 = m.omega2.template cast<double>();
  in.damping = damping.template cast<double>();
  return in;
}

/// The bounds {omega_max^2, mu} lowered to those of the modal mass a joint holding body B to
/// the ground leaves (none for a joint between bodies or a user joint).
template <int B, class Model, class JointT>
void tighten_by_ground_joint(const Model& m, const JointT& joint, const ModalRateInput<double>& in, double& w2,
                             double& mu) {
  if constexpr (requires { JointT::kind; joint.offset_i; joint.offset_j; }) {
    constexpr bool on_i = JointT::body_i == B && JointT::body_j == joints::ground;
    constexpr bool on_j = JointT::body_j == B && JointT::body_i == joints::ground;
    if constexpr (on_i || on_j) {
      const int k = on_i ? joint.node_i : joint.node_j;
      if (k < 0 || k >= m.num_nodes()) return;
      const auto& node = m.nodes[k];
      // The joint point p = s + C d (d the offset in the node frame) moves with the node's small
      // rotation: Phi_p = Phi - [C d]x Psi (joints/joint.hpp, offset_point).
      HoldPoint<double> at;
      const Eigen::Vector3d d =
          node.frame.template cast<double>() * (on_i ? joint.offset_i : joint.offset_j).template cast<double>();
      at.p = node.s.template cast<double>() + d;
      at.Psi = node.Psi.template cast<double>();
      at.Phi_p = node.Phi.template cast<double>() - skew(d) * at.Psi;
      constexpr FrameHold hold = JointT::kind == joints::JointKind::fixed       ? FrameHold::whole
                                 : JointT::kind == joints::JointKind::prismatic ? FrameHold::rotation
                                                                                : FrameHold::point;
      const std::pair<double, double> held = held_rate_bounds<double>(in, hold, at);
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
std::pair<double, double> elastic_rate_bounds(const SceneT& scene) {
  const auto& model = body::model_of(system::hana::at_c<B>(scene.bodies));
  using Model = std::decay_t<decltype(model)>;
  if constexpr (Model::nm == 0) {
    return {0.0, 0.0};
  } else {
    const ModalRateInput<double> in = detail::modal_rate_input(model, effects::total_modal_damping<B>(scene));
    const std::pair<double, double> free_bounds = held_rate_bounds<double>(in, FrameHold::free, HoldPoint<double>());
    double w2 = free_bounds.first, mu = free_bounds.second;
    static_for<SceneT::num_joints>([&](auto jc) {
      detail::tighten_by_ground_joint<B>(model, system::hana::at_c<decltype(jc)::value>(scene.joints), in, w2, mu);
    });
    return {std::min(static_cast<double>(model.max_frequency), std::sqrt(w2)), mu};
  }
}

/// Largest stable RK4 step for the scene (infinity for a rigid scene), from the bound above.
template <class SceneT>
double rk4_step_limit(const SceneT& scene) {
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
