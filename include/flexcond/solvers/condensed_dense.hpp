#pragma once
// Seed Eq. 1 assembled densely and solved by LU, as the seed does:
//   [M_bar  Phi_bar^T] [alpha ]   [f_bar                  ]
//   [Phi_bar  -N_bar ] [lambda] = [r_c - sum Phi_a_s S r_a],   size 6N + nc,
// then Eq. 2 body by body.
#include <Eigen/LU>

#include "flexcond/solvers/body_condensation.hpp"
#include "flexcond/solvers/lu_check.hpp"

namespace flexcond::solvers {

/// F: how the bodies' modal constraint rows enter (CondensationForm, body_condensation.hpp).
template <class SceneT, CondensationForm F = CondensationForm::automatic>
class CondensedDense : public SolverBase<SceneT, CondensedDense<SceneT, F>> {
 public:
  static constexpr const char* name = "condensed_dense";
  using Scalar = typename SceneT::Scalar;
  static constexpr int N = SceneT::num_bodies, nc = SceneT::nc, n = 6 * N + nc;
  explicit CondensedDense(const SceneT&)
      : matrix_(MatrixX<Scalar>::Zero(n, n)), rhs_(VectorX<Scalar>::Zero(n)), solution_(VectorX<Scalar>::Zero(n)),
        lu_(n) {}

  Status factor(const SceneT& scene, const system::SceneData<SceneT>& data,
                const ShiftVector<SceneT>* shift = nullptr) noexcept {
    Status status = Status::ok;
    matrix_.setZero();
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      if (status != Status::ok) return;
      if ((status = condense_body(scene, data, c, shift)) != Status::ok) return;
      matrix_.template block<6, 6>(6 * b, 6 * b) = c.condensed_mass;
      for_each_attached<SceneT, b>([&](auto pc, auto lp, auto) {
        constexpr int p = decltype(pc)::value, Lp = decltype(lp)::value, Rp = SceneT::rows[p];
        constexpr int gp = 6 * N + SceneT::row_offset(p);
        matrix_.template block<Rp, 6>(gp, 6 * b) = c.Phi_bar.template middleRows<Rp>(Lp);
        matrix_.template block<6, Rp>(6 * b, gp) = c.Phi_bar.template middleRows<Rp>(Lp).transpose();
        for_each_attached<SceneT, b>([&](auto qc, auto lq, auto) {
          constexpr int q = decltype(qc)::value, Lq = decltype(lq)::value, Rq = SceneT::rows[q];
          matrix_.template block<Rp, Rq>(gp, 6 * N + SceneT::row_offset(q)) -= c.N_bar.template block<Rp, Rq>(Lp, Lq);
        });
      });
    });
    if (status != Status::ok) return status;
    lu_.compute(matrix_);
    return detail::lu_is_regular(lu_) ? Status::ok : Status::singular_matrix;
  }

  Status substitute(const SceneT&, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_v,
                    const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_c, Eigen::Ref<VectorX<typename SceneT::Scalar>> x,
                    Eigen::Ref<VectorX<typename SceneT::Scalar>> lambda) noexcept {
    rhs_.template tail<nc>() = rhs_c;
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      condense_rhs<SceneT, b>(c, rhs_v);
      rhs_.template segment<6>(6 * b) = c.f;
      c.rhs.setZero();
      add_modal_rhs(c, c.rhs);
      for_each_attached<SceneT, b>([&](auto jc, auto lc, auto) {
        constexpr int j = decltype(jc)::value, R = SceneT::rows[j];
        rhs_.template segment<R>(6 * N + SceneT::row_offset(j)) -= c.rhs.template segment<R>(decltype(lc)::value);
      });
    });
    solution_.noalias() = lu_.solve(rhs_);
    if (!solution_.allFinite()) return Status::non_finite;
    lambda = solution_.template tail<nc>();
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      c.alpha = solution_.template segment<6>(6 * b);
      gather_multipliers<SceneT, b>(c, lambda);
      modal_recovery<SceneT, b>(c, x);
    });
    return Status::ok;
  }

 private:
  BodyCondensationTuple<SceneT, F> bodies_;
  MatrixX<Scalar> matrix_;  // 6N + nc: dense by design, allocated once here
  VectorX<Scalar> rhs_, solution_;
  Eigen::PartialPivLU<MatrixX<Scalar>> lu_;
};

}  // namespace flexcond::solvers
