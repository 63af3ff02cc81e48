#pragma once
// The second dynamic condensation (seed Eq. 1-2, theory brief section 7). Per body, with
// M_aa = I from the orthonormal reduction:
//   M_i = M_yy - M_ya M_ya^T,  f_i = f_y - M_ya f_a,  Phi_bar_i = Phi_y - Phi_a M_ya^T,
//   N_bar = -sum Phi_a Phi_a^T,  gamma_bar = gamma - sum Phi_a f_a;
// then [M_bar Phi_bar^T; Phi_bar N_bar] [alpha; lambda] = [f_bar; gamma_bar]   (Eq. 1)
// and a_ddot_i = f_a - M_ya^T alpha_i - Phi_a^T lambda                          (Eq. 2).
// Two ways to solve Eq. 1: dense LU of the (6N + nc) matrix (the seed's method), or the
// range-space form S lambda = Phi_bar M_bar^-1 f_bar - gamma_bar with the block-sparse
// Cholesky of S along the topology (cost linear in the body count for chains and trees).
#include "flexcond/solvers/conventional.hpp"

namespace flexcond::solvers {

/// Per-body condensed mass, force and constraint blocks. singular_matrix if some M_i is not SPD.
template <class SceneT>
Status condense_bodies(system::SceneData<SceneT>& data) noexcept {
  Status status = Status::ok;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    auto& d = system::hana::at_c<b>(data.bodies);
    d.condensed_mass = d.M_yy;
    d.condensed_mass.noalias() -= d.M_ya * d.M_ya.transpose();
    d.condensed_force = d.f_y;
    d.condensed_force.noalias() -= d.M_ya * d.f_a;
    d.condensed_mass_llt.compute(d.condensed_mass);
    if (d.condensed_mass_llt.info() != Eigen::Success) {
      status = Status::singular_matrix;
      return;
    }
    d.Phi_bar = d.Phi_y;
    d.Phi_bar.noalias() -= d.Phi_a * d.M_ya.transpose();
    d.Minv_Phi_bar_T = d.Phi_bar.transpose();
    d.condensed_mass_llt.solveInPlace(d.Minv_Phi_bar_T);
    d.Phi_a_Phi_a_T.noalias() = d.Phi_a * d.Phi_a.transpose();
    d.local_schur = d.Phi_a_Phi_a_T;
    d.local_schur.noalias() += d.Phi_bar * d.Minv_Phi_bar_T;
  });
  return status;
}

/// Copies each body's share of the multipliers into its lambda_local.
template <class SceneT>
void gather_multipliers(system::SceneData<SceneT>& data) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    auto& d = system::hana::at_c<b>(data.bodies);
    for (const system::Attachment& at : data.attached[b])
      d.lambda_local.segment(at.local, at.rows) = data.lambda.segment(at.global, at.rows);
  });
}

/// Eq. 2 for every body, given alpha (in d.alpha) and lambda_local; writes data.v_dot.
template <class SceneT>
void modal_recovery(system::SceneData<SceneT>& data) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
    auto& d = system::hana::at_c<b>(data.bodies);
    d.a_ddot = d.f_a;
    d.a_ddot.noalias() -= d.M_ya.transpose() * d.alpha;
    d.a_ddot.noalias() -= d.Phi_a.transpose() * d.lambda_local;
    data.v_dot.template segment<6>(o) = d.alpha;
    data.v_dot.template segment<NM>(o + 6) = d.a_ddot;
  });
}

