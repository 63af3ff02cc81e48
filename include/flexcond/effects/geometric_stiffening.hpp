#pragma once
// Geometric stiffening of body B (theory brief section 8): f_a -= K_G(l) a with
// K_G(l) = sum_c l_c K_c, the unit-load matrices K_c precomputed by the set-up wing
// (reduction::modal_geometric_stiffness) and l the body's load factors at this evaluation.
// The angular-velocity products come from the state being evaluated, so the centrifugal
// stiffening of a spinning body is exact at every stage. The loads that need accelerations or
// multipliers (angular acceleration, frame acceleration, joint forces) are not known before the
// solve they enter (an exact treatment in one solve would make the mass matrix non-symmetric):
// the evaluation takes them from the last solve (SceneData::v_dot, lambda), and the effect
// declares reads_last_solve with the change of its force for a change of them, which is linear
// (add_lagged_force_change). The explicit integrators iterate each stage's solve on that change
// until the loads are the stage's own (integrators/common.hpp, LaggedLoadIteration);
// generalized-alpha's Newton iteration makes them consistent at convergence. Gravity enters the
// specific force exactly, from the scene's Gravity effects.
// Not included: stress from other effects' loads (NodeLoad, actuators, spring-dampers).
#include <boost/hana/at.hpp>
#include <type_traits>

#include "flexcond/body/geometric_stiffness.hpp"
#include "flexcond/core/static_for.hpp"
#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/effects/gravity.hpp"

namespace flexcond::effects {

template <int B, int NM, class S = double>
struct GeometricStiffening {
  using Stiffness = body::ModalGeometricStiffness<NM, S>;
  using LoadVector = Eigen::Matrix<S, Stiffness::num_load_cases, 1>;
  Stiffness stiffness;
  /// Off: only the angular-velocity products (and gravity) load the body.
  bool lagged_loads = true;

  /// The evaluation reads data.v_dot and data.lambda (effects/effect.hpp).
  static constexpr bool reads_last_solve = true;
  /// K_G(l) enters generalized-alpha's iteration matrix (add_modal_stiffness, effects/effect.hpp).
  static constexpr int stiffened_body = B;

  /// The load factors l of body B at the state last evaluated into `data`, with the
  /// accelerations and multipliers of the last solve.
  template <class SceneT, class DataT>
  LoadVector load_factors(const SceneT& scene, const DataT& data) const noexcept {
    static_assert(SceneT::nm[B] == NM, "flexcond: GeometricStiffening<B, NM>: NM must be body B's mode count");
    const auto& d = boost::hana::at_c<B>(data.bodies);
    LoadVector l = LoadVector::Zero();
    const Vector3<S>& w = d.w;
    l.template head<6>() << w.x() * w.x(), w.y() * w.y(), w.z() * w.z(), w.x() * w.y(), w.y() * w.z(), w.z() * w.x();
    Vector3<S> g = Vector3<S>::Zero();
    static_for<SceneT::num_effects>([&](auto ec) {
      const auto& e = boost::hana::at_c<decltype(ec)::value>(scene.effects);
      if constexpr (std::is_same_v<std::decay_t<decltype(e)>, Gravity>) g += e.g.template cast<S>();
    });
    l.template segment<3>(9) = -(d.A.transpose() * g);
    if (lagged_loads) l += solve_load_factors(scene, data, data.v_dot, data.lambda);
    return l;
  }

