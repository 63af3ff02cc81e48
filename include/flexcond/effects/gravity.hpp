#pragma once
// Uniform gravity as the gradient of V = -g^T (m r + A s(a)), s(a) = S0 + M_ua a the body's
// first moment (consistent FE mass), so it is exactly conservative:
//   Q = [m g;  s(a) x (A^T g);  M_ua^T A^T g].
#include "flexcond/effects/effect.hpp"

namespace flexcond::effects {

/// A body effect on every body. g is set-up data in double; it acts in the bodies' scalar S.
struct Gravity {
  Vector3d g = Vector3d(0.0, -9.81, 0.0);

  template <class T>
  void apply(T& t) const noexcept {
    using S = typename T::Scalar;
    const auto& m = t.model;
    auto& d = t.data;
    const Vector3<S> g_s = g.template cast<S>();
    const Vector3<S> g_body = d.A.transpose() * g_s;
    const Vector3<S> s = m.first_moment + m.M_ua * d.a;
    d.f_y.template head<3>() += m.mass * g_s;
    d.f_y.template tail<3>() += s.cross(g_body);
    d.f_a.noalias() += m.M_ua.transpose() * g_body;
  }
  template <int NM, class S>
  S potential(const body::FlexibleBodyModel<NM, S>& m, const body::FlexibleBodyData<NM, S>& d) const noexcept {
    const Vector3<S> s = m.first_moment + m.M_ua * d.a;
    return -g.template cast<S>().dot(m.mass * d.r + d.A * s);
  }
};

}  // namespace flexcond::effects
