#pragma once
// Stability limits of the explicit methods. Linearised, each elastic mode of a body has
// eigenvalues lambda = omega (-zeta +- i sqrt(1 - zeta^2)) with omega <= the body's
// FlexibleBodyModel::max_frequency (joints only restrict the motion; stiffness from joint
// forces, gravity or rotation is not included). RK4 is stable while h lambda stays in its
// region, whose boundary is 2 sqrt(2) from the origin on the imaginary axis, 2.785 on the
// negative real axis and at least 2.616 in between (at zeta ~ 0.53). Hence per body
// h |lambda|_max <= 2.78 for zeta <= 0.3 and <= 2.61 otherwise, with |lambda|_max = omega for
// zeta <= 1 and omega (zeta + sqrt(zeta^2 - 1)) for overdamped modes.
// Computed in double whatever the scene's scalar: it runs once, when an integrator is made.
#include <algorithm>
#include <cmath>
#include <limits>

#include "flexcond/effects/damping.hpp"
#include "flexcond/system/scene.hpp"

namespace flexcond::integrators {

/// Largest modal damping ratio zeta = D_ii / (2 omega_i) of a body (0 for a rigid body), with D
/// its whole modal damping (the model's and the scene's damping effects, effects/damping.hpp).
template <class Model>
double max_damping_ratio(const Model& m, const typename Model::ModalVector& damping) noexcept {
  double zeta = 0.0;
  for (int i = 0; i < Model::nm; ++i)
    if (m.omega2[i] > 0.0) zeta = std::max(zeta, static_cast<double>(damping[i]) / (2.0 * std::sqrt(m.omega2[i])));
  return zeta;
}

/// Largest stable RK4 step for the scene (infinity for a rigid scene).
template <class SceneT>
double rk4_step_limit(const SceneT& scene) noexcept {
  double h = std::numeric_limits<double>::infinity();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    const auto& m = system::hana::at_c<b>(scene.bodies);
    const double w = static_cast<double>(m.max_frequency), zeta = max_damping_ratio(m, effects::total_modal_damping<b>(scene));
    if (!(w > 0.0)) return;
    const double lambda = zeta > 1.0 ? w * (zeta + std::sqrt(zeta * zeta - 1.0)) : w;
    h = std::min(h, (zeta <= 0.3 ? 2.78 : 2.61) / lambda);
  });
  return h;
}

}  // namespace flexcond::integrators
