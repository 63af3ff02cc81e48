#pragma once
// Joints between attachment nodes of two sides (a body or the ground), composed from three
// constraint primitives: point coincidence (3 rows), perpendicular directions h_i . f_j = 0,
// and a separation perpendicular to a direction (r_j - r_i) . h_i = 0 (1 row each).
// Node frames: the revolute/prismatic axis is the z axis of side i's node frame.
#include "flexcond/joints/node_kinematics.hpp"

namespace flexcond::joints {

inline constexpr int ground = -1;

enum class JointKind { spherical, revolute, fixed, prismatic };

constexpr int joint_rows(JointKind k) {
  return k == JointKind::spherical ? 3 : k == JointKind::fixed ? 6 : 5;
}

/// A joint of kind K between side i (body BI or ground) and side j (body BJ or ground), in the
/// scalar S of the scene's bodies.
template <JointKind K, int BI, int BJ, class S = double>
struct Joint {
  static_assert(BI >= ground && BJ >= ground, "flexcond: joint body index must be >= 0 or joints::ground");
  static_assert(BI != BJ, "flexcond: a joint must connect two different sides");
  static constexpr JointKind kind = K;
  static constexpr int body_i = BI, body_j = BJ;
  static constexpr int rows = joint_rows(K);
  using Scalar = S;
  int node_i = 0, node_j = 0;        ///< attachment node index on each body side
  GroundAnchor<S> anchor{};          ///< world point and frame of a ground side
};

template <int BI, int BJ, class S = double> using Revolute = Joint<JointKind::revolute, BI, BJ, S>;
template <int BI, int BJ, class S = double> using Spherical = Joint<JointKind::spherical, BI, BJ, S>;
template <int BI, int BJ, class S = double> using Fixed = Joint<JointKind::fixed, BI, BJ, S>;
template <int BI, int BJ, class S = double> using Prismatic = Joint<JointKind::prismatic, BI, BJ, S>;

/// Constraint rows of one joint: value c(q), Jacobian blocks per side (c_dot = sum J v), and
/// gamma with J v_dot = gamma (theory brief section 6). Each side's modal block also comes
/// factored through the mode rows of its node k: Ja = Ca [Phi_k; Psi_k], Ca being R x 6 at any
/// mode count (solvers/body_condensation.hpp, Gram form).
template <int R, int NMI, int NMJ, class S = double>
struct JointBlocks {
  Eigen::Matrix<S, R, 1> value = Eigen::Matrix<S, R, 1>::Zero();
  Eigen::Matrix<S, R, 6> Jy_i = Eigen::Matrix<S, R, 6>::Zero(), Jy_j = Eigen::Matrix<S, R, 6>::Zero();
  Eigen::Matrix<S, R, NMI> Ja_i = Eigen::Matrix<S, R, NMI>::Zero();
  Eigen::Matrix<S, R, NMJ> Ja_j = Eigen::Matrix<S, R, NMJ>::Zero();
  Eigen::Matrix<S, R, 6> Ca_i = Eigen::Matrix<S, R, 6>::Zero(), Ca_j = Eigen::Matrix<S, R, 6>::Zero();
  Eigen::Matrix<S, R, 1> gamma = Eigen::Matrix<S, R, 1>::Zero();
};

namespace detail {
template <class B, int NMI, int NMJ, class S>
void put_point(B& out, int row, const NodeVector<NMI, S>& pi, const NodeVector<NMJ, S>& pj) noexcept {
  out.value.template segment<3>(row) = pi.value - pj.value;
  out.Jy_i.template middleRows<3>(row) = pi.J_y;
  out.Ja_i.template middleRows<3>(row) = pi.J_a;
  out.Jy_j.template middleRows<3>(row) = -pj.J_y;
  out.Ja_j.template middleRows<3>(row) = -pj.J_a;
  out.Ca_i.template middleRows<3>(row) = pi.C_a;
  out.Ca_j.template middleRows<3>(row) = -pj.C_a;
  out.gamma.template segment<3>(row) = pj.bias - pi.bias;
}
template <class B, int NMI, int NMJ, class S>
void put_perpendicular(B& out, int row, const NodeDirection<NMI, S>& hi, const NodeDirection<NMJ, S>& fj) noexcept {
  out.value[row] = hi.value.dot(fj.value);
  out.Jy_i.row(row).template head<3>().setZero();
  out.Jy_i.row(row).template tail<3>().noalias() = fj.value.transpose() * hi.J_w;
  out.Ja_i.row(row) = hi.row_a(fj.value);
  out.Jy_j.row(row).template head<3>().setZero();
  out.Jy_j.row(row).template tail<3>().noalias() = hi.value.transpose() * fj.J_w;
  out.Ja_j.row(row) = fj.row_a(hi.value);
  out.Ca_i.row(row) = hi.row_factor(fj.value);
  out.Ca_j.row(row) = fj.row_factor(hi.value);
  out.gamma[row] = -(fj.value.dot(hi.bias) + hi.value.dot(fj.bias) + S(2) * hi.rate.dot(fj.rate));
}
template <class B, int NMI, int NMJ, class S>
void put_separation(B& out, int row, const NodeVector<NMI, S>& pi, const NodeVector<NMJ, S>& pj,
                    const NodeDirection<NMI, S>& hi) noexcept {
  const Vector3<S> d = pj.value - pi.value, d_dot = pj.rate - pi.rate;
  out.value[row] = d.dot(hi.value);
  out.Jy_i.row(row).noalias() = -hi.value.transpose() * pi.J_y;
  out.Jy_i.row(row).template tail<3>().noalias() += d.transpose() * hi.J_w;
  out.Ja_i.row(row) = hi.row_a(d);
  out.Ja_i.row(row).noalias() -= hi.value.transpose() * pi.J_a;
  out.Jy_j.row(row).noalias() = hi.value.transpose() * pj.J_y;
  out.Ja_j.row(row).noalias() = hi.value.transpose() * pj.J_a;
  out.Ca_i.row(row) = hi.row_factor(d);
  out.Ca_i.row(row).noalias() -= hi.value.transpose() * pi.C_a;
  out.Ca_j.row(row).noalias() = hi.value.transpose() * pj.C_a;
  out.gamma[row] = -(hi.value.dot(pj.bias - pi.bias) + d.dot(hi.bias) + S(2) * d_dot.dot(hi.rate));
}
}  // namespace detail

/// Evaluates a joint given two sides. A side provides point() and direction(h0) as NodeVectors.
template <JointKind K, int BI, int BJ, class S, class SideI, class SideJ, class B>
void evaluate_joint(const Joint<K, BI, BJ, S>&, const SideI& si, const SideJ& sj, B& out) noexcept {
  const Vector3<S> ex = Vector3<S>::UnitX(), ey = Vector3<S>::UnitY(), ez = Vector3<S>::UnitZ();
  if constexpr (K == JointKind::spherical) {
    detail::put_point(out, 0, si.point(), sj.point());
  } else if constexpr (K == JointKind::revolute) {
    detail::put_point(out, 0, si.point(), sj.point());
    const auto hi = si.direction(ez);
    detail::put_perpendicular(out, 3, hi, sj.direction(ex));
    detail::put_perpendicular(out, 4, hi, sj.direction(ey));
  } else if constexpr (K == JointKind::fixed) {
    detail::put_point(out, 0, si.point(), sj.point());
    detail::put_perpendicular(out, 3, si.direction(ex), sj.direction(ey));
    detail::put_perpendicular(out, 4, si.direction(ey), sj.direction(ez));
    detail::put_perpendicular(out, 5, si.direction(ez), sj.direction(ex));
  } else {  // prismatic along z_i: orientation locked, separation only along z_i
    const auto xi = si.direction(ex), yi = si.direction(ey);
    detail::put_perpendicular(out, 0, xi, sj.direction(ey));
    detail::put_perpendicular(out, 1, yi, sj.direction(ez));
    detail::put_perpendicular(out, 2, si.direction(ez), sj.direction(ex));
    const auto pi = si.point();
    const auto pj = sj.point();
    detail::put_separation(out, 3, pi, pj, xi);
    detail::put_separation(out, 4, pi, pj, yi);
  }
}

/// Side adaptors. A body side computes the node's small rotation Psi_k a and its rate once, for
/// every direction the joint takes at that node.
template <int NM, class S>
struct BodySide {
  const body::AttachmentNode<NM, S>& node;
  const body::FlexibleBodyData<NM, S>& data;
  Vector3<S> psi_a, psi_adot;
  BodySide(const body::AttachmentNode<NM, S>& n, const body::FlexibleBodyData<NM, S>& d) noexcept
      : node(n), data(d), psi_a(n.Psi.lazyProduct(d.a)), psi_adot(n.Psi.lazyProduct(d.adot)) {}
  NodeVector<NM, S> point() const noexcept { return node_point(node, data); }
  NodeDirection<NM, S> direction(const Vector3<S>& h0) const noexcept {
    return node_direction(node, data, psi_a, psi_adot, h0);
  }
};
template <class S>
struct GroundSide {
  const GroundAnchor<S>& anchor;
  NodeVector<0, S> point() const noexcept { return ground_point(anchor); }
  NodeDirection<0, S> direction(const Vector3<S>& h0) const noexcept { return ground_direction(anchor, h0); }
};

}  // namespace flexcond::joints
