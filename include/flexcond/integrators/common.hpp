#pragma once
// What every integrator shares: the per-step report and one acceleration evaluation
// (evaluate, optional Baumgarte stabilisation, solve) at a given (q, v).
#include <limits>

#include "flexcond/system/projection.hpp"

namespace flexcond::integrators {

struct StepReport {
  Status status = Status::ok;
  /// max |c(q)| after the projection; NaN when the step did not project (not measured).
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;  ///< Newton iterations of an implicit step (0 for explicit methods)
  double correction = 0.0;  ///< last Newton correction in units of its tolerance (<= 1: converged)
};

/// data.v_dot and data.lambda at (q, v); c_dot_scratch has nc entries (used by Baumgarte only).
template <class SceneT>
Status accelerations(const SceneT& scene, system::SceneData<SceneT>& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v, solvers::Solver solver,
                     const system::Baumgarte& baumgarte, Eigen::Ref<Eigen::VectorXd> c_dot_scratch) noexcept {
  if (const Status s = system::evaluate(scene, data, q, v); s != Status::ok) return s;
  system::apply_baumgarte(data, v, baumgarte, c_dot_scratch);
  return solvers::solve(scene, data, solver);
}

/// End of a fixed step: optional projection of (q_new, v_new), then the finite check. On ok the
/// caller commits q_new, v_new to its state; otherwise it returns the status untouched.
template <class SceneT>
Status finish_step(const SceneT& scene, system::SceneData<SceneT>& data, Eigen::VectorXd& q_new, Eigen::VectorXd& v_new,
                   bool project, solvers::Solver solver, const system::ProjectionOptions& projection,
                   double& violation) noexcept {
  if (project)
    if (const Status s = system::project(scene, data, q_new, v_new, solver, violation, projection); s != Status::ok)
      return s;
  if (!q_new.allFinite() || !v_new.allFinite()) return Status::non_finite;
  return Status::ok;
}

}  // namespace flexcond::integrators
