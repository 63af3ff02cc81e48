#pragma once
// Joints between attachment nodes of two sides (a body or the ground), composed from three
// constraint primitives: point coincidence (3 rows), perpendicular directions h_i . f_j = 0,
// and a separation perpendicular to a direction (r_j - r_i) . h_i = 0 (1 row each).
// Each joint carries its own frame and point offset on each side, given in that side's node
// frame: the revolute/prismatic axis is z of frame_i, the joint point is the node moved by
// offset_i (turning with the node's small rotation).
// The layer is open: any type with the members of the JointType concept below (rows, the two
// body indices, node indices, a ground anchor and an evaluate(side_i, side_j, blocks) member
// that fills value, the Jacobian blocks, their factors Ca and gamma, e.g. from the primitives
// here) runs through every solver; see tests/joints/test_user_joint.cpp.
#include <cstdint>
#include <cmath>
#include <concepts>

#include "flexcond/core/precompiled_kernels.hpp"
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
  /// Joint frame of each side in its node frame (the ground's: in the anchor frame): the axis of
  /// a revolute or prismatic joint is frame_i's z; a fixed joint holds frame_j on frame_i.
  Matrix3<S> frame_i = Matrix3<S>::Identity(), frame_j = Matrix3<S>::Identity();
  /// Joint point of each side: its node moved by this offset, in the node frame.
  Vector3<S> offset_i = Vector3<S>::Zero(), offset_j = Vector3<S>::Zero();
  /// Bit r set: row r is removed, a row that depends on the scene's others (a planar loop in 3D;
  /// system::remove_dependent_rows sets it). A removed row's value, Jacobian and gamma are zero
  /// and its multiplier is zero in every solver.
  std::uint8_t removed_rows = 0;

  template <class SideI, class SideJ, class B>
  void evaluate(const SideI& si, const SideJ& sj, B& out) const noexcept;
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
  /// dc/dt at fixed q of a rheonomic (driven) joint, c_dot = J v + c_t; never written (zero) by
  /// the others.
  Eigen::Matrix<S, R, 1> c_t = Eigen::Matrix<S, R, 1>::Zero();
};

/// The constraint primitives (theory brief section 6), public for user-defined joints: each
/// writes its rows of value, Jacobians, factors Ca and gamma from the sides' node quantities.
template <class B, int NMI, int NMJ, class S>
void put_point(B& out, int row, const NodeVector<NMI, S>& pi, const NodeVector<NMJ, S>& pj) noexcept {
  out.value.template segment<3>(row) = pi.value - pj.value;
  out.Jy_i.template middleRows<3>(row) = pi.J_y;
  if constexpr (NMI > 0) out.Ja_i.template middleRows<3>(row) = pi.J_a;  // no rows of an R x 0 block
  out.Jy_j.template middleRows<3>(row) = -pj.J_y;
  if constexpr (NMJ > 0) out.Ja_j.template middleRows<3>(row) = -pj.J_a;
  out.Ca_i.template middleRows<3>(row) = pi.C_a;
  out.Ca_j.template middleRows<3>(row) = -pj.C_a;
  out.gamma.template segment<3>(row) = pj.bias - pi.bias;
}
template <class B, int NMI, int NMJ, class S>
void put_perpendicular(B& out, int row, const NodeDirection<NMI, S>& hi, const NodeDirection<NMJ, S>& fj) noexcept {
  out.value[row] = hi.value.dot(fj.value);
  out.Jy_i.row(row).template head<3>().setZero();
  out.Jy_i.row(row).template tail<3>().noalias() = fj.value.transpose() * hi.J_w;
  if constexpr (NMI > 0) out.Ja_i.row(row) = hi.row_a(fj.value);
  out.Jy_j.row(row).template head<3>().setZero();
  out.Jy_j.row(row).template tail<3>().noalias() = hi.value.transpose() * fj.J_w;
  if constexpr (NMJ > 0) out.Ja_j.row(row) = fj.row_a(hi.value);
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
  if constexpr (NMI > 0) {
    out.Ja_i.row(row) = hi.row_a(d);
    out.Ja_i.row(row).noalias() -= hi.value.transpose() * pi.J_a;
  }
  out.Jy_j.row(row).noalias() = hi.value.transpose() * pj.J_y;
  if constexpr (NMJ > 0) out.Ja_j.row(row).noalias() = hi.value.transpose() * pj.J_a;
  out.Ca_i.row(row) = hi.row_factor(d);
  out.Ca_i.row(row).noalias() -= hi.value.transpose() * pi.C_a;
  out.Ca_j.row(row).noalias() = hi.value.transpose() * pj.C_a;
  out.gamma[row] = -(hi.value.dot(pj.bias - pi.bias) + d.dot(hi.bias) + S(2) * d_dot.dot(hi.rate));
}

