#pragma once
// Kinematics of attachment nodes on deformable bodies (theory brief section 6): the position
// of a node and a direction fixed in its node frame, their Jacobians w.r.t. the body's
// [delta r, delta pi', delta a] and the velocity-product terms of their accelerations, so that
// r_ddot = J v_dot + bias. The ground is a side with NM = 0 that never moves.
#include "flexcond/body/flexible_body_data.hpp"

namespace flexcond::joints {

/// A vector quantity x of one side: value, x_dot = J v, x_ddot = J v_dot + bias.
/// The modal block also comes factored through the node's mode rows, J_a = C_a [Phi_k; Psi_k]
/// (C_a is 3 x 6 whatever NM is), which the Gram form of the condensation works with.
template <int NM, class S>
struct NodeVector {
  Vector3<S> value = Vector3<S>::Zero();
  Eigen::Matrix<S, 3, 6> J_y = Eigen::Matrix<S, 3, 6>::Zero();
  Eigen::Matrix<S, 3, NM> J_a = Eigen::Matrix<S, 3, NM>::Zero();
  Eigen::Matrix<S, 3, 6> C_a = Eigen::Matrix<S, 3, 6>::Zero();
  Vector3<S> rate = Vector3<S>::Zero();
  Vector3<S> bias = Vector3<S>::Zero();
};

/// Node k of a flexible body: x_k = s_k + Phi_k a, r_k = r + A x_k,
/// J = [I, -A x~_k, A Phi_k], bias = A (W W x_k + 2 W Phi_k a_dot), W = omega'~.
/// Rates = false: the value and the Jacobian alone, rate and bias left zero (an evaluation of c
/// and Phi_q without gamma).
template <bool Rates = true, int NM, class S>
NodeVector<NM, S> node_point(const body::AttachmentNode<NM, S>& node, const body::FlexibleBodyData<NM, S>& d) noexcept {
  NodeVector<NM, S> out;
  const Vector3<S> x = node.s + modal_product(node.Phi, d.a);
  out.value = d.r + d.A * x;
  out.J_y.template leftCols<3>().setIdentity();
  out.J_y.template rightCols<3>().noalias() = -d.A * skew(x);
  out.J_a.noalias() = d.A * node.Phi;
  out.C_a.template leftCols<3>() = d.A;
  if constexpr (Rates) {
    const Vector3<S> phi_adot = modal_product(node.Phi, d.adot);
    out.rate = d.rdot + d.A * (d.w.cross(x) + phi_adot);
    out.bias = d.A * (d.w.cross(d.w.cross(x)) + S(2) * d.w.cross(phi_adot));
  }
  return out;
}

/// A side quantity's value and rate x_dot = J v without its Jacobian (a projection that corrects
/// with a factorisation it already holds reads c and c_dot alone).
template <class S>
struct ValueRate {
  Vector3<S> value = Vector3<S>::Zero(), rate = Vector3<S>::Zero();
  friend ValueRate operator+(const ValueRate& x, const ValueRate& y) noexcept { return {x.value + y.value, x.rate + y.rate}; }
  friend ValueRate operator-(const ValueRate& x, const ValueRate& y) noexcept { return {x.value - y.value, x.rate - y.rate}; }
};

/// The node's position r_k = r + A (s_k + Phi_k a) and, with Rates, its velocity (node_point's
/// value and rate; without Rates the rate is left zero).
template <bool Rates, int NM, class S>
ValueRate<S> node_point_motion(const body::AttachmentNode<NM, S>& node, const body::FlexibleBodyData<NM, S>& d) noexcept {
  ValueRate<S> out;
  const Vector3<S> x = node.s + modal_product(node.Phi, d.a);
  out.value = d.r + d.A * x;
  if constexpr (Rates) out.rate = d.rdot + d.A * (d.w.cross(x) + modal_product(node.Phi, d.adot));
  return out;
}

/// A direction fixed in a node frame, h = A h_b with h_b = (I + (Psi_k a)~) c, c = C_k h0:
/// J = [0, J_w, L Psi_k] with J_w = -A h_b~ and L = -A c~. The modal block is kept factored,
/// since a constraint row needs only w^T J_a = (w^T L) Psi_k: 3 NM instead of 9 NM + 3 NM flops.
template <int NM, class S>
struct NodeDirection {
  Vector3<S> value = Vector3<S>::Zero();
  Matrix3<S> J_w = Matrix3<S>::Zero();
  Matrix3<S> L = Matrix3<S>::Zero();
  const Eigen::Matrix<S, 3, NM>* Psi = nullptr;  ///< null on the ground
  Vector3<S> rate = Vector3<S>::Zero();
  Vector3<S> bias = Vector3<S>::Zero();

