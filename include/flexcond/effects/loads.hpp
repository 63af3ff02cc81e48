#pragma once
// Applied loads at attachment nodes: a wrench the caller writes each frame (NodeLoad, the HIL
// input), a wrench given as a function of time and the node's motion (TimeLoad), a torque or
// force along a joint's axis between its two sides (JointActuator), and a linear spring-damper
// between two nodes (SpringDamper). All global-frame; see effect.hpp for the interface.
#include <boost/hana/tuple.hpp>
#include <cmath>

#include "flexcond/effects/effect.hpp"
#include "flexcond/joints/joint.hpp"

namespace flexcond::effects {

/// Wrench at node `node` of body B from the caller's inputs: [F (3); T (3)], global.
template <int B>
struct NodeLoad {
  static constexpr int input_size = 6;
  int node = 0;

  template <class Check>
  void check_nodes(Check&& check) const {
    check(B, node);
  }

  template <class T>
  void apply(T& t) const noexcept {
    if constexpr (T::body == B) {
      using S = typename T::Scalar;
      const Vector3<S> F = t.inputs.template head<3>(), Tq = t.inputs.template tail<3>();
      add_node_wrench(t.model.nodes[static_cast<std::size_t>(node)], t.data, F, Tq);
    }
  }
};

/// Motion of a node, what a load function may depend on.
template <class S>
struct NodeMotion {
  Vector3<S> position, velocity;
};

/// Wrench at node `node` of body B given by `wrench(t, motion) -> Vector6<S>` ([F; T], global):
/// a schedule, a drag law, a contact model. F is any callable; keep it noexcept and allocation-free.
template <int B, class F>
struct TimeLoad {
  int node = 0;
  F wrench;

  template <class Check>
  void check_nodes(Check&& check) const {
    check(B, node);
  }

  template <class T>
  void apply(T& t) const noexcept {
    if constexpr (T::body == B) {
      using S = typename T::Scalar;
      const auto& n = t.model.nodes[static_cast<std::size_t>(node)];
      const joints::NodeVector<T::nm, S> p = joints::node_point(n, t.data);
      const Vector6<S> w = wrench(t.time, NodeMotion<S>{p.value, p.rate});
      add_node_wrench(n, t.data, Vector3<S>(w.template head<3>()), Vector3<S>(w.template tail<3>()));
    }
  }
};
template <int B, class F>
TimeLoad<B, F> make_time_load(int node, F wrench) {
  return TimeLoad<B, F>{node, std::move(wrench)};
}

namespace detail {
/// Side b (a body, or the ground for b < 0) of a scene: adds a wrench at node k.
template <int b, class SceneT, class DataT, class S>
void add_side_wrench(const SceneT& scene, DataT& data, int node, const Vector3<S>& F, const Vector3<S>& T) noexcept {
  if constexpr (b >= 0)
    add_node_wrench(body::model_of(boost::hana::at_c<b>(scene.bodies)).nodes[static_cast<std::size_t>(node)],
                    boost::hana::at_c<b>(data.bodies), F, T);
}
template <int b, class SceneT, class DataT, class Anchor>
auto side_point(const SceneT& scene, const DataT& data, int node, const Anchor& anchor) noexcept {
  if constexpr (b >= 0)
    return joints::node_point(body::model_of(boost::hana::at_c<b>(scene.bodies)).nodes[static_cast<std::size_t>(node)],
                              boost::hana::at_c<b>(data.bodies));
  else
    return joints::ground_point(anchor);
}
}  // namespace detail

/// Actuator of joint J of the scene, one input u: a revolute joint gets a torque u about its axis
/// (z of its frame_i), a prismatic joint a force u along it; side j is driven by +u,
/// side i takes the reaction. (The prismatic force acts at side j's node on both sides, so it
/// adds no moment.)
template <int J>
struct JointActuator {
  static constexpr int input_size = 1;

