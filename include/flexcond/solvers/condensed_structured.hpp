#pragma once
// Seed Eq. 1 in range-space form: with alpha_i = M_i^-1 (f_i - Phi_bar_i^T lambda),
// M_i = L_i L_i^T and Y_i = L_i^-1 Phi_bar_i^T (so Phi_bar_i M_i^-1 Phi_bar_i^T = Y_i^T Y_i),
//   S lambda = sum_i (Phi_bar_i M_i^-1 f_i + Phi_a_s,i S r_a,i) - r_c,
//   S = sum_i (Phi_bar_i M_i^-1 Phi_bar_i^T + N_bar_i),
// S factored by the block Cholesky along the topology (cost linear in the body count for chains
// and trees), then alpha body by body and Eq. 2.
#include "flexcond/solvers/block_cholesky.hpp"
#include "flexcond/solvers/body_condensation.hpp"

namespace flexcond::solvers {

/// F: how the bodies' modal constraint rows enter (CondensationForm, body_condensation.hpp).
template <class SceneT, CondensationForm F = CondensationForm::automatic>
class CondensedStructured : public SolverBase<SceneT, CondensedStructured<SceneT, F>> {
 public:
  static constexpr const char* name = "condensed_structured";
  explicit CondensedStructured(const SceneT&) {}

  Status factor(const SceneT& scene, const system::SceneData<SceneT>& data,
                const ShiftVector<SceneT>* shift = nullptr, const ModalFactors<SceneT>* modal = nullptr) noexcept {
    Status status = Status::ok;
    failure_ = {};
    schur_.clear();
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      if (status != Status::ok) return;
      auto& w = products_.template start<b>();
      if ((status = condense_body<b>(scene, data, c, w, shift, modal)) != Status::ok) {
        failure_.body = b;
        return;
      }
      for_each_attached<SceneT, b>([&](auto pc, auto lp, auto) {
        constexpr int p = decltype(pc)::value, Lp = decltype(lp)::value, Rp = SceneT::rows[p];
        for_each_attached<SceneT, b>([&](auto qc, auto lq, auto) {
          constexpr int q = decltype(qc)::value, Lq = decltype(lq)::value, Rq = SceneT::rows[q];
          if constexpr (p >= q) schur_.template add<p, q>(w.local_schur.template block<Rp, Rq>(Lp, Lq));
        });
      });
    });
    if (status != Status::ok) return status;
    system::for_each_removed_row(scene, [&](int, auto jc, int r) {
      constexpr int j = decltype(jc)::value, R = SceneT::rows[j];
      Eigen::Matrix<typename SceneT::Scalar, R, R> unit = Eigen::Matrix<typename SceneT::Scalar, R, R>::Zero();
      unit(r, r) = 1;
      schur_.template add<j, j>(unit);
    });
    if (!schur_.factor()) {
      failure_.joint = schur_.failed_joint();
      failure_.row = schur_.failed_row();
      return Status::singular_matrix;
    }
    return Status::ok;
  }

  /// Where the last factor() failed with singular_matrix: the body whose condensed mass is not
  /// positive definite, or the joint and row that depends on the rows eliminated before it.
  const FactorFailure& failure() const noexcept { return failure_; }

  Status substitute(const SceneT&, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_v,
                    const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_c, Eigen::Ref<VectorX<typename SceneT::Scalar>> x,
                    Eigen::Ref<VectorX<typename SceneT::Scalar>> lambda) noexcept {
    lambda = -rhs_c;
    // Zero forces (a projection's corrections): every body's f_i, S r_a and share of the
    // right-hand side are zero, so the forward half reduces to that.
    const bool forced = !(rhs_v.array() == typename SceneT::Scalar(0)).all();
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      if (!forced) {
        c.g.setZero();
        c.f_a.setZero();
        return;
      }
      condensed_rhs(c, rhs_v.data() + SceneT::v_offset(b));
      for_each_attached<SceneT, b>([&](auto jc, auto lc, auto) {
        constexpr int j = decltype(jc)::value, R = SceneT::rows[j];
        lambda.template segment<R>(SceneT::row_offset(j)) += c.rhs.template segment<R>(decltype(lc)::value);
      });
    });
    schur_.solve(lambda);
    if (!all_finite(lambda)) return Status::non_finite;
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      gather_multipliers<b, SceneT>(c, lambda);
      recover_body(c, x.data() + SceneT::v_offset(b));  // alpha_i, then Eq. 2
    });
    if (!all_finite(x)) return Status::non_finite;
    return Status::ok;
  }

  const BlockCholesky<SceneT>& schur() const noexcept { return schur_; }

 private:
  BodyCondensationTuple<SceneT, F> bodies_;
  ProductsStorage<SceneT, F> products_;
  BlockCholesky<SceneT> schur_;
  FactorFailure failure_;
};

}  // namespace flexcond::solvers
