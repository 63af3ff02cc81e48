#pragma once
// Sensor reads after a step, for HIL loops: node motion, revolute joint angle and rate, and joint
// reaction wrenches, each computed from the state (and the accelerations or multipliers the
// integrator ended with) for the bodies it touches only, never by evaluating the whole scene.
// Modal coordinates are read from the state directly (State::modes<B>()).
#include <cmath>
#include <limits>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/joints/joint.hpp"
#include "flexcond/system/scene_data.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::system {

/// Body B's frame, rotation, modal coordinates and their rates at the state (no masses, no forces).
template <int B, class SceneT>
body::FlexibleBodyData<SceneT::nm[B], typename SceneT::Scalar> body_kinematics_at(const State<SceneT>& state) noexcept {
  constexpr int NM = SceneT::nm[B];
  body::FlexibleBodyData<NM, typename SceneT::Scalar> d;
  body::body_kinematics(d, state.q.template segment<7 + NM>(SceneT::q_offset(B)),
                        state.v.template segment<6 + NM>(SceneT::v_offset(B)));
  return d;
}

template <class S>
struct NodeReading {
  Vector3<S> position, velocity, acceleration;  ///< global
  Vector3<S> angular_velocity;                  ///< of the node frame, global: A (omega' + Psi_k a_dot)
};

namespace detail {
/// Node `node` of body B at the state: the reading without its acceleration (NaN) and the node's
/// kinematics, whose bias and Jacobians give the acceleration from v_dot.
template <int B, class SceneT>
joints::NodeVector<SceneT::nm[B], typename SceneT::Scalar> node_reading(const SceneT& scene, const State<SceneT>& state,
                                                                         int node,
                                                                         NodeReading<typename SceneT::Scalar>& out) noexcept {
  using S = typename SceneT::Scalar;
  const auto& nodes = body::model_of(hana::at_c<B>(scene.bodies)).nodes;
  if (node < 0 || static_cast<std::size_t>(node) >= nodes.size()) {  // no such node: every reading NaN
    constexpr S nan = std::numeric_limits<S>::quiet_NaN();
    out.position.setConstant(nan);
    out.velocity.setConstant(nan);
    out.acceleration.setConstant(nan);
    out.angular_velocity.setConstant(nan);
    joints::NodeVector<SceneT::nm[B], S> p;
    p.bias.setConstant(nan);
    return p;
  }
  const auto& n = nodes[static_cast<std::size_t>(node)];
  const body::FlexibleBodyData<SceneT::nm[B], S> d = body_kinematics_at<B>(state);
  joints::NodeVector<SceneT::nm[B], S> p = joints::node_point(n, d);
  out.position = p.value;
  out.velocity = p.rate;
  out.acceleration.setConstant(std::numeric_limits<S>::quiet_NaN());
  out.angular_velocity = d.A * (d.w + modal_product(n.Psi, d.adot));
  return p;
}
}  // namespace detail

/// Node `node` of body B at the state; the acceleration from the generalized accelerations
/// v_dot of that state (GeneralizedAlpha::accelerations_at_end(), or a solve).
template <int B, class SceneT>
NodeReading<typename SceneT::Scalar> read_node(const SceneT& scene, const State<SceneT>& state,
                                               const VectorN<typename SceneT::Scalar, SceneT::nv>& v_dot,
                                               int node) noexcept {
  constexpr int NM = SceneT::nm[B], o = SceneT::v_offset(B);
  NodeReading<typename SceneT::Scalar> out;
  const auto p = detail::node_reading<B>(scene, state, node, out);
  out.acceleration = p.bias;
  out.acceleration.noalias() += p.J_y * v_dot.template segment<6>(o);
  if constexpr (NM > 0) out.acceleration.noalias() += p.J_a * v_dot.template segment<NM>(o + 6);
  return out;
}

/// Node `node` of body B at the state without a solve: position, velocity and the node frame's
/// angular velocity; the acceleration is NaN (it needs the accelerations of the state).
template <int B, class SceneT>
NodeReading<typename SceneT::Scalar> read_node(const SceneT& scene, const State<SceneT>& state, int node) noexcept {
  NodeReading<typename SceneT::Scalar> out;
  detail::node_reading<B>(scene, state, node, out);
  return out;
}

template <class S>
struct JointMotion {
  S angle = S(0), rate = S(0);
};