  /// w^T J_a (1 x NM).
  Eigen::Matrix<S, 1, NM> row_a(const Vector3<S>& w) const noexcept {
    if constexpr (NM == 0) {
      return {};
    } else {
      const Eigen::Matrix<S, 1, 3> wL = w.transpose() * L;
      return wL.lazyProduct(*Psi);
    }
  }
  /// The same row factored through the node's mode rows: w^T J_a = [0, w^T L] [Phi_k; Psi_k].
  Eigen::Matrix<S, 1, 6> row_factor(const Vector3<S>& w) const noexcept {
    Eigen::Matrix<S, 1, 6> out = Eigen::Matrix<S, 1, 6>::Zero();
    out.template tail<3>().noalias() = w.transpose() * L;
    return out;
  }
};

/// Direction h0 (node frame) of node k, given psi_a = Psi_k a and psi_adot = Psi_k a_dot (shared by
/// every direction of the node): h_b_dot = psi_adot x c, bias = A (W W h_b + 2 W h_b_dot).
/// Rates = false: value and Jacobian alone (psi_adot unused), as for node_point.
template <bool Rates = true, int NM, class S>
NodeDirection<NM, S> node_direction(const body::AttachmentNode<NM, S>& node, const body::FlexibleBodyData<NM, S>& d,
                                    const Vector3<S>& psi_a, const Vector3<S>& psi_adot,
                                    const Vector3<S>& h0) noexcept {
  NodeDirection<NM, S> out;
  const Vector3<S> c = node.frame * h0;
  const Vector3<S> h_b = c + psi_a.cross(c);
  out.value = d.A * h_b;
  out.J_w.noalias() = -d.A * skew(h_b);
  out.L.noalias() = -d.A * skew(c);
  out.Psi = &node.Psi;
  if constexpr (Rates) {
    const Vector3<S> hb_dot = psi_adot.cross(c);
    out.rate = d.A * (d.w.cross(h_b) + hb_dot);
    out.bias = d.A * (d.w.cross(d.w.cross(h_b)) + S(2) * d.w.cross(hb_dot));
  }
  return out;
}

/// The direction h = A (c + psi_a x c) and, with Rates, its rate (node_direction's value and rate).
template <bool Rates, int NM, class S>
ValueRate<S> node_direction_motion(const body::AttachmentNode<NM, S>& node, const body::FlexibleBodyData<NM, S>& d,
                                   const Vector3<S>& psi_a, const Vector3<S>& psi_adot, const Vector3<S>& h0) noexcept {
  ValueRate<S> out;
  const Vector3<S> c = node.frame * h0;
  const Vector3<S> h_b = c + psi_a.cross(c);
  out.value = d.A * h_b;
  if constexpr (Rates) out.rate = d.A * (d.w.cross(h_b) + psi_adot.cross(c));
  return out;
}

/// The ground as a joint side: a point and a frame fixed in the world.
template <class S>
struct GroundAnchor {
  Vector3<S> point = Vector3<S>::Zero();
  Matrix3<S> frame = Matrix3<S>::Identity();
};

template <class S>
NodeVector<0, S> ground_point(const GroundAnchor<S>& g) noexcept {
  NodeVector<0, S> out;
  out.value = g.point;
  return out;
}
template <class S>
NodeDirection<0, S> ground_direction(const GroundAnchor<S>& g, const Vector3<S>& h0) noexcept {
  NodeDirection<0, S> out;
  out.value = g.frame * h0;
  return out;
}

}  // namespace flexcond::joints
