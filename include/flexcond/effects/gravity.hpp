#pragma once
// Uniform gravity as the gradient of V = -g^T (m r + A s(a)), s(a) = S0 + M_ua a the body's
// first moment (consistent FE mass), so it is exactly conservative:
//   Q = [m g;  s(a) x (A^T g);  M_ua^T A^T g].
#include "flexcond/core/precompiled_kernels.hpp"
#include "flexcond/effects/effect.hpp"

namespace flexcond::effects {

/// Q of one body in gravity g (per mode count, not per body: Gravity::apply is instantiated for
/// every body index of a scene, this once per body shape).
template <int NM, class S>
void add_gravity_forces(const Vector3<S>& g, const body::FlexibleBodyModel<NM, S>& m,
                        body::FlexibleBodyData<NM, S>& d) noexcept {
  const Vector3<S> g_body = d.A.transpose() * g;
  const Vector3<S> s = m.first_moment + modal_product(m.M_ua, d.a);
  d.f_y.template head<3>() += m.mass * g;
  d.f_y.template tail<3>() += s.cross(g_body);
  d.f_a.noalias() += m.M_ua.transpose() * g_body;
}

/// A body effect on every body. g is set-up data in double; it acts in the bodies' scalar S.
struct Gravity {
  Vector3d g = Vector3d(0.0, -9.81, 0.0);

  template <class T>
  void apply(T& t) const noexcept {
    add_gravity_forces(Vector3<typename T::Scalar>(g.template cast<typename T::Scalar>()), t.model, t.data);
  }
  template <int NM, class S>
  S potential(const body::FlexibleBodyModel<NM, S>& m, const body::FlexibleBodyData<NM, S>& d) const noexcept {
    const Vector3<S> s = m.first_moment + modal_product(m.M_ua, d.a);
    return -g.template cast<S>().dot(m.mass * d.r + d.A * s);
  }
};

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
#define FLEXCOND_GRAVITY_KERNELS(NM, S)                                                              \
  FLEXCOND_KERNEL_LINKAGE template void add_gravity_forces<NM, S>(                                   \
      const Vector3<S>&, const body::FlexibleBodyModel<NM, S>&, body::FlexibleBodyData<NM, S>&) noexcept;
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_GRAVITY_KERNELS)
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_GRAVITY_KERNELS)
#endif
#undef FLEXCOND_GRAVITY_KERNELS
#endif

}  // namespace flexcond::effects