/// A point of a side at `d` from its node: the node point p plus the node-fixed vector d (a
/// NodeDirection, so it turns with the node's small rotation): x = p + d, J = J_p + [0, J_w, L Psi].
template <int NM, class S>
NodeVector<NM, S> offset_point(const NodeVector<NM, S>& p, const NodeDirection<NM, S>& d) noexcept {
  NodeVector<NM, S> out = p;
  out.value += d.value;
  out.J_y.template rightCols<3>() += d.J_w;
  if constexpr (NM > 0) out.J_a.noalias() += d.L * (*d.Psi);
  out.C_a.template rightCols<3>() += d.L;
  out.rate += d.rate;
  out.bias += d.bias;
  return out;
}

/// A side's joint point: its node, or the node moved by `offset` (node frame).
template <class Side, class S>
auto joint_point(const Side& side, const Vector3<S>& offset) noexcept {
  if (offset.isZero(S(0))) return side.point();
  return offset_point(side.point(), side.direction(offset));
}

/// A joint's values c and their rates c_dot = Phi_q v (a built-in joint has no c_t).
template <int R, class S>
struct JointMotion {
  Eigen::Matrix<S, R, 1> value = Eigen::Matrix<S, R, 1>::Zero(), rate = Eigen::Matrix<S, R, 1>::Zero();
};

namespace detail {
/// The rows of a joint of kind K from its frames and offsets. A free function of the kind and the
/// side types only, not of the joint's body indices: the joints of a chain (Revolute<0, 1>,
/// Revolute<1, 2>, ...) share one instantiation per pair of side types.
template <JointKind K, class S, class SideI, class SideJ, class B>
void evaluate_kind(const Matrix3<S>& frame_i, const Matrix3<S>& frame_j, const Vector3<S>& offset_i,
                   const Vector3<S>& offset_j, const SideI& si, const SideJ& sj, B& out) noexcept {
  const auto axis_i = [&](int k) { return si.direction(Vector3<S>(frame_i.col(k))); };
  const auto axis_j = [&](int k) { return sj.direction(Vector3<S>(frame_j.col(k))); };
  if constexpr (K == JointKind::spherical) {
    put_point(out, 0, joint_point(si, offset_i), joint_point(sj, offset_j));
  } else if constexpr (K == JointKind::revolute) {
    put_point(out, 0, joint_point(si, offset_i), joint_point(sj, offset_j));
    const auto hi = axis_i(2);
    put_perpendicular(out, 3, hi, axis_j(0));
    put_perpendicular(out, 4, hi, axis_j(1));
  } else if constexpr (K == JointKind::fixed) {
    put_point(out, 0, joint_point(si, offset_i), joint_point(sj, offset_j));
    put_perpendicular(out, 3, axis_i(0), axis_j(1));
    put_perpendicular(out, 4, axis_i(1), axis_j(2));
    put_perpendicular(out, 5, axis_i(2), axis_j(0));
  } else {
    static_assert(K == JointKind::prismatic, "flexcond: a joint kind without an evaluation");
    // Orientation locked, separation only along z_i.
    const auto xi = axis_i(0), yi = axis_i(1);
    put_perpendicular(out, 0, xi, axis_j(1));
    put_perpendicular(out, 1, yi, axis_j(2));
    put_perpendicular(out, 2, axis_i(2), axis_j(0));
    const auto pi = joint_point(si, offset_i);
    const auto pj = joint_point(sj, offset_j);
    put_separation(out, 3, pi, pj, xi);
    put_separation(out, 4, pi, pj, yi);
  }
}

/// The rows' values and rates without their Jacobians, for projections that correct with a
/// factorisation they already hold (system::JointDepth::values and values_and_rates): the
/// expressions of evaluate_kind's values, each differentiated along v. Sides without rates
/// (BodySide<NM, S, false>, the ground) give zero rates.
template <JointKind K, class S, class SideI, class SideJ>
JointMotion<joint_rows(K), S> motion_of_kind(const Matrix3<S>& frame_i, const Matrix3<S>& frame_j,
                                             const Vector3<S>& offset_i, const Vector3<S>& offset_j,
                                             const SideI& si, const SideJ& sj) noexcept {
  const auto point = [](const auto& side, const Vector3<S>& offset) {
    if (offset.isZero(S(0))) return side.point_motion();
    return side.point_motion() + side.direction_motion(offset);
  };
  const auto axis_i = [&](int k) { return si.direction_motion(Vector3<S>(frame_i.col(k))); };
  const auto axis_j = [&](int k) { return sj.direction_motion(Vector3<S>(frame_j.col(k))); };
  JointMotion<joint_rows(K), S> c;
  const auto dot = [&](int row, const ValueRate<S>& x, const ValueRate<S>& y) {
    c.value[row] = x.value.dot(y.value);
    c.rate[row] = x.rate.dot(y.value) + x.value.dot(y.rate);
  };
  if constexpr (K == JointKind::prismatic) {
    const ValueRate<S> xi = axis_i(0), yi = axis_i(1);
    dot(0, xi, axis_j(1));
    dot(1, yi, axis_j(2));
    dot(2, axis_i(2), axis_j(0));
    const ValueRate<S> pi = point(si, offset_i), pj = point(sj, offset_j);
    const ValueRate<S> d = pj - pi;
    dot(3, d, xi);
    dot(4, d, yi);
  } else {
    const ValueRate<S> d = point(si, offset_i) - point(sj, offset_j);
    c.value.template head<3>() = d.value;
    c.rate.template head<3>() = d.rate;
    if constexpr (K == JointKind::revolute) {
      const ValueRate<S> hi = axis_i(2);
      dot(3, hi, axis_j(0));
      dot(4, hi, axis_j(1));
    } else if constexpr (K == JointKind::fixed) {
      dot(3, axis_i(0), axis_j(1));
      dot(4, axis_i(1), axis_j(2));
      dot(5, axis_i(2), axis_j(0));
    }
  }
  return c;
}
}  // namespace detail

