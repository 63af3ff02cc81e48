#pragma once
// Mass blocks and velocity-dependent forces of one FFR body (theory brief section 5).
// Generalized velocities v = [r_dot (global); omega' (body); a_dot], u = A^T r_dot.
// The equations are the Boltzmann-Hamel form of T = 1/2 v^T M(a) v, so they conserve energy
// exactly with a consistent (non-lumped) FE mass matrix:
//   d/dt (A p_u) = F_R,   p_w_dot + w x p_w + u x p_u = F_w,   p_a_dot - dT/da = F_a.
#include <array>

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

/// The a-weighted sums R_j = sum_i a_i J2_ij (3 x 3 each). The J2 array is one contiguous
/// (9 NM) x NM matrix Y with Y(9 i + r, j) = J2[j](r, i), so all R_j together are the column
/// updates sum_i a_i Y_i of 9 x NM blocks, which vectorise down their columns (a product per mode,
/// J2[j] a, forms each entry as a strided dot product).
template <int NM, class S, class DA>
std::array<Matrix3<S>, NM> quadratic_sums(const FlexibleBodyModel<NM, S>& model, const Eigen::MatrixBase<DA>& a) noexcept {
  std::array<Matrix3<S>, NM> R;
  if constexpr (NM > 0) {
    static_assert(sizeof(model.J2) == sizeof(S) * 9 * NM * NM, "flexcond: J2 must be stored contiguously");
    const Eigen::Map<const Eigen::Matrix<S, 9 * NM, NM>> Y(model.J2[0].data());
    Eigen::Matrix<S, 9, NM> sums = a[0] * Y.template topRows<9>();
    for (int i = 1; i < NM; ++i) sums.noalias() += a[i] * Y.template middleRows<9>(9 * i);
    for (int j = 0; j < NM; ++j) R[static_cast<std::size_t>(j)] = Eigen::Map<const Matrix3<S>>(sums.col(j).data());
  }
  return R;
}

/// Configuration-dependent inertia blocks in body-frame velocities [u; omega; a_dot]:
/// M_uw(a) = C0 + sum a_j C_j, M_ww(a) = J0 + sum a_j (J1_j + J1_j^T + R_j),
/// M_wa(a) = H0 + sum a_j H_j. Cost O(NM^2) (the R_j).
template <int NM, class S>
struct InertiaBlocks {
  Matrix3<S> M_uw;
  Matrix3<S> M_ww;
  Eigen::Matrix<S, 3, NM> M_wa;
};

template <int NM, class S, class DA, class Sums>
void inertia_blocks(const FlexibleBodyModel<NM, S>& model, const Eigen::MatrixBase<DA>& a, const Sums& R,
                    InertiaBlocks<NM, S>& out) noexcept {
  out.M_uw = model.C0;
  out.M_ww = model.J0;
  out.M_wa = model.H0;
  for (int j = 0; j < NM; ++j) {
    out.M_uw.noalias() += a[j] * model.C[j];
    out.M_ww.noalias() += a[j] * (model.J1[j] + model.J1[j].transpose() + R[j]);
    out.M_wa.noalias() += a[j] * model.H[j];
  }
}

template <int NM, class S, class DA>
void inertia_blocks(const FlexibleBodyModel<NM, S>& model, const Eigen::MatrixBase<DA>& a,
                    InertiaBlocks<NM, S>& out) noexcept {
  inertia_blocks(model, a, quadratic_sums(model, a), out);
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

  std::array<Matrix3<S>, NM> R;
  if constexpr (L == InertiaCoupling::full) R = quadratic_sums(model, a);
  else R.fill(Matrix3<S>::Zero());
  InertiaBlocks<NM, S> ib;
  if constexpr (L == InertiaCoupling::constant) ib = {model.C0, model.J0, model.H0};
  else inertia_blocks(model, a, R, ib);
  data.M_yy.template topLeftCorner<3, 3>() = model.mass * Matrix3<S>::Identity();
  data.M_yy.template topRightCorner<3, 3>().noalias() = A * ib.M_uw;
  data.M_yy.template bottomLeftCorner<3, 3>() = data.M_yy.template topRightCorner<3, 3>().transpose();
  data.M_yy.template bottomRightCorner<3, 3>() = ib.M_ww;
  if constexpr (NM > 0) {  // no rows of a rigid body's 6 x 0 block (a null pointer offset)
    data.M_ya.template topRows<3>().noalias() = A * model.M_ua;
    data.M_ya.template bottomRows<3>() = ib.M_wa;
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

  // Time derivatives of the a-dependent blocks along a_dot, and dT/da, with
  // dM_ww/da_j = J1_j + J1_j^T + R_j + R_j^T (R_j = 0 at first order; all zero when constant).
  Matrix3<S> dM_uw = Matrix3<S>::Zero(), dM_ww = Matrix3<S>::Zero();
  Eigen::Matrix<S, 3, NM> dM_wa = Eigen::Matrix<S, 3, NM>::Zero();
  ModalVector dT_da = ModalVector::Zero();
  if constexpr (L != InertiaCoupling::constant) {
    for (int j = 0; j < NM; ++j) {
      Matrix3<S> dMww_j;
      if constexpr (L == InertiaCoupling::full) dMww_j = model.J1[j] + model.J1[j].transpose() + R[j] + R[j].transpose();
      else dMww_j = model.J1[j] + model.J1[j].transpose();
      dM_uw.noalias() += adot[j] * model.C[j];
      dM_ww.noalias() += adot[j] * dMww_j;
      dM_wa.noalias() += adot[j] * model.H[j];
      dT_da[j] = u.dot(model.C[j] * w) + S(0.5) * w.dot(dMww_j * w) + w.dot(model.H[j] * adot);
    }
  }
  const Vector3<S> Muw_w = ib.M_uw * w;
  const Vector3<S> Mua_adot = modal_product(model.M_ua, adot);
  const Vector3<S> p_w = ib.M_uw.transpose() * u + ib.M_ww * w + modal_product(ib.M_wa, adot);

  // Quadratic velocity vector: everything in the equations above except M v_dot.
  const Vector3<S> qv_r = -(A * (dM_uw * w + W * (Muw_w + Mua_adot)));
  const Vector3<S> qv_w = -(dM_uw.transpose() * u - ib.M_uw.transpose() * (W * u) + dM_ww * w + modal_product(dM_wa, adot) +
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
