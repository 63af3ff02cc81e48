#pragma once
// The conventional solve, the seed's baseline: the full augmented system
//   [M  Phi_q^T] [v_dot ]   [Q    ]
//   [Phi_q   0 ] [lambda] = [gamma],   size sum(6 + NM_i) + nc, dense LU.
#include "flexcond/core/status.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::solvers {

namespace detail {
/// Smallest LU pivot relative to the largest: below ~eps the system is numerically singular.
inline bool lu_is_regular(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) noexcept {
  const double dmax = lu.matrixLU().diagonal().cwiseAbs().maxCoeff();
  const double dmin = lu.matrixLU().diagonal().cwiseAbs().minCoeff();
  return dmax > 0.0 && dmin > 1e-14 * dmax;
}
}  // namespace detail

template <class SceneT>
Status solve_conventional(const SceneT&, system::SceneData<SceneT>& data) noexcept {
  constexpr int nv = SceneT::nv;
  Eigen::MatrixXd& A = data.full_matrix;
  Eigen::VectorXd& rhs = data.full_rhs;
  A.setZero();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
    const auto& d = system::hana::at_c<b>(data.bodies);
    A.template block<6, 6>(o, o) = d.M_yy;
    A.template block<6, NM>(o, o + 6) = d.M_ya;
    A.template block<NM, 6>(o + 6, o) = d.M_ya.transpose();
    A.template block<NM, NM>(o + 6, o + 6).setIdentity();
    rhs.template segment<6>(o) = d.f_y;
    rhs.template segment<NM>(o + 6) = d.f_a;
    for (const system::Attachment& at : data.attached[b]) {
      A.block(nv + at.global, o, at.rows, 6) = d.Phi_y.middleRows(at.local, at.rows);
      A.block(nv + at.global, o + 6, at.rows, NM) = d.Phi_a.middleRows(at.local, at.rows);
      A.block(o, nv + at.global, 6, at.rows) = d.Phi_y.middleRows(at.local, at.rows).transpose();
      A.block(o + 6, nv + at.global, NM, at.rows) = d.Phi_a.middleRows(at.local, at.rows).transpose();
    }
  });
  rhs.tail(SceneT::nc) = data.gamma;
  data.full_lu.compute(A);
  if (!detail::lu_is_regular(data.full_lu)) return Status::singular_matrix;
  data.full_solution = data.full_lu.solve(rhs);
  if (!data.full_solution.allFinite()) return Status::non_finite;
  data.v_dot = data.full_solution.head(nv);
  data.lambda = data.full_solution.tail(SceneT::nc);
  return Status::ok;
}

}  // namespace flexcond::solvers
