#pragma once
// Mass blocks and velocity-dependent forces of one FFR body (theory brief section 5).
// Generalized velocities v = [r_dot (global); omega' (body); a_dot], u = A^T r_dot.
// The equations are the Boltzmann-Hamel form of T = 1/2 v^T M(a) v, so they conserve energy
// exactly with a consistent (non-lumped) FE mass matrix:
//   d/dt (A p_u) = F_R,   p_w_dot + w x p_w + u x p_u = F_w,   p_a_dot - dT/da = F_a.

#include "flexcond/body/flexible_body_data.hpp"
#include "flexcond/core/precompiled_kernels.hpp"

namespace flexcond::body {

/// How much of the deformation-dependent inertia the body keeps (the levels flexible-body codes
/// offer). Each level is the exact Boltzmann-Hamel form of its own kinetic energy, so each
/// conserves energy; they differ in how M(a) is expanded:
///   full         M(a) with every invariant (quadratic in a: J2 terms);
///   first_order  M(a) to first order in a (the J2 / R_j terms dropped);
///   constant     M(0): the undeformed inertia, no a-dependence (nor the modal loads dT/da it
///                causes, e.g. the centrifugal load on the modes).
enum class InertiaCoupling { full, first_order, constant };

/// Rotation matrix of a unit quaternion stored as (w, x, y, z).
template <class Derived>
Matrix3<typename Derived::Scalar> rotation_from_quaternion(const Eigen::MatrixBase<Derived>& p) noexcept {
  using S = typename Derived::Scalar;
  return Eigen::Quaternion<S>(p[0], p[1], p[2], p[3]).toRotationMatrix();
}

/// The invariant arrays as matrices with a column per mode, vec(C_j) and vec(J1_j) (9 x NM) and
/// vec(H_j) (3 NM x NM): the arrays are contiguous, so an a- or a_dot-weighted sum over j is one
/// column_sum, and v^T X_j w for every j one dot product of a column with vec(v w^T).
template <int NM, class S>
struct ModalColumns {
  Eigen::Map<const Eigen::Matrix<S, 9, NM>> C, J1;
  Eigen::Map<const Eigen::Matrix<S, 3 * NM, NM>> H;
  explicit ModalColumns(const FlexibleBodyModel<NM, S>& model) noexcept
      : C(model.C[0].data()), J1(model.J1[0].data()), H(model.H[0].data()) {
    static_assert(sizeof(model.C) == sizeof(S) * 9 * NM && sizeof(model.J1) == sizeof(S) * 9 * NM &&
                      sizeof(model.H) == sizeof(S) * 3 * NM * NM,
                  "flexcond: C, J1 and H must be stored contiguously");
  }
};

/// sum_j x_j X.col(j) as column updates (contiguous, so they vectorise). Eigen's fixed-size X x
/// forms each entry as a strided dot product instead where the rows do not fill whole packets (9
/// here); with rows in whole packets (9 NM in rotary_columns) its product vectorises too.
template <class DX, class Dx>
Eigen::Matrix<typename DX::Scalar, DX::RowsAtCompileTime, 1> column_sum(const Eigen::MatrixBase<DX>& X,
                                                                        const Eigen::MatrixBase<Dx>& x) noexcept {
  Eigen::Matrix<typename DX::Scalar, DX::RowsAtCompileTime, 1> y = x[0] * X.col(0);
  for (Eigen::Index j = 1; j < X.cols(); ++j) y.noalias() += x[j] * X.col(j);
  return y;
}

/// A 3 x 3 block from its column-major vec.
template <class S, class D>
Eigen::Map<const Matrix3<S>> unvec3(const Eigen::MatrixBase<D>& x) noexcept {
  return Eigen::Map<const Matrix3<S>>(x.derived().data());
}

/// The columns vec(G_j) = vec(J1_j + R_j^T) (9 x NM), with R_j = sum_i a_i Gamma_ri^T M Gamma_rj.
/// Its transpose R_j^T = sum_i a_i J2[i].col(j), so all of them are one product of the whole J2
/// array read as 9 NM x NM (column i = vec(J2[i])) with a: 9 NM-row columns, which vectorise where
/// NM sums of 9-row columns would not (a coefficient-based product keeps each packet of the result
/// in a register over the modes; a column_sum of 9 NM rows stores and reloads it once per mode
/// with clang). Every use of G reads R_j or R_j^T alike: M_ww takes
/// sum_j a_j R_j, which is symmetric; the rate terms take G + G^T; dT/da contracts G_j with the
/// symmetric w w^T.
template <int NM, class S, class DA>
Eigen::Matrix<S, 9, NM> rotary_columns(const FlexibleBodyModel<NM, S>& model, const ModalColumns<NM, S>& X,
                                       const Eigen::MatrixBase<DA>& a) noexcept {
  static_assert(sizeof(model.J2) == sizeof(S) * 9 * NM * NM, "flexcond: J2 must be stored contiguously");
  const Eigen::Map<const Eigen::Matrix<S, 9 * NM, NM>> J2_all(model.J2[0].data());
  const Eigen::Matrix<S, 9 * NM, 1> Rt = J2_all.lazyProduct(a);
  Eigen::Matrix<S, 9, NM> G = X.J1;
  G += Eigen::Map<const Eigen::Matrix<S, 9, NM>>(Rt.data());
  return G;
}

/// The kinematic part alone: frame, rotation and modal coordinates with their rates, which is
/// all the joints need.
template <int NM, class S, class DQ, class DV>
void body_kinematics(FlexibleBodyData<NM, S>& data, const Eigen::MatrixBase<DQ>& q,
                     const Eigen::MatrixBase<DV>& v) noexcept {
  data.rdot = v.template segment<3>(0);
  data.r = q.template segment<3>(0);
  data.w = v.template segment<3>(3);
  data.a = q.template segment<NM>(7);
  data.adot = v.template segment<NM>(6);
  data.A = rotation_from_quaternion(q.template segment<4>(3));
}

/// Fills data.A, M_yy, M_ya and the intrinsic forces: quadratic velocity vector, elastic
/// -K_aa a and damping -D_aa a_dot. Applied loads (gravity, point forces) are added on top
/// by the effects layer. q = [r; p (w,x,y,z); a], v = [r_dot; omega'; a_dot].
/// L: the inertia coupling level. QuadraticVelocity = false keeps only the rigid body's own
/// quadratic velocity terms (those of the undeformed body: centripetal and gyroscopic) and drops
/// every elastic one (Coriolis and centrifugal coupling with a, a_dot, the modal inertia loads);
/// that model does not conserve energy.
template <InertiaCoupling L = InertiaCoupling::full, bool QuadraticVelocity = true, int NM, class S, class DQ, class DV>
void body_dynamics(const FlexibleBodyModel<NM, S>& model, FlexibleBodyData<NM, S>& data,
                   const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& v) noexcept {
  using ModalVector = Eigen::Matrix<S, NM, 1>;
  body_kinematics(data, q, v);
  const Vector3<S>& rdot = data.rdot;
  const Vector3<S>& w = data.w;
  const ModalVector& a = data.a;
  const ModalVector& adot = data.adot;
  const Matrix3<S>& A = data.A;
  const Vector3<S> u = A.transpose() * rdot;

  // Configuration-dependent blocks in body-frame velocities [u; omega; a_dot]:
  // M_uw(a) = C0 + sum a_j C_j, M_ww(a) = J0 + sum a_j (J1_j + J1_j^T + R_j), M_wa(a) = H0 + sum a_j H_j,
  // with G_j = J1_j + R_j^T (R_j = 0 at first order; rotary_columns): M_ww = J0 + sum a_j G_j + (sum a_j J1_j)^T.
  Matrix3<S> M_uw = model.C0, M_ww = model.J0;
  Eigen::Matrix<S, 3, NM> M_wa = model.H0;
  // Their rates along a_dot, and dT/da with dM_ww/da_j = G_j + G_j^T.
  Matrix3<S> dM_uw = Matrix3<S>::Zero(), dM_ww = Matrix3<S>::Zero();
  Eigen::Matrix<S, 3, NM> dM_wa = Eigen::Matrix<S, 3, NM>::Zero();
  ModalVector dT_da = ModalVector::Zero();
  if constexpr (L != InertiaCoupling::constant && NM > 0) {
    const ModalColumns<NM, S> X(model);
    Eigen::Matrix<S, 9, NM> G;
    if constexpr (L == InertiaCoupling::full) G = rotary_columns(model, X, a);
    else G = X.J1;
    const Eigen::Matrix<S, 9, 1> J1a = column_sum(X.J1, a), Ca = column_sum(X.C, a);
    Eigen::Matrix<S, 9, 1> Ga;  // sum a_j G_j; at first order G = J1, so that is J1a
    if constexpr (L == InertiaCoupling::full) Ga = column_sum(G, a);
    else Ga = J1a;
    const Eigen::Matrix<S, 3 * NM, 1> Ha = column_sum(X.H, a);
    M_uw += unvec3<S>(Ca);
    M_ww += unvec3<S>(Ga) + unvec3<S>(J1a).transpose();
    M_wa += Eigen::Map<const Eigen::Matrix<S, 3, NM>>(Ha.data());
    if constexpr (QuadraticVelocity) {
      const Eigen::Matrix<S, 9, 1> Gadot = column_sum(G, adot), Cadot = column_sum(X.C, adot);
      const Eigen::Matrix<S, 3 * NM, 1> Hadot = column_sum(X.H, adot);
      dM_uw = unvec3<S>(Cadot);
      dM_ww = unvec3<S>(Gadot) + unvec3<S>(Gadot).transpose();
      dM_wa = Eigen::Map<const Eigen::Matrix<S, 3, NM>>(Hadot.data());
      // dT/da_j = u^T C_j w + w^T G_j w + w^T H_j a_dot: the columns of C, G and H against
      // vec(u w^T), vec(w w^T) and vec(w a_dot^T).
      const Matrix3<S> uw = u * w.transpose(), ww = w * w.transpose();
      const Eigen::Matrix<S, 3, NM> wadot = w * adot.transpose();
      const Eigen::Map<const Eigen::Matrix<S, 9, 1>> uw_v(uw.data()), ww_v(ww.data());
      const Eigen::Map<const Eigen::Matrix<S, 3 * NM, 1>> wadot_v(wadot.data());
      for (int j = 0; j < NM; ++j) dT_da[j] = X.C.col(j).dot(uw_v) + G.col(j).dot(ww_v) + X.H.col(j).dot(wadot_v);
    }
  }
  data.M_yy.template topLeftCorner<3, 3>() = model.mass * Matrix3<S>::Identity();
  data.M_yy.template topRightCorner<3, 3>().noalias() = A * M_uw;
  data.M_yy.template bottomLeftCorner<3, 3>() = data.M_yy.template topRightCorner<3, 3>().transpose();
  data.M_yy.template bottomRightCorner<3, 3>() = M_ww;
  if constexpr (NM > 0) {  // no rows of a rigid body's 6 x 0 block (a null pointer offset)
    data.M_ya.template topRows<3>().noalias() = A * model.M_ua;
    data.M_ya.template bottomRows<3>() = M_wa;
  }

  const Matrix3<S> W = skew(w);
  if constexpr (!QuadraticVelocity) {
    // The undeformed rigid body's terms alone (the full expressions below at a = 0, a_dot = 0,
    // without the modal row).
    const Vector3<S> C0w = model.C0 * w;
    const Vector3<S> p_w0 = model.C0.transpose() * u + model.J0 * w;
    data.f_y.template head<3>() = -(A * (W * C0w));
    data.f_y.template tail<3>() = -(-model.C0.transpose() * (W * u) + W * p_w0 + u.cross(C0w));
    data.f_a = -model.omega2.cwiseProduct(a) - model.damping.cwiseProduct(adot);
    return;
  }

  const Vector3<S> Muw_w = M_uw * w;
  const Vector3<S> Mua_adot = modal_product(model.M_ua, adot);
  const Vector3<S> p_w = M_uw.transpose() * u + M_ww * w + modal_product(M_wa, adot);

  // Quadratic velocity vector: everything in the equations above except M v_dot.
  const Vector3<S> qv_r = -(A * (dM_uw * w + W * (Muw_w + Mua_adot)));
  const Vector3<S> qv_w = -(dM_uw.transpose() * u - M_uw.transpose() * (W * u) + dM_ww * w + modal_product(dM_wa, adot) +
                            W * p_w + u.cross(Muw_w + Mua_adot));
  const ModalVector qv_a = -(-model.M_ua.transpose() * (W * u) + dM_wa.transpose() * w - dT_da);

  data.f_y.template head<3>() = qv_r;
  data.f_y.template tail<3>() = qv_w;
  data.f_a = qv_a - model.omega2.cwiseProduct(a) - model.damping.cwiseProduct(adot);
}

/// Kinetic energy 1/2 v^T M v of the body (uses the blocks body_dynamics() left in data).
template <int NM, class S, class DV>
S kinetic_energy(const FlexibleBodyData<NM, S>& data, const Eigen::MatrixBase<DV>& v) noexcept {
  const Vector6<S> y = v.template segment<6>(0);
  const Eigen::Matrix<S, NM, 1> ad = v.template segment<NM>(6);
  return S(0.5) * (y.dot(data.M_yy * y) + S(2) * y.dot(modal_product(data.M_ya, ad)) + ad.squaredNorm());
}

/// Elastic strain energy 1/2 a^T K_aa a.
template <int NM, class S, class DQ>
S strain_energy(const FlexibleBodyModel<NM, S>& model, const Eigen::MatrixBase<DQ>& q) noexcept {
  const Eigen::Matrix<S, NM, 1> a = q.template segment<NM>(7);
  return S(0.5) * a.dot(model.omega2.cwiseProduct(a));
}

/// A body's segment of the scene's q or v, as the evaluation passes it (system/evaluate.hpp).
template <int N, class S>
using ConstSegment = Eigen::Map<const Eigen::Matrix<S, N, 1>>;

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_BODY) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_BODY)
#define FLEXCOND_BODY_KERNELS(NM, S)                                                                                \
  FLEXCOND_KERNEL_LINKAGE template void body_dynamics<InertiaCoupling::full, true, NM, S, ConstSegment<7 + NM, S>, \
                                                      ConstSegment<6 + NM, S>>(                                    \
      const FlexibleBodyModel<NM, S>&, FlexibleBodyData<NM, S>&, const Eigen::MatrixBase<ConstSegment<7 + NM, S>>&, \
      const Eigen::MatrixBase<ConstSegment<6 + NM, S>>&) noexcept;                                                 \
  FLEXCOND_KERNEL_LINKAGE template void body_kinematics<NM, S, ConstSegment<7 + NM, S>, ConstSegment<6 + NM, S>>(  \
      FlexibleBodyData<NM, S>&, const Eigen::MatrixBase<ConstSegment<7 + NM, S>>&,                                 \
      const Eigen::MatrixBase<ConstSegment<6 + NM, S>>&) noexcept;
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_BODY)
FLEXCOND_FOR_EACH_KERNEL_DOUBLE(FLEXCOND_BODY_KERNELS)
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_BODY)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_BODY_KERNELS)
#endif
#undef FLEXCOND_BODY_KERNELS
#endif

}  // namespace flexcond::body
