#pragma once
// Adaptive embedded Runge-Kutta, Dormand-Prince 5(4), on (q, v) with the chosen acceleration
// solver. The local error of the 4th-order solution is estimated per component against
// atol + rtol |y|; a rejected step is retried with a smaller h. Quaternions are renormalised at
// every stage; projection after an accepted step is optional (off by default, since it is not
// part of the error-controlled solution). Allocation-free and noexcept per step; on failure the
// caller's state is untouched.
#include <algorithm>
#include <cmath>

#include "flexcond/integrators/common.hpp"

namespace flexcond::integrators {

template <class SceneT, class Solver = DefaultSolver<SceneT>>
class DormandPrince45 {
 public:
  using State = system::State<SceneT>;
  using Scalar = typename SceneT::Scalar;
  using SolverType = Solver;
  struct Options {
    /// 1e-8 and 1e-10 in double; float resolves neither (eps 1.2e-7), so there the error
    /// tolerances are at least 100 float epsilons (1.2e-5), below which the estimate is rounding.
    Scalar rtol = tolerance_for<Scalar>(1e-8, 100.0), atol = tolerance_for<Scalar>(1e-10, 100.0);
    Scalar h_min = Scalar(1e-12);   ///< below this the step reports step_too_small
    Scalar h_max = Scalar(1e-2);
    int max_rejections = 30;
    bool project = false;
    stabilization::BasicProjectionOptions<Scalar> projection{};
    stabilization::BasicBaumgarte<Scalar> baumgarte{};
    BasicAssemblyCheck<Scalar> assembly{};  ///< a state met first must satisfy its constraints
  };
  struct Report {
    Status status = Status::ok;
    Scalar h_used = Scalar(0);       ///< accepted step
    Scalar h_next = Scalar(0);       ///< suggested next step
    int rejected = 0;
    Scalar error_norm = Scalar(0);   ///< scaled RMS error of the accepted step (<= 1)
    Scalar constraint_violation = Scalar(0);
    int kinematic_evaluations = 0;  ///< the assembly check of a state met first
  };

  explicit DormandPrince45(const SceneT& scene, Options opt = {}) : opt_(opt), solver_(scene) {}
  Solver& solver() noexcept { return solver_; }

  /// One accepted step starting with the trial step h (use the previous report's h_next).
  Report step(const SceneT& scene, system::SceneData<SceneT>& data, State& state, Scalar h) noexcept;