template <JointKind K, int BI, int BJ, class S>
template <class SideI, class SideJ, class B>
void Joint<K, BI, BJ, S>::evaluate(const SideI& si, const SideJ& sj, B& out) const noexcept {
  detail::evaluate_kind<K, S>(frame_i, frame_j, offset_i, offset_j, si, sj, out);
}

/// A driving schedule's value at one time: angle (rad) or stroke (m) and its first two rates.
template <class S>
struct Drive {
  S value = S(0), rate = S(0), acceleration = S(0);
};

/// A revolute or prismatic joint whose free coordinate follows a schedule, `schedule(t) ->
/// Drive<S>`: one more row, rheonomic. Revolute: x_j . d(t) = sin(theta - theta_d) with
/// d = cos(theta_d) y_i - sin(theta_d) x_i (theta measured from x_i to x_j about z_i, as
/// system::revolute_motion reads it); prismatic: (p_j - p_i) . z_i - s_d(t).
template <JointKind K, int BI, int BJ, class Schedule, class S = double>
struct DrivenJoint : Joint<K, BI, BJ, S> {
  static_assert(K == JointKind::revolute || K == JointKind::prismatic,
                "flexcond: a driven joint is a revolute (angle) or a prismatic (stroke) joint");
  using Base = Joint<K, BI, BJ, S>;
  static constexpr int rows = Base::rows + 1;
  static constexpr bool rheonomic = true;
  Schedule schedule;

  template <class SideI, class SideJ, class B>
  void evaluate(const SideI& si, const SideJ& sj, B& out, S t) const noexcept {
    Base::evaluate(si, sj, out);
    const Drive<S> drive = schedule(t);
    constexpr int row = Base::rows;
    if constexpr (K == JointKind::revolute) {
      // d(q, t) = D(q) h(theta_d), e = D(q) h'(theta_d), h'' = -h: with D the node direction map,
      // c_t = theta_d' x_j . e and the time terms of c_ddot add to gamma (docs/effects.md).
      const S c = std::cos(drive.value), sn = std::sin(drive.value);
      const Vector3<S> h = this->frame_i * Vector3<S>(-sn, c, S(0));
      const Vector3<S> h_prime = this->frame_i * Vector3<S>(-c, -sn, S(0));
      const auto d = si.direction(h), e = si.direction(h_prime);
      const auto xj = sj.direction(Vector3<S>(this->frame_j.col(0)));
      put_perpendicular(out, row, d, xj);
      const S w = drive.rate;
      out.c_t[row] = w * xj.value.dot(e.value);
      out.gamma[row] -= S(2) * w * (xj.rate.dot(e.value) + xj.value.dot(e.rate)) - w * w * xj.value.dot(d.value) +
                        drive.acceleration * xj.value.dot(e.value);
    } else {
      const auto zi = si.direction(Vector3<S>(this->frame_i.col(2)));
      put_separation(out, row, joint_point(si, this->offset_i), joint_point(sj, this->offset_j), zi);
      out.value[row] -= drive.value;
      out.c_t[row] = -drive.rate;
      out.gamma[row] += drive.acceleration;
    }
  }
};
template <int BI, int BJ, class Schedule, class S = double>
using DrivenRevolute = DrivenJoint<JointKind::revolute, BI, BJ, Schedule, S>;
template <int BI, int BJ, class Schedule, class S = double>
using DrivenPrismatic = DrivenJoint<JointKind::prismatic, BI, BJ, Schedule, S>;