  /// The part of l that is linear in the accelerations v_dot and multipliers lambda (scene
  /// layout): the angular acceleration, the frame's acceleration in the specific force and the
  /// joint forces at the body's nodes, with the state's rotation and joint Jacobians in `data`.
  template <class SceneT, class DataT>
  LoadVector solve_load_factors(const SceneT& scene, const DataT& data, const Eigen::Ref<const VectorX<S>>& v_dot,
                                const Eigen::Ref<const VectorX<S>>& lambda) const noexcept {
    const auto& d = boost::hana::at_c<B>(data.bodies);
    LoadVector l = LoadVector::Zero();
    constexpr int o = SceneT::v_offset(B);
    l.template segment<3>(6) = v_dot.template segment<3>(o + 3);
    l.template segment<3>(9) = d.A.transpose() * v_dot.template segment<3>(o);
    static_for<SceneT::num_joints>([&](auto jc) {
      constexpr int j = decltype(jc)::value;
      const auto& joint = boost::hana::at_c<j>(scene.joints);
      using JointT = std::decay_t<decltype(joint)>;
      if constexpr (JointT::body_i == B || JointT::body_j == B) {
        constexpr int R = SceneT::rows[j];
        const auto& jb = boost::hana::at_c<j>(data.joints);
        const Eigen::Matrix<S, R, 1> lj = lambda.template segment<R>(SceneT::row_offset(j));
        // The constraint force on a side is -Jy^T lambda; its first three entries are the
        // global force at the joint's node (system/sensors.hpp, joint_reaction).
        if constexpr (JointT::body_i == B)
          l.template segment<3>(12 + 3 * joint.node_i) -= d.A.transpose() * (jb.Jy_i.template leftCols<3>().transpose() * lj);
        if constexpr (JointT::body_j == B)
          l.template segment<3>(12 + 3 * joint.node_j) -= d.A.transpose() * (jb.Jy_j.template leftCols<3>().transpose() * lj);
      }
    });
    return l;
  }

  /// df += the change of this effect's generalized force (v layout) when the last solve's v_dot
  /// and lambda change by dv_dot, dlambda, at the state evaluated into data: -K_G(dl) a.
  template <class SceneT, class DataT>
  void add_lagged_force_change(const SceneT& scene, const DataT& data, const Eigen::Ref<const VectorX<S>>& dv_dot,
                               const Eigen::Ref<const VectorX<S>>& dlambda, Eigen::Ref<VectorX<S>> df) const noexcept {
    if constexpr (NM > 0) {
      if (!lagged_loads) return;
      const LoadVector dl = solve_load_factors(scene, data, dv_dot, dlambda);
      const auto& d = boost::hana::at_c<B>(data.bodies);
      auto f_a = df.template segment<NM>(SceneT::v_offset(B) + 6);
      for (const typename Stiffness::Case& c : stiffness.cases)
        if (dl[c.load] != S(0)) f_a.noalias() -= dl[c.load] * (c.K * d.a);
    }
  }

  /// K += K_G(l) with the load factors of apply_scene at the state evaluated into data: the
  /// stiffness of f_a = -K_G(l) a for fixed l (K_G(dl) a, the change of l along the iteration
  /// times the small a, is left out).
  template <class SceneT, class DataT>
  void add_modal_stiffness(const SceneT& scene, const DataT& data, Eigen::Ref<Eigen::Matrix<S, NM, NM>> K) const noexcept {
    if constexpr (NM > 0) {
      const LoadVector l = load_factors(scene, data);
      for (const typename Stiffness::Case& c : stiffness.cases)
        if (l[c.load] != S(0)) K.noalias() += l[c.load] * c.K;
    }
  }

  template <class SceneT, class DataT, class In>
  void apply_scene(const SceneT& scene, DataT& data, const In&) const noexcept {
    // The centrifugal softening K_G balances comes from the quadratic inertia invariants (J2 in
    // dT/da) and the elastic quadratic velocity terms; the cheaper inertia models drop them, and
    // K_G alone makes the body over-stiff.
    static_assert(SceneT::inertia_coupling == body::InertiaCoupling::full && SceneT::quadratic_velocity,
                  "flexcond: GeometricStiffening needs the full inertia model with its quadratic velocity terms "
                  "(effects/inertia_coupling.hpp)");
    if constexpr (NM > 0) {
      const LoadVector l = load_factors(scene, data);
      auto& d = boost::hana::at_c<B>(data.bodies);
      for (const typename Stiffness::Case& c : stiffness.cases)
        if (l[c.load] != S(0)) d.f_a.noalias() -= l[c.load] * (c.K * d.a);
    }
  }
};

template <int B, int NM, class S>
GeometricStiffening<B, NM, S> make_geometric_stiffening(const body::ModalGeometricStiffness<NM, S>& k,
                                                        bool lagged_loads = true) {
  return {k, lagged_loads};
}

}  // namespace flexcond::effects