 private:
  // Dormand-Prince coefficients (Hairer, Norsett & Wanner, Table II.5.2), in double and rounded
  // once to Scalar where they are used.
  static constexpr double c_[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr double a_[7][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  // b (5th order, = last row of a) minus b* (4th order).
  static constexpr double e_[7] = {71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525,
                                   -1.0 / 40};

  Status attempt(const SceneT& scene, system::SceneData<SceneT>& data, const State& state, Scalar h,
                 Scalar& err) noexcept {
    for (int s = 0; s < 7; ++s) {
      q_stage_ = state.q;
      v_stage_ = state.v;
      for (int j = 0; j < s; ++j) {
        if (a_[s][j] == 0.0) continue;
        q_stage_.noalias() += (h * Scalar(a_[s][j])) * kq_[j];
        v_stage_.noalias() += (h * Scalar(a_[s][j])) * kv_[j];
      }
      if (s > 0) system::normalize_quaternions<SceneT>(q_stage_);
      if (s == 6) {  // the 7th stage is evaluated at the 5th-order solution
        q_new_ = q_stage_;
        v_new_ = v_stage_;
      }
      if (const Status st = accelerations(scene, data, solver_, state.t + Scalar(c_[s]) * h, q_stage_, v_stage_, opt_.baumgarte,
                                          c_dot_, lagged_);
          st != Status::ok)
        return st;
      system::position_rate<SceneT>(q_stage_, v_stage_, kq_[s]);
      kv_[s] = data.v_dot;
    }
    eq_.setZero();
    ev_.setZero();
    for (int s = 0; s < 7; ++s) {
      eq_.noalias() += (h * Scalar(e_[s])) * kq_[s];
      ev_.noalias() += (h * Scalar(e_[s])) * kv_[s];
    }
    Scalar sum = Scalar(0);
    for (Eigen::Index i = 0; i < eq_.size(); ++i) {
      const Scalar sc = opt_.atol + opt_.rtol * std::max(std::abs(state.q[i]), std::abs(q_new_[i]));
      sum += (eq_[i] / sc) * (eq_[i] / sc);
    }
    for (Eigen::Index i = 0; i < ev_.size(); ++i) {
      const Scalar sc = opt_.atol + opt_.rtol * std::max(std::abs(state.v[i]), std::abs(v_new_[i]));
      sum += (ev_[i] / sc) * (ev_[i] / sc);
    }
    err = std::sqrt(sum / static_cast<Scalar>(eq_.size() + ev_.size()));
    if (!std::isfinite(err) || !all_finite(q_new_) || !all_finite(v_new_)) return Status::non_finite;
    return Status::ok;
  }

  Options opt_;
  Solver solver_;
  stabilization::ProjectionWorkspace<SceneT> projection_;
  typename State::PositionVector kq_[7], q_stage_, q_new_, eq_;
  typename State::VelocityVector kv_[7], v_stage_, v_new_, ev_;
  VectorN<Scalar, SceneT::nc> c_dot_ = VectorN<Scalar, SceneT::nc>::Zero();
  LastState<SceneT> last_;
  LaggedLoadIteration<SceneT> lagged_;
};

// Out of the class body, so not inline: a unit that declares the class extern
// (FLEXCOND_EXTERN_INTEGRATORS, integrators/instantiate.hpp) compiles none of the step.
template <class SceneT, class Solver>
auto DormandPrince45<SceneT, Solver>::step(const SceneT& scene, system::SceneData<SceneT>& data, State& state,
                                           Scalar h) noexcept -> Report {
  Report rep;
  if (!all_finite(state.q) || !all_finite(state.v)) {  // no step size can fix the input
    rep.status = Status::non_finite;
    return rep;
  }
  if (!valid_step_size(h)) {
    rep.status = Status::invalid_step;
    return rep;
  }
  if (!passes_assembly_check(scene, data, state, last_, opt_.assembly, c_dot_, rep)) return rep;
  h = std::min(h, opt_.h_max);
  for (;;) {
    if (!(h >= opt_.h_min) || !valid_step_size(h)) {
      rep.status = Status::step_too_small;
      return rep;
    }
    const Status s = attempt(scene, data, state, h, rep.error_norm);
    const bool ok = s == Status::ok && rep.error_norm <= Scalar(1);
    // Standard controller: safety 0.9, growth limited to [0.2, 5]; non-finite trial -> shrink.
    const Scalar factor = (s == Status::ok && rep.error_norm > Scalar(0))
                              ? std::clamp(Scalar(0.9) * std::pow(rep.error_norm, Scalar(-0.2)), Scalar(0.2), Scalar(5))
                              : (s == Status::ok ? Scalar(5) : Scalar(0.2));
    if (ok) {
      if (opt_.project) {
        rep.status = stabilization::project(scene, data, solver_, projection_, q_new_, v_new_, rep.constraint_violation,
                                            opt_.projection);
        if (rep.status != Status::ok) return rep;
      }
      state.q = q_new_;
      state.v = v_new_;
      state.t += h;
      last_.keep(state);
      rep.h_used = h;
      rep.h_next = std::min(h * factor, opt_.h_max);
      return rep;
    }
    if (s == Status::singular_matrix) {  // a smaller step will not fix a singular system
      rep.status = s;
      return rep;
    }
    if (++rep.rejected > opt_.max_rejections) {
      rep.status = s == Status::ok ? Status::not_converged : s;
      return rep;
    }
    h *= factor;
  }
}

}  // namespace flexcond::integrators
