#pragma once
// The second dynamic condensation of one body (seed Eq. 1-2, theory brief section 7). With the
// modal block D = I + diag(shift) (D = I from the orthonormal reduction; generalized-alpha adds
// its K_e) and S = D^-1/2, the modal columns are scaled, M_ya_s = M_ya S, Phi_a_s = Phi_a S, so
//   M_i = M_yy - M_ya_s M_ya_s^T,  Phi_bar_i = Phi_y - Phi_a_s M_ya_s^T,  N_bar_i = Phi_a_s Phi_a_s^T,
// and for a right-hand side [r_y; r_a; r_c]:  f_i = r_y - M_ya_s (S r_a)               (Eq. 1 rhs)
//   a_ddot_i = S (S r_a - M_ya_s^T alpha_i - Phi_a_s^T lambda_i)                        (Eq. 2).
// The joint rows of the body are gathered from the joint blocks at compile-time offsets.
#include "flexcond/solvers/small_cholesky.hpp"
#include "flexcond/solvers/solver_base.hpp"

namespace flexcond::solvers {

/// Condensed blocks of body B of a scene: R = rows of the joints acting on it, NM its modes.
template <class SceneT, int B>
struct BodyCondensation {
  static constexpr int NM = SceneT::nm[B];
  static constexpr int R = SceneT::body_rows(B);
  using Scalar = typename SceneT::Scalar;
  using ModalVector = Eigen::Matrix<Scalar, NM, 1>;
  using RowVector = Eigen::Matrix<Scalar, R, 1>;

