#pragma once
// One evaluation of the scene at (q, v): every body's mass blocks and forces (intrinsic plus
// the scene's effects), every joint's value, Jacobian blocks and gamma (kept per joint; the
// solvers gather the rows of each body at compile-time offsets), and the global c and gamma.
// evaluate_kinematics() is the cheap part alone (frames, modal coordinates, joints), for
// projections that need c(q) and Phi_q (or c and c_dot alone, JointDepth) but no masses or forces.
#include <boost/hana/tuple.hpp>
#include <type_traits>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/core/status.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::system {

/// How much of the joints an evaluation forms: everything; the values and Jacobians with their
/// factors alone (what a projection's corrections need: the built-in joints skip the rates, and
/// data.gamma is left as it was); the values alone (a position correction with a factorisation
/// it already holds: the built-in joints' Jacobian blocks and data.gamma are left as they were,
/// driven and user joints are evaluated in full); or the values and their rates
/// c_dot = Phi_q v + c_t into data.rate (a velocity correction with a factorisation it already
/// holds; the blocks as with values).
enum class JointDepth { full, jacobians, values, values_and_rates };

namespace detail {
/// Zeroes the rows of a joint's blocks that its mask removes (joints::Joint::removed_rows), and
/// of its rates c_dot where given.
template <class Blocks, class S>
void remove_rows(Blocks& jb, std::uint8_t mask, S* rate) noexcept {
  for (int r = 0; r < static_cast<int>(jb.value.size()); ++r)
    if (mask & (1u << r)) {
      if (rate) rate[r] = 0;
      jb.value[r] = 0;
      jb.gamma[r] = 0;
      jb.c_t[r] = 0;
      jb.Jy_i.row(r).setZero();
      jb.Jy_j.row(r).setZero();
      // No rows of the R x 0 block of a ground or rigid side (a null pointer offset).
      if constexpr (std::decay_t<decltype(jb.Ja_i)>::ColsAtCompileTime != 0) jb.Ja_i.row(r).setZero();
      if constexpr (std::decay_t<decltype(jb.Ja_j)>::ColsAtCompileTime != 0) jb.Ja_j.row(r).setZero();
      jb.Ca_i.row(r).setZero();
      jb.Ca_j.row(r).setZero();
    }
}

/// v: the velocities, read by JointDepth::values_and_rates for the joints evaluated in full.
template <JointDepth Depth = JointDepth::full, class SceneT>
void evaluate_joints(const SceneT& scene, SceneData<SceneT>& data, const typename SceneT::Scalar* v = nullptr) noexcept {
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    constexpr int bi = SceneT::side_i[j], bj = SceneT::side_j[j], R = SceneT::rows[j];
    const auto& joint = hana::at_c<j>(scene.joints);
    using JointT = std::decay_t<decltype(joint)>;
    constexpr bool builtin = joints::is_builtin_joint<JointT>;
    constexpr bool motion = (Depth == JointDepth::values || Depth == JointDepth::values_and_rates) && builtin;
    constexpr bool rates = Depth == JointDepth::full || Depth == JointDepth::values_and_rates || !builtin;
    auto& jb = hana::at_c<j>(data.joints);
    auto side = [&](auto bc, int node) {
      constexpr int b = decltype(bc)::value;
      if constexpr (b < 0) {
        return joints::GroundSide<typename SceneT::Scalar>{joint.anchor};
      } else {
        const auto& model = body::model_of(hana::at_c<b>(scene.bodies));
        return joints::BodySide<SceneT::nm[b], typename SceneT::Scalar, rates>{model.nodes[node], hana::at_c<b>(data.bodies)};
      }
    };
    auto rate = data.rate.template segment<R>(SceneT::row_offset(j));
    if constexpr (motion) {
      const joints::JointMotion<R, typename SceneT::Scalar> m = joints::joint_motion(
          joint, side(std::integral_constant<int, bi>{}, joint.node_i), side(std::integral_constant<int, bj>{}, joint.node_j));
      jb.value = m.value;
      if constexpr (Depth == JointDepth::values_and_rates) rate = m.rate;
    } else {
      joints::evaluate_joint(joint, side(std::integral_constant<int, bi>{}, joint.node_i),
                             side(std::integral_constant<int, bj>{}, joint.node_j), jb, data.time);
    }
    // Values alone leave the other blocks as they were, whose removed rows are zero already.
    if constexpr (requires { joint.removed_rows; })
      if (joint.removed_rows)
        remove_rows(jb, joint.removed_rows,
                    motion && Depth == JointDepth::values_and_rates ? rate.data() : static_cast<typename SceneT::Scalar*>(nullptr));
    data.value.template segment<R>(SceneT::row_offset(j)) = jb.value;
    if constexpr (Depth == JointDepth::full) data.gamma.template segment<R>(SceneT::row_offset(j)) = jb.gamma;
    if constexpr (joints::is_rheonomic<JointT>()) data.c_t.template segment<R>(SceneT::row_offset(j)) = jb.c_t;
    // A joint evaluated in full: Phi_q v + c_t from its blocks (removed rows zero in both).
    if constexpr (Depth == JointDepth::values_and_rates && !motion) joint_rate<j>(data, v, rate.data());
  });
}
}  // namespace detail

