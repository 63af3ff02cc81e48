#pragma once
// Baumgarte (1972) drift control: solve c_ddot + 2 alpha c_dot + beta^2 c = 0 instead of
// c_ddot = 0, so the drift of an acceleration-level solve decays instead of growing.
#include "flexcond/system/residual.hpp"

namespace flexcond::stabilization {

/// In the scene's scalar S; Baumgarte is the double one.
template <class S>
struct BasicBaumgarte {
  S alpha = S(0);  ///< 1/s, damping of the violation; 0 with beta = 0: off
  S beta = S(0);   ///< 1/s, its stiffness (rad/s)
  bool enabled() const noexcept { return alpha != S(0) || beta != S(0); }
};
using Baumgarte = BasicBaumgarte<double>;

/// gamma <- gamma - 2 alpha c_dot - beta^2 c at the state evaluated last; c_dot is scratch (nc).
template <class SceneT>
void apply_baumgarte(system::SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                     const BasicBaumgarte<typename SceneT::Scalar>& bg, Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot) noexcept {
  if (!bg.enabled()) return;
  system::constraint_rate(data, v, c_dot);
  data.gamma.noalias() -= (typename SceneT::Scalar(2) * bg.alpha) * c_dot;
  data.gamma.noalias() -= (bg.beta * bg.beta) * data.value;
}

}  // namespace flexcond::stabilization