/// make_driven<JointKind::revolute, BI, BJ>(schedule, node_i, node_j [, anchor]).
template <JointKind K, int BI, int BJ, class S = double, class Schedule>
DrivenJoint<K, BI, BJ, Schedule, S> make_driven(Schedule schedule, int node_i, int node_j,
                                                 const GroundAnchor<S>& anchor = {}) {
  DrivenJoint<K, BI, BJ, Schedule, S> j{{node_i, node_j, anchor}, std::move(schedule)};
  return j;
}

/// Whether a joint type depends on time (has c_t terms): `static constexpr bool rheonomic`.
template <class J>
constexpr bool is_rheonomic() {
  if constexpr (requires { J::rheonomic; }) return J::rheonomic;
  else return false;
}

/// Evaluates any joint type given two sides (the built-in kinds and user joints alike) at time t
/// (read by rheonomic joints only).
template <class JointT, class SideI, class SideJ, class B>
void evaluate_joint(const JointT& joint, const SideI& si, const SideJ& sj, B& out,
                    typename JointT::Scalar t = 0) noexcept {
  if constexpr (is_rheonomic<JointT>()) joint.evaluate(si, sj, out, t);
  else joint.evaluate(si, sj, out);
}

/// Side adaptors. A body side computes the node's small rotation Psi_k a and its rate once, for
/// every direction the joint takes at that node. Rates = false leaves out the rates and biases, so
/// a built-in joint's gamma comes out zero (system::JointDepth::jacobians).
template <int NM, class S, bool Rates = true>
struct BodySide {
  const body::AttachmentNode<NM, S>& node;
  const body::FlexibleBodyData<NM, S>& data;
  Vector3<S> psi_a, psi_adot = Vector3<S>::Zero();
  BodySide(const body::AttachmentNode<NM, S>& n, const body::FlexibleBodyData<NM, S>& d) noexcept
      : node(n), data(d), psi_a(modal_lazy_product(n.Psi, d.a)) {
    if constexpr (Rates) psi_adot = modal_lazy_product(n.Psi, d.adot);
  }
  NodeVector<NM, S> point() const noexcept { return node_point<Rates>(node, data); }
  NodeDirection<NM, S> direction(const Vector3<S>& h0) const noexcept {
    return node_direction<Rates>(node, data, psi_a, psi_adot, h0);
  }
  ValueRate<S> point_motion() const noexcept { return node_point_motion<Rates>(node, data); }
  ValueRate<S> direction_motion(const Vector3<S>& h0) const noexcept {
    return node_direction_motion<Rates>(node, data, psi_a, psi_adot, h0);
  }
};
template <class S>
struct GroundSide {
  const GroundAnchor<S>& anchor;
  NodeVector<0, S> point() const noexcept { return ground_point(anchor); }
  NodeDirection<0, S> direction(const Vector3<S>& h0) const noexcept { return ground_direction(anchor, h0); }
  ValueRate<S> point_motion() const noexcept { return {anchor.point, Vector3<S>::Zero()}; }
  ValueRate<S> direction_motion(const Vector3<S>& h0) const noexcept { return {anchor.frame * h0, Vector3<S>::Zero()}; }
};

/// The built-in kinds (Joint<K, ...>), whose rows read a side's rates for gamma only, so they may
/// be evaluated without them; driven and user joints always get sides with rates.
template <class J>
inline constexpr bool is_builtin_joint = false;
template <JointKind K, int BI, int BJ, class S>
inline constexpr bool is_builtin_joint<Joint<K, BI, BJ, S>> = true;

