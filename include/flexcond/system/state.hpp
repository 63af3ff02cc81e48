#pragma once
// The scene's state, sized by the scene's type, and the kinematic map q_dot(q, v):
// r_dot as is, p_dot = 1/2 p (x) (0, omega'), a_dot as is.
#include "flexcond/system/scene.hpp"

namespace flexcond::system {

/// Generalized coordinates q = per body [r (3); p (w, x, y, z); a (NM)] and velocities
/// v = per body [r_dot (global, 3); omega' (body frame, 3); a_dot (NM)], fixed-size vectors of
/// the scene's nq and nv. Read and write them through the accessors by body, not raw offsets.
template <class SceneT>
struct State {
  using Scene = SceneT;
  using Scalar = typename SceneT::Scalar;
  using PositionVector = VectorN<Scalar, SceneT::nq>;
  using VelocityVector = VectorN<Scalar, SceneT::nv>;
  template <int B> using ModalVector = VectorN<Scalar, SceneT::nm[B]>;

  /// Time in the scene's scalar too: the integrators advance it by their step h, which they take in
  /// that scalar (in float it resolves t to 6e-8 t, ~1e-6 s after 10 s).
  Scalar t = Scalar(0);
  PositionVector q = PositionVector::Zero();
  VelocityVector v = VelocityVector::Zero();

  // Body b's parts of q and v (fixed-size segments).
  auto position(int b) noexcept { return q.template segment<3>(SceneT::q_offset(b)); }
  auto position(int b) const noexcept { return q.template segment<3>(SceneT::q_offset(b)); }
  Quaternion<Scalar> rotation(int b) const noexcept {
    const int o = SceneT::q_offset(b) + 3;
    return Quaternion<Scalar>(q[o], q[o + 1], q[o + 2], q[o + 3]);
  }
  void set_rotation(int b, const Quaternion<Scalar>& p) noexcept {
    const int o = SceneT::q_offset(b) + 3;
    q[o] = p.w();
    q.template segment<3>(o + 1) = p.vec();
  }
  template <int B> auto modes() noexcept { return q.template segment<SceneT::nm[B]>(SceneT::q_offset(B) + 7); }
  template <int B> auto modes() const noexcept { return q.template segment<SceneT::nm[B]>(SceneT::q_offset(B) + 7); }
  auto velocity(int b) noexcept { return v.template segment<3>(SceneT::v_offset(b)); }
  auto velocity(int b) const noexcept { return v.template segment<3>(SceneT::v_offset(b)); }
  auto angular_velocity(int b) noexcept { return v.template segment<3>(SceneT::v_offset(b) + 3); }
  auto angular_velocity(int b) const noexcept { return v.template segment<3>(SceneT::v_offset(b) + 3); }
  template <int B> auto modal_velocities() noexcept { return v.template segment<SceneT::nm[B]>(SceneT::v_offset(B) + 6); }
  template <int B> auto modal_velocities() const noexcept {
    return v.template segment<SceneT::nm[B]>(SceneT::v_offset(B) + 6);
  }
};

/// All bodies at the origin, unrotated, undeformed, at rest.
template <class SceneT>
State<SceneT> initial_state(const SceneT&) {
  State<SceneT> s;
  for (int b = 0; b < SceneT::num_bodies; ++b) s.set_rotation(b, Quaternion<typename SceneT::Scalar>::Identity());
  return s;
}

template <class SceneT>
void position_rate(const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q,
                   const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                   Eigen::Ref<VectorX<typename SceneT::Scalar>> q_dot) noexcept {
  using S = typename SceneT::Scalar;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, oq = SceneT::q_offset(b), ov = SceneT::v_offset(b), nm = SceneT::nm[b];
    q_dot.template segment<3>(oq) = v.template segment<3>(ov);
    const Quaternion<S> p(q[oq + 3], q[oq + 4], q[oq + 5], q[oq + 6]);
    const Quaternion<S> w(S(0), v[ov + 3], v[ov + 4], v[ov + 5]);
    const Quaternion<S> pd = p * w;
    q_dot[oq + 3] = S(0.5) * pd.w();
    q_dot.template segment<3>(oq + 4) = S(0.5) * pd.vec();
    q_dot.template segment<nm>(oq + 7) = v.template segment<nm>(ov + 6);
  });
}

/// q <- q (+) delta with delta = [delta r; delta pi' (body frame); delta a] per body.
/// A non-finite rotation increment makes the quaternion non-finite (never silently the identity).
template <class SceneT>
void retract(Eigen::Ref<VectorX<typename SceneT::Scalar>> q,
             const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& delta) noexcept {
  using S = typename SceneT::Scalar;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, oq = SceneT::q_offset(b), ov = SceneT::v_offset(b), nm = SceneT::nm[b];
    q.template segment<3>(oq) += delta.template segment<3>(ov);
    const Vector3<S> dpi = delta.template segment<3>(ov + 3);
    const S angle = dpi.norm();
    Quaternion<S> dq = Quaternion<S>::Identity();
    if (angle > S(0)) dq = Quaternion<S>(AngleAxis<S>(angle, dpi / angle));
    else if (!(angle == S(0))) dq.coeffs().setConstant(angle);  // NaN stays NaN
    const Quaternion<S> p = (Quaternion<S>(q[oq + 3], q[oq + 4], q[oq + 5], q[oq + 6]) * dq).normalized();
    q[oq + 3] = p.w();
    q.template segment<3>(oq + 4) = p.vec();
    q.template segment<nm>(oq + 7) += delta.template segment<nm>(ov + 6);
  });
}

/// Unit quaternions again after an update that does not preserve the norm.
template <class SceneT>
void normalize_quaternions(Eigen::Ref<VectorX<typename SceneT::Scalar>> q) noexcept {
  static_for<SceneT::num_bodies>(
      [&](auto bc) { q.template segment<4>(SceneT::q_offset(decltype(bc)::value) + 3).normalize(); });
}

}  // namespace flexcond::system
