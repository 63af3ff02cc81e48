#pragma once
// Products with the evaluated system matrices, read from the body and joint blocks (no assembly):
// the constraint rate c_dot = Phi_q v and the residual of the constrained equations of motion
//   r_v = f - M x - Phi_q^T lambda,   r_c = gamma - Phi_q x,
// which Newton iterations on a frozen factorisation correct.
#include "flexcond/core/precompiled_kernels.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::system {

namespace detail {
/// f(j, R, row offset, Jy, Ja, body offset in v, NM) for each body side of each joint.
template <class SceneT, class F>
void for_each_joint_side(const SceneData<SceneT>& data, F&& f) noexcept {
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value, bi = SceneT::side_i[j], bj = SceneT::side_j[j];
    const auto& jb = hana::at_c<j>(data.joints);
    if constexpr (bi >= 0)
      f(std::integral_constant<int, SceneT::rows[j]>{}, std::integral_constant<int, SceneT::row_offset(j)>{},
        jb.Jy_i, jb.Ja_i, std::integral_constant<int, SceneT::v_offset(bi)>{},
        std::integral_constant<int, SceneT::nm[bi]>{});
    if constexpr (bj >= 0)
      f(std::integral_constant<int, SceneT::rows[j]>{}, std::integral_constant<int, SceneT::row_offset(j)>{},
        jb.Jy_j, jb.Ja_j, std::integral_constant<int, SceneT::v_offset(bj)>{},
        std::integral_constant<int, SceneT::nm[bj]>{});
  });
}
}  // namespace detail

namespace detail {
/// c_dot_j += Jy v_y + Ja v_a for one body side of a joint (v: the body's 6 + NM velocities).
template <int R, int NM, class S>
void add_side_rate(const Eigen::Matrix<S, R, 6>& Jy, const Eigen::Matrix<S, R, NM>& Ja, const S* v, S* c_dot) noexcept {
  const Eigen::Map<const VectorN<S, 6 + NM>> vb(v);
  Eigen::Map<VectorN<S, R>> cb(c_dot);
  cb.noalias() += Jy * vb.template head<6>();
  if constexpr (NM > 0) cb.noalias() += Ja * vb.template tail<NM>();
}

/// c_dot of joint J, Phi_q,J v + c_t,J, from its evaluated blocks (v: all velocities).
template <int J, class SceneT>
void joint_rate(const SceneData<SceneT>& data, const typename SceneT::Scalar* v, typename SceneT::Scalar* c_dot) noexcept {
  constexpr int bi = SceneT::side_i[J], bj = SceneT::side_j[J], R = SceneT::rows[J];
  const auto& jb = hana::at_c<J>(data.joints);
  Eigen::Map<VectorN<typename SceneT::Scalar, R>> cb(c_dot);
  if constexpr (SceneT::rheonomic) cb = data.c_t.template segment<R>(SceneT::row_offset(J));
  else cb.setZero();
  if constexpr (bi >= 0) add_side_rate(jb.Jy_i, jb.Ja_i, v + SceneT::v_offset(bi), c_dot);
  if constexpr (bj >= 0) add_side_rate(jb.Jy_j, jb.Ja_j, v + SceneT::v_offset(bj), c_dot);
}

/// One body's rows of r_v = f - M x (M_aa = I); x and r_v: the body's 6 + NM entries.
template <int NM, class S>
void body_residual(const body::FlexibleBodyData<NM, S>& d, const S* x, S* r_v) noexcept {
  const Eigen::Map<const VectorN<S, 6 + NM>> xb(x);
  Eigen::Map<VectorN<S, 6 + NM>> rb(r_v);
  const Vector6<S> y = xb.template head<6>();
  const VectorN<S, NM> a = xb.template tail<NM>();
  rb.template head<6>() = d.f_y;
  rb.template head<6>().noalias() -= d.M_yy * y;
  if constexpr (NM > 0) rb.template head<6>().noalias() -= d.M_ya * a;
  rb.template tail<NM>() = d.f_a - a;
  rb.template tail<NM>().noalias() -= d.M_ya.transpose() * y;
}

/// One body side of a joint: r_c -= Jy x_y + Ja x_a and r_v -= [Jy Ja]^T lambda.
template <int R, int NM, class S>
void side_residual(const Eigen::Matrix<S, R, 6>& Jy, const Eigen::Matrix<S, R, NM>& Ja, const S* x, const S* lambda,
                   S* r_v, S* r_c) noexcept {
  const Eigen::Map<const VectorN<S, 6 + NM>> xb(x);
  const Eigen::Map<const VectorN<S, R>> l(lambda);
  Eigen::Map<VectorN<S, 6 + NM>> rb(r_v);
  Eigen::Map<VectorN<S, R>> cb(r_c);
  cb.noalias() -= Jy * xb.template head<6>();
  if constexpr (NM > 0) cb.noalias() -= Ja * xb.template tail<NM>();
  rb.template head<6>().noalias() -= Jy.transpose() * l;
  rb.template tail<NM>().noalias() -= Ja.transpose() * l;
}
}  // namespace detail