/// A built-in joint's values c and rates c_dot = Phi_q v alone (its evaluate's value and Jacobians
/// times v, without forming the Jacobians); the rates are zero for sides without rates.
template <class J, class SideI, class SideJ>
  requires is_builtin_joint<J>
JointMotion<J::rows, typename J::Scalar> joint_motion(const J& joint, const SideI& si, const SideJ& sj) noexcept {
  return detail::motion_of_kind<J::kind, typename J::Scalar>(joint.frame_i, joint.frame_j, joint.offset_i, joint.offset_j, si,
                                                             sj);
}

/// What the scene and the solvers need of a joint type. Besides these members, a joint has
/// `template <class SI, class SJ, class B> void evaluate(const SI&, const SJ&, B& blocks) const
/// noexcept` filling JointBlocks<rows, ...> from the two sides (BodySide or GroundSide).
template <class J>
concept JointType = requires(const J& j) {
  requires J::rows >= 1 && J::rows <= 6;
  requires J::body_i >= ground && J::body_j >= ground && J::body_i != J::body_j;
  typename J::Scalar;
  { j.node_i } -> std::convertible_to<int>;
  { j.node_j } -> std::convertible_to<int>;
  { j.anchor } -> std::convertible_to<GroundAnchor<typename J::Scalar>>;
};

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_JOINT) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_JOINT)
// The built-in kinds between the ground and a body and between two bodies of the same mode count,
// with rates (full evaluations) and without (JointDepth::jacobians).
#define FLEXCOND_JOINT_KERNELS_OF_KIND(K, NM, S)                                                                     \
  FLEXCOND_KERNEL_LINKAGE template void                                                                              \
  detail::evaluate_kind<K, S, GroundSide<S>, BodySide<NM, S>, JointBlocks<joint_rows(K), 0, NM, S>>(                \
      const Matrix3<S>&, const Matrix3<S>&, const Vector3<S>&, const Vector3<S>&, const GroundSide<S>&,             \
      const BodySide<NM, S>&, JointBlocks<joint_rows(K), 0, NM, S>&) noexcept;                                      \
  FLEXCOND_KERNEL_LINKAGE template void                                                                              \
  detail::evaluate_kind<K, S, BodySide<NM, S>, BodySide<NM, S>, JointBlocks<joint_rows(K), NM, NM, S>>(             \
      const Matrix3<S>&, const Matrix3<S>&, const Vector3<S>&, const Vector3<S>&, const BodySide<NM, S>&,           \
      const BodySide<NM, S>&, JointBlocks<joint_rows(K), NM, NM, S>&) noexcept;                                     \
  FLEXCOND_KERNEL_LINKAGE template void                                                                              \
  detail::evaluate_kind<K, S, GroundSide<S>, BodySide<NM, S, false>, JointBlocks<joint_rows(K), 0, NM, S>>(         \
      const Matrix3<S>&, const Matrix3<S>&, const Vector3<S>&, const Vector3<S>&, const GroundSide<S>&,             \
      const BodySide<NM, S, false>&, JointBlocks<joint_rows(K), 0, NM, S>&) noexcept;                               \
  FLEXCOND_KERNEL_LINKAGE template void                                                                              \
  detail::evaluate_kind<K, S, BodySide<NM, S, false>, BodySide<NM, S, false>, JointBlocks<joint_rows(K), NM, NM, S>>( \
      const Matrix3<S>&, const Matrix3<S>&, const Vector3<S>&, const Vector3<S>&, const BodySide<NM, S, false>&,    \
      const BodySide<NM, S, false>&, JointBlocks<joint_rows(K), NM, NM, S>&) noexcept;
#define FLEXCOND_JOINT_KERNELS(NM, S)                         \
  FLEXCOND_JOINT_KERNELS_OF_KIND(JointKind::spherical, NM, S) \
  FLEXCOND_JOINT_KERNELS_OF_KIND(JointKind::revolute, NM, S)  \
  FLEXCOND_JOINT_KERNELS_OF_KIND(JointKind::fixed, NM, S)     \
  FLEXCOND_JOINT_KERNELS_OF_KIND(JointKind::prismatic, NM, S)
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_JOINT)
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_JOINT_KERNELS)
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_JOINT)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_JOINT_KERNELS)
#endif
#undef FLEXCOND_JOINT_KERNELS
#undef FLEXCOND_JOINT_KERNELS_OF_KIND
#endif

}  // namespace flexcond::joints
