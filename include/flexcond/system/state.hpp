#pragma once
// The scene's state vectors and the kinematic map q_dot(q, v):
// r_dot as is, p_dot = 1/2 p (x) (0, omega'), a_dot as is.
#include "flexcond/system/scene.hpp"

namespace flexcond::system {

struct State {
  double t = 0.0;
  Eigen::VectorXd q, v;  ///< per body [r; p (w,x,y,z); a] and [r_dot; omega'; a_dot]
};

/// All bodies at the origin, unrotated, undeformed, at rest.
template <class SceneT>
State initial_state(const SceneT&) {
  State s;
  s.q = Eigen::VectorXd::Zero(SceneT::nq);
  s.v = Eigen::VectorXd::Zero(SceneT::nv);
  for (int b = 0; b < SceneT::num_bodies; ++b) s.q[SceneT::q_offset(b) + 3] = 1.0;
  return s;
}

template <class SceneT>
void position_rate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                   Eigen::Ref<Eigen::VectorXd> q_dot) noexcept {
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const int oq = SceneT::q_offset(b), ov = SceneT::v_offset(b), nm = SceneT::nm[b];
    q_dot.segment<3>(oq) = v.segment<3>(ov);
    const Eigen::Quaterniond p(q[oq + 3], q[oq + 4], q[oq + 5], q[oq + 6]);
    const Eigen::Quaterniond w(0.0, v[ov + 3], v[ov + 4], v[ov + 5]);
    const Eigen::Quaterniond pd = p * w;
    q_dot[oq + 3] = 0.5 * pd.w();
    q_dot.segment<3>(oq + 4) = 0.5 * pd.vec();
    q_dot.segment(oq + 7, nm) = v.segment(ov + 6, nm);
  }
}

/// q <- q (+) delta with delta = [delta r; delta pi' (body frame); delta a] per body.
template <class SceneT>
void retract(Eigen::Ref<Eigen::VectorXd> q, const Eigen::Ref<const Eigen::VectorXd>& delta) noexcept {
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const int oq = SceneT::q_offset(b), ov = SceneT::v_offset(b), nm = SceneT::nm[b];
    q.segment<3>(oq) += delta.segment<3>(ov);
    const Eigen::Vector3d dpi = delta.segment<3>(ov + 3);
    const double angle = dpi.norm();
    const Eigen::Quaterniond dq = angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, dpi / angle))
                                              : Eigen::Quaterniond::Identity();
    const Eigen::Quaterniond p = (Eigen::Quaterniond(q[oq + 3], q[oq + 4], q[oq + 5], q[oq + 6]) * dq).normalized();
    q[oq + 3] = p.w();
    q.segment<3>(oq + 4) = p.vec();
    q.segment(oq + 7, nm) += delta.segment(ov + 6, nm);
  }
}

/// Unit quaternions again after an update that does not preserve the norm.
template <class SceneT>
void normalize_quaternions(Eigen::Ref<Eigen::VectorXd> q) noexcept {
  for (int b = 0; b < SceneT::num_bodies; ++b) q.segment<4>(SceneT::q_offset(b) + 3).normalize();
}

}  // namespace flexcond::system
