#pragma once
// Per-run workspace of a scene's evaluation: one FlexibleBodyData per body, one JointBlocks per
// joint, the global constraint vectors and the solution of the last solve, all sized once here
// so the step never allocates. Solvers keep their own workspace (solvers/*.hpp), so a scene pays
// only for the solver it runs.
#include <Eigen/Core>

#include "flexcond/body/flexible_body_data.hpp"
#include "flexcond/system/scene.hpp"

namespace flexcond::system {

template <class SceneT>
struct SceneData;

template <class... B, class... J, class... E>
struct SceneData<Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>>> {
  using SceneT = Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>>;
  static constexpr int N = SceneT::num_bodies, NJ = SceneT::num_joints;
  static constexpr int nv = SceneT::nv, nc = SceneT::nc;
  using Scalar = typename SceneT::Scalar;
  using ConstraintVector = VectorN<Scalar, nc>;
  using VelocityVector = VectorN<Scalar, nv>;

  hana::tuple<body::FlexibleBodyData<B::nm, Scalar>...> bodies;
  hana::tuple<joints::JointBlocks<J::rows, SceneT::nm_of(J::body_i), SceneT::nm_of(J::body_j), Scalar>...> joints;

  ConstraintVector value = ConstraintVector::Zero();   ///< c(q)
  ConstraintVector gamma = ConstraintVector::Zero();   ///< Phi_q v_dot = gamma
  ConstraintVector c_t = ConstraintVector::Zero();     ///< dc/dt at fixed q (driven joints; else zero)
  /// c_dot = Phi_q v + c_t, written by evaluate_kinematics<JointDepth::values_and_rates> alone.
  ConstraintVector rate = ConstraintVector::Zero();
  ConstraintVector lambda = ConstraintVector::Zero();  ///< multipliers of the last solve
  VelocityVector v_dot = VelocityVector::Zero();       ///< accelerations of the last solve

  /// The caller's inputs to the scene's effects (joint torques, node loads), written between steps
  /// and only read by the step; Scene::input_offset(e) says where effect e's part starts.
  VectorN<Scalar, SceneT::num_inputs> inputs = VectorN<Scalar, SceneT::num_inputs>::Zero();
  /// Time of the evaluation in progress: the integrators set it to each stage's time before
  /// evaluating, and time-dependent effects read it.
  Scalar time = Scalar(0);

  /// Effect e's inputs (a fixed-size segment of `inputs`).
  template <int e>
  auto input() noexcept {
    return inputs.template segment<SceneT::input_sizes[e]>(SceneT::input_offset(e));
  }
  template <int e>
  auto input() const noexcept {
    return inputs.template segment<SceneT::input_sizes[e]>(SceneT::input_offset(e));
  }
  /// The inputs of the scene's effect of type Effect, e.g. input_of<effects::JointActuator<0>>():
  /// no index to keep in step with the effect tuple. The scene must hold exactly one such effect.
  template <class Effect>
  auto input_of() noexcept {
    constexpr int e = SceneT::template effect_index<Effect>();
    static_assert(e != -1, "flexcond: input_of<Effect>: the scene has no effect of this type");
    static_assert(e >= 0, "flexcond: input_of<Effect>: the scene has several effects of this type; use input<index>()");
    return input<e>();
  }
  template <class Effect>
  auto input_of() const noexcept {
    constexpr int e = SceneT::template effect_index<Effect>();
    static_assert(e >= 0, "flexcond: input_of<Effect>: the scene needs exactly one effect of this type");
    return input<e>();
  }

  explicit SceneData(const SceneT&) {}
};

}  // namespace flexcond::system
