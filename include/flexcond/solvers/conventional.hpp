#pragma once
// The conventional solve, the seed's baseline: the full augmented system
//   [M + diag(shift)  Phi_q^T] [x     ]   [rhs_v]
//   [Phi_q                 0 ] [lambda] = [rhs_c],   size sum(6 + NM_i) + nc, dense LU.
#include <Eigen/LU>

#include "flexcond/solvers/body_condensation.hpp"
#include "flexcond/solvers/lu_check.hpp"

namespace flexcond::solvers {

template <class SceneT>
class Conventional : public SolverBase<SceneT, Conventional<SceneT>> {
 public:
  static constexpr const char* name = "conventional";
  using Scalar = typename SceneT::Scalar;
  static constexpr int nv = SceneT::nv, nc = SceneT::nc, n = nv + nc;
  explicit Conventional(const SceneT&)
      : matrix_(MatrixX<Scalar>::Zero(n, n)), rhs_(VectorX<Scalar>::Zero(n)), solution_(VectorX<Scalar>::Zero(n)),
        lu_(n) {}

  Status factor(const SceneT&, const system::SceneData<SceneT>& data,
                const ShiftVector<SceneT>* shift = nullptr) noexcept {
    matrix_.setZero();
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
      const auto& d = system::hana::at_c<b>(data.bodies);
      matrix_.template block<6, 6>(o, o) = d.M_yy;
      matrix_.template block<6, NM>(o, o + 6) = d.M_ya;
      matrix_.template block<NM, 6>(o + 6, o) = d.M_ya.transpose();
      matrix_.template block<NM, NM>(o + 6, o + 6).setIdentity();
      if (shift) matrix_.template block<NM, NM>(o + 6, o + 6).diagonal() += shift->template segment<NM>(o + 6);
      for_each_attached<SceneT, b>([&](auto jc, auto, auto is_i) {
        constexpr int j = decltype(jc)::value, R = SceneT::rows[j], g = nv + SceneT::row_offset(j);
        const auto& jb = system::hana::at_c<j>(data.joints);
        const auto& Jy = [&]() -> const auto& { if constexpr (decltype(is_i)::value) return jb.Jy_i; else return jb.Jy_j; }();
        const auto& Ja = [&]() -> const auto& { if constexpr (decltype(is_i)::value) return jb.Ja_i; else return jb.Ja_j; }();
        matrix_.template block<R, 6>(g, o) = Jy;
        matrix_.template block<R, NM>(g, o + 6) = Ja;
        matrix_.template block<6, R>(o, g) = Jy.transpose();
        matrix_.template block<NM, R>(o + 6, g) = Ja.transpose();
      });
    });
    lu_.compute(matrix_);
    return detail::lu_is_regular(lu_) ? Status::ok : Status::singular_matrix;
  }

  Status substitute(const SceneT&, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_v,
                    const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& rhs_c, Eigen::Ref<VectorX<typename SceneT::Scalar>> x,
                    Eigen::Ref<VectorX<typename SceneT::Scalar>> lambda) noexcept {
    rhs_.template head<nv>() = rhs_v;
    rhs_.template tail<nc>() = rhs_c;
    solution_.noalias() = lu_.solve(rhs_);
    if (!solution_.allFinite()) return Status::non_finite;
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