  ModalVector scale = ModalVector::Ones();                           ///< S = (1 + shift)^-1/2
  Eigen::Matrix<Scalar, 6, NM> M_ya = Eigen::Matrix<Scalar, 6, NM>::Zero();   ///< M_ya S
  Eigen::Matrix<Scalar, R, 6> Phi_y = Eigen::Matrix<Scalar, R, 6>::Zero();    ///< joint rows on y
  Eigen::Matrix<Scalar, R, NM> Phi_a = Eigen::Matrix<Scalar, R, NM>::Zero();  ///< joint rows on a, times S
  Matrix6<Scalar> condensed_mass = Matrix6<Scalar>::Zero();                        ///< M_i
  Matrix6<Scalar> condensed_mass_L = Matrix6<Scalar>::Identity();                  ///< its Cholesky factor (lower)
  Eigen::Matrix<Scalar, R, 6> Phi_bar = Eigen::Matrix<Scalar, R, 6>::Zero();
  /// Y = L_i^-1 Phi_bar^T with M_i = L_i L_i^T, so Phi_bar M_i^-1 Phi_bar^T = Y^T Y.
  Eigen::Matrix<Scalar, 6, R> Y = Eigen::Matrix<Scalar, 6, R>::Zero();
  Eigen::Matrix<Scalar, R, R> N_bar = Eigen::Matrix<Scalar, R, R>::Zero();           ///< Phi_a_s Phi_a_s^T
  Eigen::Matrix<Scalar, R, R> local_schur = Eigen::Matrix<Scalar, R, R>::Zero();     ///< Y^T Y + N_bar
  // Substitution scratch.
  Vector6<Scalar> f = Vector6<Scalar>::Zero();            ///< f_i
  Vector6<Scalar> g = Vector6<Scalar>::Zero();            ///< L_i^-1 f_i
  ModalVector f_a = ModalVector::Zero();    ///< S r_a
  RowVector rhs = RowVector::Zero();        ///< Y^T L_i^-1 f_i + Phi_a_s S r_a = Phi_bar M_i^-1 f_i + ...
  RowVector lambda = RowVector::Zero();     ///< multipliers of the attached rows
  Vector6<Scalar> alpha = Vector6<Scalar>::Zero();        ///< [r_ddot; omega_dot']
};

template <class SceneT, class Idx>
struct BodyCondensations;
template <class SceneT, int... B>
struct BodyCondensations<SceneT, std::integer_sequence<int, B...>> {
  using type = system::hana::tuple<BodyCondensation<SceneT, B>...>;
};
template <class SceneT>
using BodyCondensationTuple =
    typename BodyCondensations<SceneT, std::make_integer_sequence<int, SceneT::num_bodies>>::type;

/// Calls f(j_constant, local_offset_constant, is_side_i) for every joint acting on body B.
template <class SceneT, int B, class F>
constexpr void for_each_attached(F&& f) {
  static_for<SceneT::num_attached(B)>([&](auto kc) {
    constexpr int j = SceneT::attached_joints(B)[decltype(kc)::value];
    f(std::integral_constant<int, j>{}, std::integral_constant<int, SceneT::local_offset(j, B)>{},
      std::bool_constant<SceneT::side_i[j] == B>{});
  });
}

/// Forms body B's condensed blocks. singular_matrix if M_i is not positive definite.
template <class SceneT, int B>
Status condense_body(const system::SceneData<SceneT>& data, BodyCondensation<SceneT, B>& c,
                     const ShiftVector<SceneT>* shift) noexcept {
  constexpr int NM = SceneT::nm[B], R = SceneT::body_rows(B);
  const auto& d = system::hana::at_c<B>(data.bodies);
  for_each_attached<SceneT, B>([&](auto jc, auto lc, auto is_i) {
    constexpr int j = decltype(jc)::value, L = decltype(lc)::value, R = SceneT::rows[j];
    const auto& jb = system::hana::at_c<j>(data.joints);
    if constexpr (decltype(is_i)::value) {
      c.Phi_y.template middleRows<R>(L) = jb.Jy_i;
      c.Phi_a.template middleRows<R>(L) = jb.Ja_i;
    } else {
      c.Phi_y.template middleRows<R>(L) = jb.Jy_j;
      c.Phi_a.template middleRows<R>(L) = jb.Ja_j;
    }
  });
  if constexpr (NM > 0) {
    if (shift) {
      c.scale = (typename SceneT::Scalar(1) + shift->template segment<NM>(SceneT::v_offset(B) + 6).array()).rsqrt().matrix();
      c.M_ya = d.M_ya * c.scale.asDiagonal();
      c.Phi_a = c.Phi_a * c.scale.asDiagonal();
    } else {
      c.scale.setOnes();
      c.M_ya = d.M_ya;
    }
  }
  // Per-body blocks are small and fixed: coefficient-based products (lazyProduct) and unrolled
  // substitutions, never Eigen's blocked kernels for large or dynamic operands.
  c.condensed_mass = d.M_yy;
  c.condensed_mass.noalias() -= c.M_ya.lazyProduct(c.M_ya.transpose());
  c.condensed_mass_L = c.condensed_mass;
  if (!detail::cholesky_in_place<6>(c.condensed_mass_L)) return Status::singular_matrix;
  c.Phi_bar = c.Phi_y;
  c.Phi_bar.noalias() -= c.Phi_a.lazyProduct(c.M_ya.transpose());
  c.Y = c.Phi_bar.transpose();
  if constexpr (R > 0)
    for (int k = 0; k < R; ++k) detail::forward_substitute<6>(c.condensed_mass_L, c.Y.col(k));
  c.N_bar.noalias() = c.Phi_a.lazyProduct(c.Phi_a.transpose());
  c.local_schur = c.N_bar;
  c.local_schur.noalias() += c.Y.transpose().lazyProduct(c.Y);
  return Status::ok;
}

/// Right-hand side of body B: f_i and S r_a from rhs_v (v layout).
template <class SceneT, int B>
void condense_rhs(BodyCondensation<SceneT, B>& c, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_v) noexcept {
  constexpr int NM = SceneT::nm[B], o = SceneT::v_offset(B);
  c.f_a = c.scale.cwiseProduct(rhs_v.template segment<NM>(o + 6));
  c.f = rhs_v.template segment<6>(o);
  c.f.noalias() -= c.M_ya.lazyProduct(c.f_a);
}

/// Eq. 2 for body B given c.alpha and c.lambda: writes [alpha; a_ddot] into x (v layout).
template <class SceneT, int B>
void modal_recovery(const BodyCondensation<SceneT, B>& c, Eigen::Ref<VectorX<typename SceneT::Scalar>> x) noexcept {
  constexpr int NM = SceneT::nm[B], o = SceneT::v_offset(B);
  x.template segment<6>(o) = c.alpha;
  VectorN<typename SceneT::Scalar, NM> t = c.f_a;
  t.noalias() -= c.M_ya.transpose().lazyProduct(c.alpha);
  t.noalias() -= c.Phi_a.transpose().lazyProduct(c.lambda);
  x.template segment<NM>(o + 6) = c.scale.cwiseProduct(t);
}

/// Copies body B's share of the multipliers (scene row order) into c.lambda.
template <class SceneT, int B>
void gather_multipliers(BodyCondensation<SceneT, B>& c, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& lambda) noexcept {
  for_each_attached<SceneT, B>([&](auto jc, auto lc, auto) {
    constexpr int j = decltype(jc)::value, R = SceneT::rows[j];
    c.lambda.template segment<R>(decltype(lc)::value) = lambda.template segment<R>(SceneT::row_offset(j));
  });
}

}  // namespace flexcond::solvers
