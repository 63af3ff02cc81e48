#pragma once
// Immutable description of one flexible body in the floating frame of reference: its inertia
// invariants (precomputed from the FE mass matrix so every evaluation is O(NM^2), independent
// of the FE size), the diagonal modal stiffness and damping, and its attachment nodes.
// NM = 0 is a rigid body on the same code path. Produced by the set-up wing
// (reduction/inertia_invariants.hpp); the run-time wing only reads it.
#include <array>

#include "flexcond/core/fixed_vector.hpp"
#include "flexcond/core/types.hpp"

#ifndef FLEXCOND_MAX_ATTACHMENT_NODES
/// Attachment nodes a body model holds at most (stored in place: a model never allocates).
/// Define it higher before including flexcond for bodies with more joint or load nodes.
#define FLEXCOND_MAX_ATTACHMENT_NODES 8
#endif

namespace flexcond::body {

inline constexpr int max_attachment_nodes = FLEXCOND_MAX_ATTACHMENT_NODES;

/// A node of the body where joints and loads attach (theory brief section 6).
template <int NM, class S = double>
struct AttachmentNode {
  using ModalRows = Eigen::Matrix<S, 3, NM>;
  Vector3<S> s = Vector3<S>::Zero();           ///< undeformed position in the body frame
  ModalRows Phi = ModalRows::Zero();            ///< translational rows Phi_k of the mode matrix
  ModalRows Psi = ModalRows::Zero();            ///< rotational rows Psi_k (small rotations)
  Matrix3<S> frame = Matrix3<S>::Identity();    ///< node frame C_k in the undeformed body
};

template <int NM, class S = double>
struct FlexibleBodyModel {
  static constexpr int nm = NM;
  static constexpr int nq = 7 + NM;  ///< r (3), unit quaternion (w, x, y, z), a (NM)
  static constexpr int nv = 6 + NM;  ///< r_dot (global), omega' (body), a_dot
  using Scalar = S;
  using ModalVector = Eigen::Matrix<S, NM, 1>;
  using CouplingRows = Eigen::Matrix<S, 3, NM>;  ///< 3 x NM blocks (M_ua, M_omega_a)
  using Node = AttachmentNode<NM, S>;

  // With w = Gamma_t u + Gamma_r(a) omega + Phi a_dot the body-frame FE DOF velocities
  // (u = A^T r_dot) and Gamma_r(a) = Gamma_r0 + sum_j a_j Gamma_rj, T = 1/2 w^T M_FE w expands into:
  S mass = S(0);                                 ///< Gamma_t^T M Gamma_t = m I
  Vector3<S> first_moment = Vector3<S>::Zero();  ///< S0 = Gamma_t^T M X0 (undeformed m c)
  Matrix3<S> C0 = Matrix3<S>::Zero();            ///< Gamma_t^T M Gamma_r0
  std::array<Matrix3<S>, NM> C{};                ///< Gamma_t^T M Gamma_rj, j < NM
  CouplingRows M_ua = CouplingRows::Zero();      ///< Gamma_t^T M Phi
  Matrix3<S> J0 = Matrix3<S>::Zero();            ///< Gamma_r0^T M Gamma_r0
  std::array<Matrix3<S>, NM> J1{};               ///< Gamma_r0^T M Gamma_rj
  /// J2[j].col(i) = vec(Gamma_ri^T M Gamma_rj) (column-major 3 x 3), so the a-weighted sum
  /// R_j = sum_i a_i Gamma_ri^T M Gamma_rj is J2[j] a. Gamma_rj^T M Gamma_ri is its transpose, so
  /// the (i, j) and (j, i) invariants share one column, and sum_i a_i J2[i].col(j) = vec(R_j^T):
  /// body::rotary_columns forms all of them as one product of the whole (contiguous) array with a.
  std::array<Eigen::Matrix<S, 9, NM>, NM> J2{};
  CouplingRows H0 = CouplingRows::Zero();        ///< Gamma_r0^T M Phi
  std::array<CouplingRows, NM> H{};              ///< Gamma_rj^T M Phi
  ModalVector omega2 = ModalVector::Zero();      ///< K_aa = diag(omega2) (orthonormal modes, M_aa = I)
  ModalVector damping = ModalVector::Zero();     ///< D_aa = diag(damping), e.g. 2 zeta omega
  /// Highest linearised elastic frequency (rad/s) of the body with its reference frame free, at
  /// a = 0: sqrt(lambda_max(K_aa, I - M_ya^T M_yy^-1 M_ya)). Joints only restrict the motion, so
  /// no elastic mode of a scene is faster (Courant-Fischer); stiffness from joint forces,
  /// gravity or rotation is not included. Explicit integrators check h against it.
  /// Filled by the set-up wing; 0 for a rigid body.
  S max_frequency = S(0);
  FixedVector<Node, max_attachment_nodes> nodes; ///< attachment nodes, indexed by joints

  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
};

/// The model in another scalar T, every invariant rounded to T: the set-up wing (FE, reduction)
/// works in double, and a scene in float is made of cast double models. Set-up code (allocates).
template <class T, int NM, class S>
FlexibleBodyModel<NM, T> cast_model(const FlexibleBodyModel<NM, S>& m) {
  FlexibleBodyModel<NM, T> out;
  out.mass = static_cast<T>(m.mass);
  out.first_moment = m.first_moment.template cast<T>();
  out.C0 = m.C0.template cast<T>();
  out.M_ua = m.M_ua.template cast<T>();
  out.J0 = m.J0.template cast<T>();
  out.H0 = m.H0.template cast<T>();
  for (int j = 0; j < NM; ++j) {
    out.C[j] = m.C[j].template cast<T>();
    out.J1[j] = m.J1[j].template cast<T>();
    out.J2[j] = m.J2[j].template cast<T>();
    out.H[j] = m.H[j].template cast<T>();
  }
  out.omega2 = m.omega2.template cast<T>();
  out.damping = m.damping.template cast<T>();
  out.max_frequency = static_cast<T>(m.max_frequency);
  for (const AttachmentNode<NM, S>& n : m.nodes)
    out.nodes.push_back({n.s.template cast<T>(), n.Phi.template cast<T>(), n.Psi.template cast<T>(),
                         n.frame.template cast<T>()});
  return out;
}

}  // namespace flexcond::body
