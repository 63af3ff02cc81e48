#pragma once
// Classical fixed-step RK4 on (q, v) with the chosen acceleration solver, quaternion
// normalisation and optional constraint projection after the step. Allocation-free and
// noexcept per step; on any failure the caller's state is left exactly as it was.
#include <limits>

#include "flexcond/system/projection.hpp"

namespace flexcond::integrators {

struct StepReport {
  Status status = Status::ok;
  /// max |c(q)| after the projection; NaN when the step did not project (not measured).
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
};

template <class SceneT>
class RK4 {
 public:
  struct Options {
    solvers::Solver solver = solvers::Solver::condensed_structured;
    bool project = true;
    system::ProjectionOptions projection{};
  };

  explicit RK4(const SceneT&, Options opt = {}) : opt_(opt) {
    for (Eigen::VectorXd* x : {&kq_[0], &kq_[1], &kq_[2], &kq_[3], &q_stage_, &q_new_}) x->setZero(SceneT::nq);
    for (Eigen::VectorXd* x : {&kv_[0], &kv_[1], &kv_[2], &kv_[3], &v_stage_, &v_new_}) x->setZero(SceneT::nv);
  }

  const Options& options() const noexcept { return opt_; }

  /// Advances state by h. `data` is scratch for the step: afterwards it holds the last stage's
  /// or the projection's quantities, not those of the new state; call system::evaluate() before
  /// reading energies or accelerations of the new state.
  StepReport step(const SceneT& scene, system::SceneData<SceneT>& data, system::State& state, double h) noexcept {
    StepReport rep;
    if (!(h > 0.0) || !std::isfinite(h)) {
      rep.status = Status::step_too_small;
      return rep;
    }
    const double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (int s = 0; s < 4; ++s) {
      q_stage_ = state.q;
      v_stage_ = state.v;
      if (s > 0) {
        q_stage_.noalias() += (c[s] * h) * kq_[s - 1];
        v_stage_.noalias() += (c[s] * h) * kv_[s - 1];
        system::normalize_quaternions<SceneT>(q_stage_);
      }
      if ((rep.status = rates(scene, data, q_stage_, v_stage_, kq_[s], kv_[s])) != Status::ok) return rep;
    }
    q_new_ = state.q;
    v_new_ = state.v;
    q_new_.noalias() += (h / 6.0) * (kq_[0] + 2.0 * kq_[1] + 2.0 * kq_[2] + kq_[3]);
    v_new_.noalias() += (h / 6.0) * (kv_[0] + 2.0 * kv_[1] + 2.0 * kv_[2] + kv_[3]);
    system::normalize_quaternions<SceneT>(q_new_);
    if (opt_.project) {
      rep.status = system::project(scene, data, q_new_, v_new_, opt_.solver, rep.constraint_violation, opt_.projection);
      if (rep.status != Status::ok) return rep;
    }
    if (!q_new_.allFinite() || !v_new_.allFinite()) {
      rep.status = Status::non_finite;
      return rep;
    }
    state.q = q_new_;
    state.v = v_new_;
    state.t += h;
    return rep;
  }

 private:
  Status rates(const SceneT& scene, system::SceneData<SceneT>& data, const Eigen::VectorXd& q,
               const Eigen::VectorXd& v, Eigen::VectorXd& q_dot, Eigen::VectorXd& v_dot) noexcept {
    if (const Status s = system::evaluate(scene, data, q, v); s != Status::ok) return s;
    if (const Status s = solvers::solve(scene, data, opt_.solver); s != Status::ok) return s;
    system::position_rate<SceneT>(q, v, q_dot);
    v_dot = data.v_dot;
    return Status::ok;
  }

  Options opt_;
  Eigen::VectorXd kq_[4], kv_[4], q_stage_, v_stage_, q_new_, v_new_;
};

}  // namespace flexcond::integrators