/// Angle and rate of revolute joint J: side j's joint x axis against side i's joint frame, about
/// side i's joint z axis (the joint axis), atan2 so the angle is exact for any rotation.
template <int J, class SceneT>
JointMotion<typename SceneT::Scalar> revolute_motion(const SceneT& scene, const State<SceneT>& state) noexcept {
  using S = typename SceneT::Scalar;
  const auto& joint = hana::at_c<J>(scene.joints);
  using JointT = std::decay_t<decltype(joint)>;
  static_assert(JointT::kind == joints::JointKind::revolute, "flexcond: revolute_motion reads a revolute joint");
  // World directions of a side's node frame axis and the node frame's angular velocity.
  const auto side = [&](auto bc, int node_index, const Vector3<S>& h0, Vector3<S>& omega) -> Vector3<S> {
    constexpr int b = decltype(bc)::value;
    if constexpr (b < 0) {
      omega.setZero();
      return joint.anchor.frame * h0;
    } else {
      const auto& n = body::model_of(hana::at_c<b>(scene.bodies)).nodes[static_cast<std::size_t>(node_index)];
      const auto d = body_kinematics_at<b>(state);
      const Vector3<S> psi_a = modal_product(n.Psi, d.a), psi_adot = modal_product(n.Psi, d.adot);
      omega = d.A * (d.w + psi_adot);
      return joints::node_direction(n, d, psi_a, psi_adot, h0).value;
    }
  };
  Vector3<S> w_i, w_j;
  constexpr std::integral_constant<int, JointT::body_i> bi{};
  constexpr std::integral_constant<int, JointT::body_j> bj{};
  const Vector3<S> x_i = side(bi, joint.node_i, Vector3<S>(joint.frame_i.col(0)), w_i);
  const Vector3<S> y_i = side(bi, joint.node_i, Vector3<S>(joint.frame_i.col(1)), w_i);
  const Vector3<S> z_i = side(bi, joint.node_i, Vector3<S>(joint.frame_i.col(2)), w_i);
  const Vector3<S> x_j = side(bj, joint.node_j, Vector3<S>(joint.frame_j.col(0)), w_j);
  return {std::atan2(x_j.dot(y_i), x_j.dot(x_i)), (w_j - w_i).dot(z_i)};
}

template <class S>
struct Wrench {
  Vector3<S> force = Vector3<S>::Zero(), torque = Vector3<S>::Zero();  ///< global; torque about `point`
  Vector3<S> point = Vector3<S>::Zero();
};

/// The constraint wrench joint J exerts on its side j, about side j's node point, from the
/// multipliers `lambda` of the state `data` was last evaluated at (the equations are
/// M v_dot + Phi_q^T lambda = f, so the constraint force on a body is -J^T lambda). When side j
/// is the ground, minus the wrench on side i, about side i's node (Wrench::point says which point).
template <int J, class SceneT>
Wrench<typename SceneT::Scalar> joint_reaction(const SceneT& scene, const SceneData<SceneT>& data,
                                               const VectorN<typename SceneT::Scalar, SceneT::nc>& lambda) noexcept {
  using S = typename SceneT::Scalar;
  constexpr int R = SceneT::rows[J];
  using JointT = std::decay_t<decltype(hana::at_c<J>(scene.joints))>;
  constexpr bool on_j = JointT::body_j >= 0;
  constexpr int b = on_j ? JointT::body_j : JointT::body_i;
  const auto& joint = hana::at_c<J>(scene.joints);
  const auto& jb = hana::at_c<J>(data.joints);
  const auto& d = hana::at_c<b>(data.bodies);
  const Eigen::Matrix<S, R, 1> l = lambda.template segment<R>(SceneT::row_offset(J));
  const Vector6<S> Q = -((on_j ? jb.Jy_j : jb.Jy_i).transpose() * l);
  const auto& n = body::model_of(hana::at_c<b>(scene.bodies)).nodes[static_cast<std::size_t>(on_j ? joint.node_j : joint.node_i)];
  Wrench<S> w;
  w.point = joints::node_point(n, d).value;
  w.force = Q.template head<3>();
  // Q's rotational part is the body-frame moment about the body's origin r.
  w.torque = d.A * Q.template tail<3>() - (w.point - d.r).cross(w.force);
  if constexpr (!on_j) {
    w.force = -w.force;
    w.torque = -w.torque;
  }
  return w;
}

}  // namespace flexcond::system