/// c_dot = Phi_q v + c_t for the rows evaluated last (c_t: driven joints' explicit time rate).
template <class SceneT>
void constraint_rate(const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                     Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot) noexcept {
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    detail::joint_rate<j>(data, v.data(), c_dot.data() + SceneT::row_offset(j));
  });
}

/// r_v = f - M x - Phi_q^T lambda and r_c = gamma - Phi_q x at the state evaluated last.
template <class SceneT>
void dynamic_residual(const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& x,
                      const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& lambda, Eigen::Ref<VectorX<typename SceneT::Scalar>> r_v,
                      Eigen::Ref<VectorX<typename SceneT::Scalar>> r_c) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, o = SceneT::v_offset(b);
    detail::body_residual(hana::at_c<b>(data.bodies), x.data() + o, r_v.data() + o);
  });
  r_c = data.gamma;
  detail::for_each_joint_side(data, [&](auto, auto gc, const auto& Jy, const auto& Ja, auto oc, auto) {
    constexpr int g = decltype(gc)::value, o = decltype(oc)::value;
    detail::side_residual(Jy, Ja, x.data() + o, lambda.data() + g, r_v.data() + o, r_c.data() + g);
  });
}

/// The right-hand side whose solution with an iteration matrix factored at this evaluation is the
/// Newton iterate itself, not its correction: with W = [M + diag(shift), Phi_q^T; Phi_q, -E] (E:
/// the unit pivots of removed rows, for_each_removed_row) and the residual r at (x, lambda),
/// x + W^-1 r = W^-1 (r + W (x, lambda)) = W^-1 (f + shift x, gamma - E lambda). That replaces the
/// residual's products with the mass and Jacobian blocks by one product with the shift (zero on
/// the reference coordinates); a removed row's gamma is zero, its entry -lambda.
template <class SceneT>
void iteration_rhs(const SceneT& scene, const SceneData<SceneT>& data,
                   const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& shift,
                   const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& x,
                   const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& lambda, Eigen::Ref<VectorX<typename SceneT::Scalar>> r_v,
                   Eigen::Ref<VectorX<typename SceneT::Scalar>> r_c) noexcept {
  r_v = shift.cwiseProduct(x);
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, o = SceneT::v_offset(b), NM = SceneT::nm[b];
    const auto& d = hana::at_c<b>(data.bodies);
    r_v.template segment<6>(o) = d.f_y;  // the shift is zero there
    if constexpr (NM > 0) r_v.template segment<NM>(o + 6) += d.f_a;
  });
  r_c = data.gamma;
  for_each_removed_row(scene, [&](int g, auto, int) { r_c[g] -= lambda[g]; });
}

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
// Per mode count, and per joint side of R rows.
#define FLEXCOND_SIDE_KERNELS(NM, S, R)                                                                       \
  FLEXCOND_KERNEL_LINKAGE template void detail::add_side_rate<R, NM, S>(                                      \
      const Eigen::Matrix<S, R, 6>&, const Eigen::Matrix<S, R, NM>&, const S*, S*) noexcept;                  \
  FLEXCOND_KERNEL_LINKAGE template void detail::side_residual<R, NM, S>(                                      \
      const Eigen::Matrix<S, R, 6>&, const Eigen::Matrix<S, R, NM>&, const S*, const S*, S*, S*) noexcept;
#define FLEXCOND_RESIDUAL_KERNELS(NM, S)                                                                      \
  FLEXCOND_KERNEL_LINKAGE template void detail::body_residual<NM, S>(const body::FlexibleBodyData<NM, S>&,    \
                                                                     const S*, S*) noexcept;                  \
  FLEXCOND_FOR_EACH_JOINT_ROWS(FLEXCOND_SIDE_KERNELS, NM, S)
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_RESIDUAL_KERNELS)
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_SCENE)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_RESIDUAL_KERNELS)
#endif
#undef FLEXCOND_RESIDUAL_KERNELS
#undef FLEXCOND_SIDE_KERNELS
#endif

}  // namespace flexcond::system