/// Seed Eq. 1 assembled densely (size 6N + nc) and solved by LU, then Eq. 2.
template <class SceneT>
Status solve_condensed_dense(const SceneT&, system::SceneData<SceneT>& data) noexcept {
  constexpr int N = SceneT::num_bodies, nc = SceneT::nc;
  if (const Status s = condense_bodies(data); s != Status::ok) return s;
  Eigen::MatrixXd& A = data.condensed_matrix;
  Eigen::VectorXd& rhs = data.condensed_rhs;
  A.setZero();
  rhs.tail(nc) = data.gamma;
  static_for<N>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    const auto& d = system::hana::at_c<b>(data.bodies);
    A.template block<6, 6>(6 * b, 6 * b) = d.condensed_mass;
    rhs.template segment<6>(6 * b) = d.condensed_force;
    for (const system::Attachment& p : data.attached[b]) {
      A.block(6 * N + p.global, 6 * b, p.rows, 6) = d.Phi_bar.middleRows(p.local, p.rows);
      A.block(6 * b, 6 * N + p.global, 6, p.rows) = d.Phi_bar.middleRows(p.local, p.rows).transpose();
      rhs.segment(6 * N + p.global, p.rows).noalias() -= d.Phi_a.middleRows(p.local, p.rows) * d.f_a;
      for (const system::Attachment& q : data.attached[b])
        A.block(6 * N + p.global, 6 * N + q.global, p.rows, q.rows) -= d.Phi_a_Phi_a_T.block(p.local, q.local, p.rows, q.rows);
    }
  });
  data.condensed_lu.compute(A);
  if (!detail::lu_is_regular(data.condensed_lu)) return Status::singular_matrix;
  data.condensed_solution = data.condensed_lu.solve(rhs);
  if (!data.condensed_solution.allFinite()) return Status::non_finite;
  data.lambda = data.condensed_solution.tail(nc);
  static_for<N>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    system::hana::at_c<b>(data.bodies).alpha = data.condensed_solution.template segment<6>(6 * b);
  });
  gather_multipliers(data);
  modal_recovery(data);
  return Status::ok;
}

/// Eq. 1 in range-space form with the topology-ordered block Cholesky of S, then Eq. 2.
template <class SceneT>
Status solve_condensed_structured(const SceneT&, system::SceneData<SceneT>& data) noexcept {
  constexpr int N = SceneT::num_bodies;
  if (const Status s = condense_bodies(data); s != Status::ok) return s;
  data.schur.clear();
  data.schur_rhs = -data.gamma;
  static_for<N>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    auto& d = system::hana::at_c<b>(data.bodies);
    // rhs_local = Phi_bar M_i^-1 f_i + Phi_a f_a
    d.rhs_local.noalias() = d.Minv_Phi_bar_T.transpose() * d.condensed_force;
    d.rhs_local.noalias() += d.Phi_a * d.f_a;
    for (const system::Attachment& p : data.attached[b]) {
      data.schur_rhs.segment(p.global, p.rows) += d.rhs_local.segment(p.local, p.rows);
      for (const system::Attachment& q : data.attached[b])
        if (p.joint >= q.joint) data.schur.add(p.joint, q.joint, d.local_schur.block(p.local, q.local, p.rows, q.rows));
    }
  });
  if (!data.schur.factor()) return Status::singular_matrix;
  data.lambda = data.schur_rhs;
  data.schur.solve(data.lambda);
  if (!data.lambda.allFinite()) return Status::non_finite;
  gather_multipliers(data);
  static_for<N>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    auto& d = system::hana::at_c<b>(data.bodies);
    // alpha_i = M_i^-1 (f_i - Phi_bar^T lambda) = M_i^-1 f_i - (M_i^-1 Phi_bar^T) lambda
    d.alpha = d.condensed_mass_llt.solve(d.condensed_force);
    d.alpha.noalias() -= d.Minv_Phi_bar_T * d.lambda_local;
  });
  modal_recovery(data);
  if (!data.v_dot.allFinite()) return Status::non_finite;
  return Status::ok;
}

enum class Solver { conventional, condensed_dense, condensed_structured };

inline const char* to_string(Solver s) noexcept {
  switch (s) {
    case Solver::conventional: return "conventional";
    case Solver::condensed_dense: return "condensed_dense";
    case Solver::condensed_structured: return "condensed_structured";
  }
  return "?";
}

/// Accelerations and multipliers for the state last passed to system::evaluate().
template <class SceneT>
Status solve(const SceneT& scene, system::SceneData<SceneT>& data, Solver s) noexcept {
  switch (s) {
    case Solver::conventional: return solve_conventional(scene, data);
    case Solver::condensed_dense: return solve_condensed_dense(scene, data);
    case Solver::condensed_structured: return solve_condensed_structured(scene, data);
  }
  return Status::singular_matrix;
}

}  // namespace flexcond::solvers
