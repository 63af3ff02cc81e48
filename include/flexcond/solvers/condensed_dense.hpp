#pragma once
// Seed Eq. 1 assembled densely and solved by LU, as the seed does:
//   [M_bar  Phi_bar^T] [alpha ]   [f_bar                  ]
//   [Phi_bar  -N_bar ] [lambda] = [r_c - sum Phi_a_s S r_a],   size 6N + nc,
// then Eq. 2 body by body.
#include <Eigen/LU>

#include "flexcond/solvers/body_condensation.hpp"
#include "flexcond/solvers/lu_check.hpp"

namespace flexcond::solvers {

namespace detail {
/// Body blocks of the bordered matrix: M_i at (o, o), Phi_bar_i at rows g[k] (attachment k's rows
/// in the bordered system) and its transpose, -N_bar_i between the attached rows, taken from the
/// local Schur blocks as N_bar (p, q) = local_schur (p, q) - Y_p^T Y_q (p >= q; above by symmetry).
template <class S, int NM, class Rows, bool Gram, std::size_t K>
void put_condensed_blocks(MatrixX<S>& m, int o, const std::array<int, K>& g, const CondensationBlocks<S, NM, Rows, Gram>& c,
                          const CondensationProducts<S, NM, Rows>& w) noexcept {
  m.template block<6, 6>(o, o) = w.condensed_mass;
  static_for<Rows::count>([&](auto pc) {
    constexpr int p = decltype(pc)::value, Lp = Rows::offset(p), Rp = Rows::rows[p];
    const int gp = g[p];
    m.template block<Rp, 6>(gp, o) = w.Phi_bar.template middleRows<Rp>(Lp);
    m.template block<6, Rp>(o, gp) = w.Phi_bar.template middleRows<Rp>(Lp).transpose();
    static_for<p + 1>([&](auto qc) {
      constexpr int q = decltype(qc)::value, Lq = Rows::offset(q), Rq = Rows::rows[q];
      Eigen::Matrix<S, Rp, Rq> n_bar = w.local_schur.template block<Rp, Rq>(Lp, Lq);
      n_bar.noalias() -= c.Y.template middleCols<Rp>(Lp).transpose().lazyProduct(c.Y.template middleCols<Rq>(Lq));
      m.template block<Rp, Rq>(gp, g[q]) -= n_bar;
      if constexpr (q < p) m.template block<Rq, Rp>(g[q], gp) -= n_bar.transpose();
    });
  });
}
/// out[g[k] ...] -= the body's stacked rows of attachment k (pattern Rows).
template <class Rows, class S, std::size_t K>
void subtract_rows(VectorX<S>& out, const std::array<int, K>& g, const Eigen::Matrix<S, Rows::total, 1>& rows) noexcept {
  static_for<Rows::count>([&](auto mc) {
    constexpr int m = decltype(mc)::value;
    out.template segment<Rows::rows[m]>(g[m]) -= rows.template segment<Rows::rows[m]>(Rows::offset(m));
  });
}
}  // namespace detail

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
                const ShiftVector<SceneT>* shift = nullptr, const ModalFactors<SceneT>* modal = nullptr) noexcept {
    Status status = Status::ok;
    matrix_.setZero();
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      if (status != Status::ok) return;
      auto& w = products_.template start<b>();
      if ((status = condense_body<b>(scene, data, c, w, shift, modal)) != Status::ok) return;
      detail::put_condensed_blocks(matrix_, 6 * b, bordered_rows<b>, c, w);
    });
    if (status != Status::ok) return status;
    system::for_each_removed_row(scene, [&](int g, auto, int) { matrix_(6 * N + g, 6 * N + g) = Scalar(-1); });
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
      condense_rhs(c, rhs_v.data() + SceneT::v_offset(b));
      rhs_.template segment<6>(6 * b) = c.f;
      c.rhs.setZero();
      add_modal_rhs(c, c.rhs);
      detail::subtract_rows<typename std::decay_t<decltype(c)>::Attachments>(rhs_, bordered_rows<b>, c.rhs);
    });
    solution_.noalias() = lu_.solve(rhs_);
    if (!all_finite(solution_)) return Status::non_finite;
    lambda = solution_.template tail<nc>();
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      auto& c = system::hana::at_c<b>(bodies_);
      c.alpha = solution_.template segment<6>(6 * b);
      gather_multipliers<b, SceneT>(c, lambda);
      modal_recovery(c, x.data() + SceneT::v_offset(b));
    });
    return Status::ok;
  }

 private:
  /// Rows of body B's attached joints in the bordered system (6N + scene row), attachment order.
  template <int B>
  static constexpr std::array<int, (SceneT::num_attached(B) > 0 ? SceneT::num_attached(B) : 1)> bordered_rows = [] {
    std::array<int, (SceneT::num_attached(B) > 0 ? SceneT::num_attached(B) : 1)> out{};
    for (int k = 0; k < SceneT::num_attached(B); ++k)
      out[static_cast<std::size_t>(k)] = 6 * N + SceneT::row_offset(SceneT::attached_joints(B)[static_cast<std::size_t>(k)]);
    return out;
  }();

  BodyCondensationTuple<SceneT, F> bodies_;
  ProductsStorage<SceneT, F> products_;
  MatrixX<Scalar> matrix_;  // 6N + nc: dense by design, allocated once here
  VectorX<Scalar> rhs_, solution_;
  Eigen::PartialPivLU<MatrixX<Scalar>> lu_;
};

}  // namespace flexcond::solvers
