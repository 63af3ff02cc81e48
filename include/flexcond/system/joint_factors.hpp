#pragma once
// The joint contract the condensed solvers rely on: each body side's modal Jacobian block comes
// factored through the mode rows of the joint's node k, Ja = Ca [Phi_k; Psi_k] (joints/joint.hpp).
// The Gram form of the condensation reads only Ca, the conventional solve and the residual only
// Ja, so a user joint that fills one without the other gives wrong accelerations in one of them,
// silently. Checked once per state an integrator meets first (integrators/common.hpp,
// check_assembled), after the kinematic evaluation.
#include <algorithm>
#include <cmath>

#include "flexcond/core/static_for.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::system {

namespace detail {
/// Whether one flexible side's Ja (R x n) equals Ca [Phi; Psi] (R x 6 times 3 x n twice) of its
/// node to 1e-9 (100 epsilons in float) of the blocks' scale. Sized at run time and in plain
/// loops (no temporaries): one instantiation per scalar serves every joint and mode count.
template <class S>
bool side_factored(const Eigen::Ref<const MatrixX<S>>& Ja, const Eigen::Ref<const MatrixX<S>>& Ca,
                   const Eigen::Ref<const MatrixX<S>>& Phi, const Eigen::Ref<const MatrixX<S>>& Psi) noexcept {
  S gap = S(0), modes = S(0);
  for (Eigen::Index c = 0; c < Ja.cols(); ++c) {
    for (int k = 0; k < 3; ++k) modes = std::max({modes, std::abs(Phi(k, c)), std::abs(Psi(k, c))});
    for (Eigen::Index r = 0; r < Ja.rows(); ++r) {
      S factored = S(0);
      for (int k = 0; k < 3; ++k) factored += Ca(r, k) * Phi(k, c) + Ca(r, 3 + k) * Psi(k, c);
      const S diff = std::abs(Ja(r, c) - factored);
      if (!std::isfinite(diff)) return false;
      gap = std::max(gap, diff);
    }
  }
  const S scale = Ja.cwiseAbs().maxCoeff() + Ca.cwiseAbs().maxCoeff() * modes;
  return gap <= tolerance_for<S>(1e-9, 100.0) * scale;
}
}  // namespace detail

/// The first joint (scene index) whose Ja differs from Ca [Phi_k; Psi_k] on a flexible side at
/// the last evaluation into data (detail::side_factored); -1 if every joint holds to it.
template <class SceneT>
int first_inconsistent_joint(const SceneT& scene, const SceneData<SceneT>& data) noexcept {
  using S = typename SceneT::Scalar;
  int found = -1;
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    if (found >= 0) return;
    const auto& joint = hana::at_c<j>(scene.joints);
    const auto& blocks = hana::at_c<j>(data.joints);
    using JointT = std::decay_t<decltype(joint)>;
    auto check_side = [&](auto body_c, int node, const auto& Ja, const auto& Ca) {
      constexpr int b = decltype(body_c)::value;
      if constexpr (b >= 0 && SceneT::nm[b] > 0) {
        const auto& m = body::model_of(hana::at_c<b>(scene.bodies));
        if (node < 0 || node >= m.num_nodes()) return;  // make_scene names a bad node
        if (!detail::side_factored<S>(Ja, Ca, m.nodes[node].Phi, m.nodes[node].Psi)) found = j;
      }
    };
    check_side(std::integral_constant<int, JointT::body_i>{}, joint.node_i, blocks.Ja_i, blocks.Ca_i);
    check_side(std::integral_constant<int, JointT::body_j>{}, joint.node_j, blocks.Ja_j, blocks.Ca_j);
  });
  return found;
}

}  // namespace flexcond::system
