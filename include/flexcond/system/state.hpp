#pragma once
// The scene's state, sized by the scene's type, and the kinematic map q_dot(q, v):
// r_dot as is, p_dot = 1/2 p (x) (0, omega'), a_dot as is.
#include "flexcond/core/precompiled_kernels.hpp"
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

namespace detail {
/// One body's q_dot from its q (7 + NM) and v (6 + NM) segments.
template <int NM, class S>
void body_position_rate(const S* q, const S* v, S* q_dot) noexcept {
  const Eigen::Map<const VectorN<S, 7 + NM>> qb(q);
  const Eigen::Map<const VectorN<S, 6 + NM>> vb(v);
  Eigen::Map<VectorN<S, 7 + NM>> qd(q_dot);
  qd.template head<3>() = vb.template head<3>();
  const Quaternion<S> p(qb[3], qb[4], qb[5], qb[6]);
  const Quaternion<S> w(S(0), vb[3], vb[4], vb[5]);
  const Quaternion<S> pd = p * w;
  qd[3] = S(0.5) * pd.w();
  qd.template segment<3>(4) = S(0.5) * pd.vec();
  qd.template tail<NM>() = vb.template tail<NM>();
}

/// One body's q (7 + NM) <- q (+) delta (6 + NM).
template <int NM, class S>
void body_retract(S* q, const S* delta) noexcept {
  Eigen::Map<VectorN<S, 7 + NM>> qb(q);
  const Eigen::Map<const VectorN<S, 6 + NM>> db(delta);
  qb.template head<3>() += db.template head<3>();
  const Vector3<S> dpi = db.template segment<3>(3);
  const S angle2 = dpi.squaredNorm();
  Quaternion<S> dq = Quaternion<S>::Identity();
  if (angle2 < S(0.04)) {
    // exp(dpi / 2) = [cos(t/2); sin(t/2)/t dpi], t = |dpi| < 0.2, as series in y = t^2/4 to y^5:
    // the first term left out is below y^6/12! < 3e-21 (no square root, division or libm call).
    const S y = S(0.25) * angle2;
    dq.w() = S(1) + y * (S(-1) / 2 + y * (S(1) / 24 + y * (S(-1) / 720 + y * (S(1) / 40320 + y * (S(-1) / 3628800)))));
    const S half_sinc =
        S(0.5) * (S(1) + y * (S(-1) / 6 + y * (S(1) / 120 + y * (S(-1) / 5040 + y * (S(1) / 362880 + y * (S(-1) / 39916800))))));
    dq.vec() = half_sinc * dpi;
  } else {
    const S angle = std::sqrt(angle2);
    if (angle > S(0)) dq = Quaternion<S>(AngleAxis<S>(angle, dpi / angle));
    else dq.coeffs().setConstant(angle);  // NaN stays NaN
  }
  // p = q dq written out in scalars (Eigen's product stores two halves and reloads them whole).
  const S w = qb[3], x = qb[4], y = qb[5], z = qb[6];
  const S a = dq.w(), b = dq.x(), c = dq.y(), d = dq.z();
  S pw = w * a - x * b - y * c - z * d;
  S px = w * b + x * a + y * d - z * c;
  S py = w * c - x * d + y * a + z * b;
  S pz = w * d + x * c - y * b + z * a;
  // Back to unit norm: 1 / sqrt(1 + e) = 1 - e / 2 to below 4e-17 where |e| < 1e-8 (the drift of
  // products of unit factors), the square root and division elsewhere.
  const S n2 = pw * pw + px * px + py * py + pz * pz, e = n2 - S(1);
  const S scale = std::abs(e) < S(1e-8) ? S(1) - S(0.5) * e : (n2 > S(0) ? S(1) / std::sqrt(n2) : S(1));
  qb[3] = pw * scale;
  qb[4] = px * scale;
  qb[5] = py * scale;
  qb[6] = pz * scale;
  qb.template tail<NM>() += db.template tail<NM>();
}
}  // namespace detail

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
#define FLEXCOND_STATE_KERNELS(NM, S)                                                                 \
  FLEXCOND_KERNEL_LINKAGE template void detail::body_position_rate<NM, S>(const S*, const S*, S*) noexcept; \
  FLEXCOND_KERNEL_LINKAGE template void detail::body_retract<NM, S>(S*, const S*) noexcept;
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_STATE_KERNELS)
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_STATE_KERNELS)
#endif
#undef FLEXCOND_STATE_KERNELS
#endif

template <class SceneT>
void position_rate(const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q,
                   const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                   Eigen::Ref<VectorX<typename SceneT::Scalar>> q_dot) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, oq = SceneT::q_offset(b);
    detail::body_position_rate<SceneT::nm[b]>(q.data() + oq, v.data() + SceneT::v_offset(b), q_dot.data() + oq);
  });
}

/// q <- q (+) delta with delta = [delta r; delta pi' (body frame); delta a] per body.
/// A non-finite rotation increment makes the quaternion non-finite (never silently the identity).
template <class SceneT>
void retract(Eigen::Ref<VectorX<typename SceneT::Scalar>> q,
             const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& delta) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    detail::body_retract<SceneT::nm[b]>(q.data() + SceneT::q_offset(b), delta.data() + SceneT::v_offset(b));
  });
}

/// Unit quaternions again after an update that does not preserve the norm.
template <class SceneT>
void normalize_quaternions(Eigen::Ref<VectorX<typename SceneT::Scalar>> q) noexcept {
  static_for<SceneT::num_bodies>(
      [&](auto bc) { q.template segment<4>(SceneT::q_offset(decltype(bc)::value) + 3).normalize(); });
}

}  // namespace flexcond::system
