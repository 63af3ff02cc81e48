#pragma once
// Products with the evaluated system matrices, read from the body and joint blocks (no assembly):
// the constraint rate c_dot = Phi_q v and the residual of the constrained equations of motion
//   r_v = f - M x - Phi_q^T lambda,   r_c = gamma - Phi_q x,
// which Newton iterations on a frozen factorisation correct.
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

/// c_dot = Phi_q v + c_t for the rows evaluated last (c_t: driven joints' explicit time rate).
template <class SceneT>
void constraint_rate(const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                     Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot) noexcept {
  if constexpr (SceneT::rheonomic) c_dot = data.c_t;
  else c_dot.setZero();
  detail::for_each_joint_side(data, [&](auto rc, auto gc, const auto& Jy, const auto& Ja, auto oc, auto nmc) {
    constexpr int R = decltype(rc)::value, g = decltype(gc)::value, o = decltype(oc)::value, NM = decltype(nmc)::value;
    c_dot.template segment<R>(g).noalias() += Jy * v.template segment<6>(o);
    c_dot.template segment<R>(g).noalias() += Ja * v.template segment<NM>(o + 6);
  });
}

/// r_v = f - M x - Phi_q^T lambda and r_c = gamma - Phi_q x at the state evaluated last.
template <class SceneT>
void dynamic_residual(const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& x,
                      const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& lambda, Eigen::Ref<VectorX<typename SceneT::Scalar>> r_v,
                      Eigen::Ref<VectorX<typename SceneT::Scalar>> r_c) noexcept {
  using S = typename SceneT::Scalar;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
    const auto& d = hana::at_c<b>(data.bodies);
    const Vector6<S> y = x.template segment<6>(o);
    const VectorN<S, NM> a = x.template segment<NM>(o + 6);
    r_v.template segment<6>(o) = d.f_y;
    r_v.template segment<6>(o).noalias() -= d.M_yy * y;
    r_v.template segment<6>(o).noalias() -= d.M_ya * a;
    r_v.template segment<NM>(o + 6) = d.f_a - a;  // M_aa = I
    r_v.template segment<NM>(o + 6).noalias() -= d.M_ya.transpose() * y;
  });
  r_c = data.gamma;
  detail::for_each_joint_side(data, [&](auto rc, auto gc, const auto& Jy, const auto& Ja, auto oc, auto nmc) {
    constexpr int R = decltype(rc)::value, g = decltype(gc)::value, o = decltype(oc)::value, NM = decltype(nmc)::value;
    const VectorN<S, R> l = lambda.template segment<R>(g);
    r_c.template segment<R>(g).noalias() -= Jy * x.template segment<6>(o);
    r_c.template segment<R>(g).noalias() -= Ja * x.template segment<NM>(o + 6);
    r_v.template segment<6>(o).noalias() -= Jy.transpose() * l;
    r_v.template segment<NM>(o + 6).noalias() -= Ja.transpose() * l;
  });
}

}  // namespace flexcond::system
