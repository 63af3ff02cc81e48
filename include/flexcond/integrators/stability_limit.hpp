#pragma once
// Stability limits of the explicit methods. On the linearised undamped system every mode is
// lambda = +-i omega with omega <= omega_max = max over bodies of FlexibleBodyModel::max_frequency
// (joints only restrict the motion). A method is stable while h lambda stays in its region:
// RK4 reaches |h lambda| = 2.78 on the negative real axis and 2 sqrt(2) on the imaginary axis,
// so h omega_max <= 2.78 also covers light modal damping.
#include <algorithm>
#include <limits>

#include "flexcond/system/scene.hpp"

namespace flexcond::integrators {

inline constexpr double rk4_stability_radius = 2.78;

/// Upper bound of the scene's linearised frequencies (rad/s); 0 for rigid scenes.
template <class SceneT>
double max_frequency(const SceneT& scene) noexcept {
  double w = 0.0;
  static_for<SceneT::num_bodies>([&](auto bc) {
    w = std::max(w, static_cast<double>(system::hana::at_c<decltype(bc)::value>(scene.bodies).max_frequency));
  });
  return w;
}

/// Largest stable RK4 step for the scene (infinity for a rigid scene).
template <class SceneT>
double rk4_step_limit(const SceneT& scene) noexcept {
  const double w = max_frequency(scene);
  return w > 0.0 ? rk4_stability_radius / w : std::numeric_limits<double>::infinity();
}

}  // namespace flexcond::integrators
