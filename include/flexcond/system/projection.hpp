#pragma once
// Constraint drift control. Projection: mass-weighted projection of positions and velocities
// onto the constraint manifold, reusing the chosen solver on Eq. 1 with zero forces:
//   M delta + Phi_q^T mu = 0,  Phi_q delta = -c   =>   delta = -M^-1 Phi_q^T S^-1 c.
// Baumgarte (1972): solve c_ddot + 2 alpha c_dot + beta^2 c = 0 instead of c_ddot = 0, so the
// drift of an acceleration-level solve decays instead of growing.
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::system {

template <class SceneT>
void clear_forces(SceneData<SceneT>& data) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    auto& d = hana::at_c<decltype(bc)::value>(data.bodies);
    d.f_y.setZero();
    d.f_a.setZero();
  });
}

/// c_dot = Phi_q v for the rows evaluated last (gamma is overwritten by the caller).
template <class SceneT>
void constraint_rate(SceneData<SceneT>& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                     Eigen::Ref<Eigen::VectorXd> c_dot) noexcept {
  c_dot.setZero();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
    const auto& d = hana::at_c<b>(data.bodies);
    for (const Attachment& at : data.attached[b]) {
      c_dot.segment(at.global, at.rows).noalias() += d.Phi_y.middleRows(at.local, at.rows) * v.template segment<6>(o);
      c_dot.segment(at.global, at.rows).noalias() += d.Phi_a.middleRows(at.local, at.rows) * v.template segment<NM>(o + 6);
    }
  });
}

struct Baumgarte {
  double alpha = 0.0;  ///< 1/s, damping of the violation; 0 with beta = 0: off
  double beta = 0.0;   ///< 1/s, its stiffness (rad/s)
  bool enabled() const noexcept { return alpha != 0.0 || beta != 0.0; }
};

/// gamma <- gamma - 2 alpha c_dot - beta^2 c at the state evaluated last; c_dot is scratch (nc).
template <class SceneT>
void apply_baumgarte(SceneData<SceneT>& data, const Eigen::Ref<const Eigen::VectorXd>& v, const Baumgarte& bg,
                     Eigen::Ref<Eigen::VectorXd> c_dot) noexcept {
  if (!bg.enabled()) return;
  constraint_rate(data, v, c_dot);
  data.gamma.noalias() -= (2.0 * bg.alpha) * c_dot;
  data.gamma.noalias() -= (bg.beta * bg.beta) * data.value;
}

struct ProjectionOptions {
  double tolerance = 1e-12;      ///< max |c| (m or rad-equivalent) to stop position iterations
  double max_violation = 1e-8;   ///< above this after max_iterations the projection fails
  int max_iterations = 4;
};

/// Projects q (position, Gauss-Newton) then v (velocity, one linear step) in place.
/// Writes the remaining position violation max|c| into `violation`.
template <class SceneT>
Status project(const SceneT& scene, SceneData<SceneT>& data, Eigen::Ref<Eigen::VectorXd> q,
               Eigen::Ref<Eigen::VectorXd> v, solvers::Solver solver, double& violation,
               const ProjectionOptions& opt = {}) noexcept {
  if constexpr (SceneT::nc == 0) {
    violation = 0.0;
    return Status::ok;
  } else {
    for (int it = 0; it <= opt.max_iterations; ++it) {
      if (const Status s = evaluate(scene, data, q, v); s != Status::ok) return s;
      violation = data.value.cwiseAbs().maxCoeff();
      if (violation <= opt.tolerance) break;
      if (it == opt.max_iterations) {
        if (violation > opt.max_violation) return Status::not_converged;
        break;
      }
      clear_forces(data);
      data.gamma = -data.value;
      if (const Status s = solvers::solve(scene, data, solver); s != Status::ok) return s;
      retract<SceneT>(q, data.v_dot);
    }
    constraint_rate(data, v, data.gamma);
    data.gamma = -data.gamma;
    clear_forces(data);
    if (const Status s = solvers::solve(scene, data, solver); s != Status::ok) return s;
    v += data.v_dot;
    return Status::ok;
  }
}

}  // namespace flexcond::system
