#pragma once
// Classical fixed-step RK4 on (q, v) with the chosen acceleration solver, quaternion
// normalisation, optional Baumgarte stabilisation and constraint projection after the step.
// A step beyond the stability limit h omega_max <= 2.78 is refused with step_unstable before
// anything is computed (stability_limit.hpp). Allocation-free and noexcept per step; on any
// failure the caller's state is left exactly as it was.
#include "flexcond/integrators/common.hpp"
#include "flexcond/integrators/stability_limit.hpp"

namespace flexcond::integrators {

template <class SceneT>
class RK4 {
 public:
  struct Options {
    solvers::Solver solver = solvers::Solver::condensed_structured;
    bool project = true;
    system::ProjectionOptions projection{};
    system::Baumgarte baumgarte{};
    bool check_stability = true;  ///< refuse h > rk4_step_limit(scene) with step_unstable
  };

  explicit RK4(const SceneT& scene, Options opt = {}) : opt_(opt), h_limit_(rk4_step_limit(scene)) {
    for (Eigen::VectorXd* x : {&kq_[0], &kq_[1], &kq_[2], &kq_[3], &q_stage_, &q_new_}) x->setZero(SceneT::nq);
    for (Eigen::VectorXd* x : {&kv_[0], &kv_[1], &kv_[2], &kv_[3], &v_stage_, &v_new_}) x->setZero(SceneT::nv);
    c_dot_.setZero(SceneT::nc);
  }

  const Options& options() const noexcept { return opt_; }
  /// Largest step the stability check accepts (s).
  double step_limit() const noexcept { return h_limit_; }

  /// Advances state by h. `data` is scratch for the step: afterwards it holds the last stage's
  /// or the projection's quantities, not those of the new state; call system::evaluate() before
  /// reading energies or accelerations of the new state.
  StepReport step(const SceneT& scene, system::SceneData<SceneT>& data, system::State& state, double h) noexcept {
    StepReport rep;
    if (!(h > 0.0) || !std::isfinite(h)) {
      rep.status = Status::step_too_small;
      return rep;
    }
    if (opt_.check_stability && h > h_limit_) {
      rep.status = Status::step_unstable;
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
    if ((rep.status = finish_step(scene, data, q_new_, v_new_, opt_.project, opt_.solver, opt_.projection,
                                  rep.constraint_violation)) != Status::ok)
      return rep;
    state.q = q_new_;
    state.v = v_new_;
    state.t += h;
    return rep;
  }

 private:
  Status rates(const SceneT& scene, system::SceneData<SceneT>& data, const Eigen::VectorXd& q,
               const Eigen::VectorXd& v, Eigen::VectorXd& q_dot, Eigen::VectorXd& v_dot) noexcept {
    if (const Status s = accelerations(scene, data, q, v, opt_.solver, opt_.baumgarte, c_dot_); s != Status::ok)
      return s;
    system::position_rate<SceneT>(q, v, q_dot);
    v_dot = data.v_dot;
    return Status::ok;
  }

  Options opt_;
  double h_limit_;
  Eigen::VectorXd kq_[4], kv_[4], q_stage_, v_stage_, q_new_, v_new_, c_dot_;
};

}  // namespace flexcond::integrators