template <class SceneT>
Status evaluate(const SceneT& scene, SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q,
                const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v) noexcept {
  if (!all_finite(q) || !all_finite(v)) return Status::non_finite;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    constexpr int nq_b = 7 + SceneT::nm[b], nv_b = 6 + SceneT::nm[b];
    using S = typename SceneT::Scalar;
    const auto& model = body::model_of(hana::at_c<b>(scene.bodies));
    auto& d = hana::at_c<b>(data.bodies);
    // Maps of the body's segments (q and v are contiguous): the kernel's argument types depend on
    // the mode count only, so the precompiled kernels serve every scene (core/precompiled_kernels.hpp).
    body::body_dynamics<SceneT::inertia_coupling, SceneT::quadratic_velocity>(
        model, d, body::ConstSegment<nq_b, S>(q.data() + SceneT::q_offset(b)),
        body::ConstSegment<nv_b, S>(v.data() + SceneT::v_offset(b)));
    static_for<SceneT::num_effects>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      const auto& effect = hana::at_c<e>(scene.effects);
      using Inputs = Eigen::Map<const VectorN<typename SceneT::Scalar, SceneT::input_sizes[e]>>;
      const Inputs in(data.inputs.data() + SceneT::input_offset(e));
      effects::BodyTerms<b, std::decay_t<decltype(model)>, std::decay_t<decltype(d)>, Inputs> terms{model, d, data.time, in};
      using E = std::decay_t<decltype(effect)>;
      if constexpr (effects::BodyEffect<E, decltype(terms)>) effect.apply(terms);
    });
  });
  // The joints first: an effect that couples bodies may read their blocks at this state
  // (geometric stiffening's joint forces, effects/geometric_stiffening.hpp).
  detail::evaluate_joints(scene, data);
  // Effects that couple bodies, once every body's own terms are in.
  static_for<SceneT::num_effects>([&](auto ec) {
    constexpr int e = decltype(ec)::value;
    const auto& effect = hana::at_c<e>(scene.effects);
    using E = std::decay_t<decltype(effect)>;
    using Inputs = Eigen::Map<const VectorN<typename SceneT::Scalar, SceneT::input_sizes[e]>>;
    const Inputs in(data.inputs.data() + SceneT::input_offset(e));
    constexpr bool body_effect = effects::BodyEffect<E, effects::BodyTerms<0, std::decay_t<decltype(body::model_of(hana::at_c<0>(scene.bodies)))>,
                                                                           std::decay_t<decltype(hana::at_c<0>(data.bodies))>, Inputs>>;
    if constexpr (effects::SceneEffect<E, SceneT, SceneData<SceneT>, Inputs>) {
      effect.apply_scene(scene, data, in);
    } else {
      static_assert(body_effect || effects::InertiaOption<E>,
                    "flexcond: an effect must provide apply(body_terms) or apply_scene(scene, data, inputs) "
                    "(effects/effect.hpp), or be an effects::InertiaModel");
    }
  });
  return Status::ok;
}

/// Depth = JointDepth::jacobians: c, Phi_q and c_t without gamma (data.gamma left as it was);
/// JointDepth::values: c alone for the built-in joints; values_and_rates: c and data.rate
/// (JointDepth above).
template <JointDepth Depth = JointDepth::full, class SceneT>
Status evaluate_kinematics(const SceneT& scene, SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q,
                           const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v) noexcept {
  if (!all_finite(q) || !all_finite(v)) return Status::non_finite;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b];
    using S = typename SceneT::Scalar;
    body::body_kinematics(hana::at_c<b>(data.bodies), body::ConstSegment<7 + NM, S>(q.data() + SceneT::q_offset(b)),
                          body::ConstSegment<6 + NM, S>(v.data() + SceneT::v_offset(b)));
  });
  detail::evaluate_joints<Depth>(scene, data, v.data());
  return Status::ok;
}

}  // namespace flexcond::system