  template <class SceneT, class DataT, class In>
  void apply_scene(const SceneT& scene, DataT& data, const In& in) const noexcept {
    using S = typename SceneT::Scalar;
    const auto& joint = boost::hana::at_c<J>(scene.joints);
    using JointT = std::decay_t<decltype(joint)>;
    constexpr int bi = JointT::body_i, bj = JointT::body_j;
    static_assert(JointT::kind == joints::JointKind::revolute || JointT::kind == joints::JointKind::prismatic,
                  "flexcond: JointActuator drives a revolute or a prismatic joint");
    Vector3<S> axis;
    if constexpr (bi >= 0) {
      const auto& node = body::model_of(boost::hana::at_c<bi>(scene.bodies)).nodes[static_cast<std::size_t>(joint.node_i)];
      const auto& d = boost::hana::at_c<bi>(data.bodies);
      const Vector3<S> psi_a = modal_product(node.Psi, d.a), zero = Vector3<S>::Zero();
      axis = joints::node_direction(node, d, psi_a, zero, Vector3<S>(joint.frame_i.col(2))).value;
    } else {
      axis = joint.anchor.frame * joint.frame_i.col(2);
    }
    const S u = in[0];
    const Vector3<S> zero = Vector3<S>::Zero();
    if constexpr (JointT::kind == joints::JointKind::revolute) {
      detail::add_side_wrench<bj>(scene, data, joint.node_j, zero, Vector3<S>(u * axis));
      detail::add_side_wrench<bi>(scene, data, joint.node_i, zero, Vector3<S>(-u * axis));
    } else {
      const Vector3<S> F = u * axis;
      const Vector3<S> arm = detail::side_point<bj>(scene, data, joint.node_j, joint.anchor).value -
                             detail::side_point<bi>(scene, data, joint.node_i, joint.anchor).value;
      detail::add_side_wrench<bj>(scene, data, joint.node_j, F, zero);
      detail::add_side_wrench<bi>(scene, data, joint.node_i, Vector3<S>(-F), Vector3<S>(-arm.cross(F)));
    }
  }
};

/// Linear spring-damper between node_i of body BI and node_j of body BJ (either may be
/// joints::ground, then `anchor` is its world point): f = k (l - l0) + c l_dot along the line,
/// pulling the nodes together when stretched. Potential 1/2 k (l - l0)^2.
template <int BI, int BJ>
struct SpringDamper {
  static_assert(BI != BJ, "flexcond: a spring-damper connects two different sides");
  int node_i = 0, node_j = 0;
  double stiffness = 0.0, damping = 0.0, rest_length = 0.0;
  joints::GroundAnchor<double> anchor{};

  template <class Check>
  void check_nodes(Check&& check) const {
    check(BI, node_i);
    check(BJ, node_j);
  }

  template <class SceneT, class DataT, class In>
  void apply_scene(const SceneT& scene, DataT& data, const In&) const noexcept {
    using S = typename SceneT::Scalar;
    const joints::GroundAnchor<S> a{anchor.point.template cast<S>(), anchor.frame.template cast<S>()};
    const auto pi = detail::side_point<BI>(scene, data, node_i, a);
    const auto pj = detail::side_point<BJ>(scene, data, node_j, a);
    const Vector3<S> d = pj.value - pi.value;
    const S l = d.norm();
    if (!(l > S(0))) return;  // coincident nodes: no direction
    const Vector3<S> e = d / l;
    const S f = S(stiffness) * (l - S(rest_length)) + S(damping) * e.dot(pj.rate - pi.rate);
    const Vector3<S> zero = Vector3<S>::Zero();
    detail::add_side_wrench<BI>(scene, data, node_i, Vector3<S>(f * e), zero);
    detail::add_side_wrench<BJ>(scene, data, node_j, Vector3<S>(-f * e), zero);
  }
  template <class SceneT, class DataT>
  typename SceneT::Scalar potential_scene(const SceneT& scene, const DataT& data) const noexcept {
    using S = typename SceneT::Scalar;
    const joints::GroundAnchor<S> a{anchor.point.template cast<S>(), anchor.frame.template cast<S>()};
    const S l = (detail::side_point<BJ>(scene, data, node_j, a).value - detail::side_point<BI>(scene, data, node_i, a).value).norm();
    return S(0.5) * S(stiffness) * (l - S(rest_length)) * (l - S(rest_length));
  }
};

}  // namespace flexcond::effects
