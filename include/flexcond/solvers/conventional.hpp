#pragma once
// The conventional solve, the seed's baseline: the full augmented system
//   [M + diag(shift)  Phi_q^T] [x     ]   [rhs_v]
//   [Phi_q                 0 ] [lambda] = [rhs_c],   size sum(6 + NM_i) + nc, dense LU.
#include <Eigen/LU>

#include "flexcond/solvers/body_condensation.hpp"
#include "flexcond/solvers/lu_check.hpp"

namespace flexcond::solvers {

namespace detail {
/// Body blocks of M + diag(shift) at v offset o: M_yy, M_ya and its transpose, I + shift_a, or
/// the full modal block L L^T when modal_L (ModalFactors) is given.
template <int NM, class S>
void put_body_mass(MatrixX<S>& m, int o, const body::FlexibleBodyData<NM, S>& d, const S* modal_shift,
                   const S* modal_L) noexcept {
  m.template block<6, 6>(o, o) = d.M_yy;
  m.template block<6, NM>(o, o + 6) = d.M_ya;
  m.template block<NM, 6>(o + 6, o) = d.M_ya.transpose();
  if (modal_L) {
    m.template block<NM, NM>(o + 6, o + 6) = modal_block<NM>(modal_L);
    return;
  }
  m.template block<NM, NM>(o + 6, o + 6).setIdentity();
  if (modal_shift) m.template block<NM, NM>(o + 6, o + 6).diagonal() += Eigen::Map<const VectorN<S, NM>>(modal_shift);
}
/// One body side of a joint: its rows [Jy Ja] at (g, o) and their transpose at (o, g).
template <int R, int NM, class S>
void put_side_rows(MatrixX<S>& m, int g, int o, const Eigen::Matrix<S, R, 6>& Jy, const Eigen::Matrix<S, R, NM>& Ja) noexcept {
  m.template block<R, 6>(g, o) = Jy;
  m.template block<R, NM>(g, o + 6) = Ja;
  m.template block<6, R>(o, g) = Jy.transpose();
  m.template block<NM, R>(o + 6, g) = Ja.transpose();
}
}  // namespace detail

/// The augmented matrix [M + diag(shift), Phi_q^T; Phi_q, 0] of the last evaluation into m
/// ((nv + nc) x (nv + nc), zeroed first); shift: nv entries of the modal shift, or null; modal:
/// full modal blocks of some bodies (ModalFactors), or null.
template <class SceneT>
void assemble_augmented(const system::SceneData<SceneT>& data, const ShiftVector<SceneT>* shift,
                        MatrixX<typename SceneT::Scalar>& m, const ModalFactors<SceneT>* modal = nullptr) noexcept {
  constexpr int nv = SceneT::nv;
  m.setZero();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, o = SceneT::v_offset(b);
    detail::put_body_mass(m, o, system::hana::at_c<b>(data.bodies), shift ? shift->data() + o + 6 : nullptr,
                          modal ? modal->factor[b] : nullptr);
    for_each_attached<SceneT, b>([&](auto jc, auto, auto is_i) {
      constexpr int j = decltype(jc)::value;
      const auto& jb = system::hana::at_c<j>(data.joints);
      if constexpr (decltype(is_i)::value) detail::put_side_rows(m, nv + SceneT::row_offset(j), o, jb.Jy_i, jb.Ja_i);
      else detail::put_side_rows(m, nv + SceneT::row_offset(j), o, jb.Jy_j, jb.Ja_j);
    });
  });
}

template <class SceneT>
class Conventional : public SolverBase<SceneT, Conventional<SceneT>> {
 public:
  static constexpr const char* name = "conventional";
  using Scalar = typename SceneT::Scalar;
  static constexpr int nv = SceneT::nv, nc = SceneT::nc, n = nv + nc;
  explicit Conventional(const SceneT&)
      : matrix_(MatrixX<Scalar>::Zero(n, n)), rhs_(VectorX<Scalar>::Zero(n)), solution_(VectorX<Scalar>::Zero(n)),
        lu_(n) {}

  Status factor(const SceneT& scene, const system::SceneData<SceneT>& data,
                const ShiftVector<SceneT>* shift = nullptr, const ModalFactors<SceneT>* modal = nullptr) noexcept {
    assemble_augmented(data, shift, matrix_, modal);
    system::for_each_removed_row(scene, [&](int g, auto, int) { matrix_(nv + g, nv + g) = Scalar(-1); });
    lu_.compute(matrix_);
    return detail::lu_is_regular(lu_) ? Status::ok : Status::singular_matrix;
  }

  Status substitute(const SceneT&, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_v,
                    const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_c, Eigen::Ref<VectorX<typename SceneT::Scalar>> x,
                    Eigen::Ref<VectorX<typename SceneT::Scalar>> lambda) noexcept {
    rhs_.template head<nv>() = rhs_v;
    rhs_.template tail<nc>() = rhs_c;
    solution_.noalias() = lu_.solve(rhs_);
    if (!all_finite(solution_)) return Status::non_finite;
    x = solution_.template head<nv>();
    lambda = solution_.template tail<nc>();
    return Status::ok;
  }

 private:
  MatrixX<Scalar> matrix_;  // dense by design (the baseline), allocated once here
  VectorX<Scalar> rhs_, solution_;
  Eigen::PartialPivLU<MatrixX<Scalar>> lu_;
};

}  // namespace flexcond::solvers
