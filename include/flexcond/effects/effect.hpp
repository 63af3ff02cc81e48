#pragma once
// The effect interface. An effect is a type the scene names in its effect tuple; the evaluation
// calls only those (system/evaluate.hpp), so an effect a scene does not name costs nothing. Two
// kinds, told apart at compile time:
//   body effect:  `template <class T> void apply(T& terms) const noexcept`, called once per body
//                 with BodyTerms (the body index as a constant, its model and data, the time and
//                 the effect's own inputs); it adds to data.f_y, data.f_a.
//   scene effect: `template <class SceneT, class DataT, class In> void apply_scene(const SceneT&,
//                 DataT&, const In& inputs) const noexcept`, called once after every body and
//                 joint is evaluated, for forces that couple bodies (joint actuators, spring-dampers).
// An effect that reads caller inputs declares `static constexpr int input_size`; the scene lays
// the inputs of all its effects out in one fixed-size block (Scene::input_offset, SceneData::inputs)
// that the caller writes between steps and the step only reads.
// Optional: `potential(model, data)` (body) or `potential_scene(scene, data)` (scene) for energy().
// Optional: an effect whose forces read the last solve's accelerations and multipliers
// (SceneData::v_dot, lambda) declares `static constexpr bool reads_last_solve = true` and
// `add_lagged_force_change(scene, data, dv_dot, dlambda, df)`, which adds to df (v layout) the
// change of its force when they change by (dv_dot, dlambda), linear in them; the explicit
// integrators then iterate each stage's solve until the force is that of the stage's own solution
// (integrators/common.hpp). effects::GeometricStiffening is one.
// Optional: an effect whose modal force on body B has a stiffness K = -d f_a / d a worth putting
// into an implicit integrator's iteration matrix declares `static constexpr int stiffened_body = B`
// and `add_modal_stiffness(scene, data, K)` (K += its NM x NM stiffness at the state evaluated
// into data); generalized-alpha uses it (integrators/generalized_alpha.hpp).
#include <type_traits>

#include "flexcond/body/flexible_body_data.hpp"
#include "flexcond/body/shared_model.hpp"

namespace flexcond::effects {

template <class E>
constexpr int input_size_of() {
  if constexpr (requires { E::input_size; }) return E::input_size;
  else return 0;
}

/// What a body effect sees: body B's model and data at the current evaluation, the time, and
/// the effect's inputs (a fixed-size map of its input_size entries).
template <int B, class Model, class Data, class Inputs>
struct BodyTerms {
  static constexpr int body = B;
  static constexpr int nm = Model::nm;
  using Scalar = typename Model::Scalar;
  const Model& model;
  Data& data;
  Scalar time;
  const Inputs& inputs;
};

template <class E>
constexpr bool reads_last_solve() {
  if constexpr (requires { E::reads_last_solve; }) return E::reads_last_solve;
  else return false;
}

/// The body whose modal stiffness effect E provides, or -1.
template <class E>
constexpr int stiffened_body_of() {
  if constexpr (requires { E::stiffened_body; }) return E::stiffened_body;
  else return -1;
}

template <class E, class T>
concept BodyEffect = requires(const E& e, T& terms) { e.apply(terms); };
template <class E, class SceneT, class DataT, class In>
concept SceneEffect = requires(const E& e, const SceneT& s, DataT& d, const In& in) { e.apply_scene(s, d, in); };

/// Generalized force of a wrench at attachment node k (force F, torque T, both global), the
/// transpose of the node's Jacobian (theory brief section 6): the node moves by
/// delta r_k = delta r - A x_k~ delta pi' + A Phi_k delta a and turns by A (delta pi' + Psi_k delta a).
template <int NM, class S>
void add_node_wrench(const body::AttachmentNode<NM, S>& node, body::FlexibleBodyData<NM, S>& d, const Vector3<S>& F,
                     const Vector3<S>& T) noexcept {
  const Vector3<S> F_b = d.A.transpose() * F, T_b = d.A.transpose() * T;
  const Vector3<S> x = node.s + modal_product(node.Phi, d.a);
  d.f_y.template head<3>() += F;
  d.f_y.template tail<3>() += x.cross(F_b) + T_b;
  if constexpr (NM > 0) {
    d.f_a.noalias() += node.Phi.transpose() * F_b;
    d.f_a.noalias() += node.Psi.transpose() * T_b;
  }
}

}  // namespace flexcond::effects
