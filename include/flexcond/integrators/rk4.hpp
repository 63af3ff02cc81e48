#pragma once
// Classical fixed-step RK4 on (q, v) with the chosen acceleration solver, quaternion
// normalisation, optional Baumgarte stabilisation and constraint projection after the step.
// A step beyond the stability limit (stability_limit.hpp: the damped free-reference eigenvalues)
// is refused with step_unstable before anything is computed. Allocation-free and noexcept per step; on any
// failure the caller's state is left exactly as it was.
#include "flexcond/integrators/common.hpp"
#include "flexcond/integrators/stability_limit.hpp"

namespace flexcond::integrators {

template <class SceneT, class Solver = DefaultSolver<SceneT>>
class RK4 {
 public:
  using State = system::State<SceneT>;
  using Scalar = typename SceneT::Scalar;
  using Report = BasicStepReport<Scalar>;
  using SolverType = Solver;
  struct Options {
    bool project = true;
    stabilization::BasicProjectionOptions<Scalar> projection{};
    stabilization::BasicBaumgarte<Scalar> baumgarte{};
    bool check_stability = true;  ///< refuse h > rk4_step_limit(scene) with step_unstable
    BasicAssemblyCheck<Scalar> assembly{};  ///< a state met first must satisfy its constraints
  };

  explicit RK4(const SceneT& scene, Options opt = {})
      : opt_(opt), h_limit_(static_cast<Scalar>(rk4_step_limit(scene))), solver_(scene) {}

  const Options& options() const noexcept { return opt_; }
  Solver& solver() noexcept { return solver_; }
  /// Largest step the stability check accepts (s).
  Scalar step_limit() const noexcept { return h_limit_; }

  /// Advances state by h. `data` is scratch for the step: afterwards it holds the last stage's
  /// or the projection's quantities, not those of the new state; call system::evaluate() before
  /// reading energies or accelerations of the new state.
  Report step(const SceneT& scene, system::SceneData<SceneT>& data, State& state, Scalar h) noexcept;

 private:
  using PositionVector = typename State::PositionVector;
  using VelocityVector = typename State::VelocityVector;

  Status rates(const SceneT& scene, system::SceneData<SceneT>& data, Scalar t, const PositionVector& q, const VelocityVector& v,
               PositionVector& q_dot, VelocityVector& v_dot) noexcept {
    if (const Status s = accelerations(scene, data, solver_, t, q, v, opt_.baumgarte, c_dot_, lagged_); s != Status::ok)
      return s;
    system::position_rate<SceneT>(q, v, q_dot);
    v_dot = data.v_dot;
    return Status::ok;
  }

  Options opt_;
  Scalar h_limit_;
  Solver solver_;
  LastState<SceneT> last_;
  stabilization::ProjectionWorkspace<SceneT> projection_;
  PositionVector kq_[4], q_stage_, q_new_;
  VelocityVector kv_[4], v_stage_, v_new_;
  VectorN<Scalar, SceneT::nc> c_dot_ = VectorN<Scalar, SceneT::nc>::Zero();
  LaggedLoadIteration<SceneT> lagged_;
};

// Out of the class body, so not inline: a unit that declares the class extern
// (FLEXCOND_EXTERN_INTEGRATORS, integrators/instantiate.hpp) compiles none of the step.
template <class SceneT, class Solver>
auto RK4<SceneT, Solver>::step(const SceneT& scene, system::SceneData<SceneT>& data, State& state, Scalar h) noexcept
    -> Report {
  Report rep;
  if (!valid_step_size(h)) {
    rep.status = Status::invalid_step;
    return rep;
  }
  if (opt_.check_stability && h > h_limit_) {
    rep.status = Status::step_unstable;
    return rep;
  }
  if (!passes_assembly_check(scene, data, state, last_, opt_.assembly, c_dot_, rep)) return rep;
  const Scalar c[4] = {Scalar(0), Scalar(0.5), Scalar(0.5), Scalar(1)};
  for (int s = 0; s < 4; ++s) {
    q_stage_ = state.q;
    v_stage_ = state.v;
    if (s > 0) {
      q_stage_.noalias() += (c[s] * h) * kq_[s - 1];
      v_stage_.noalias() += (c[s] * h) * kv_[s - 1];
      system::normalize_quaternions<SceneT>(q_stage_);
    }
    rep.evaluations++;
    rep.factorizations++;
    if ((rep.status = rates(scene, data, state.t + c[s] * h, q_stage_, v_stage_, kq_[s], kv_[s])) != Status::ok) return rep;
  }
  q_new_ = state.q;
  v_new_ = state.v;
  q_new_.noalias() += (h / Scalar(6)) * (kq_[0] + Scalar(2) * kq_[1] + Scalar(2) * kq_[2] + kq_[3]);
  v_new_.noalias() += (h / Scalar(6)) * (kv_[0] + Scalar(2) * kv_[1] + Scalar(2) * kv_[2] + kv_[3]);
  system::normalize_quaternions<SceneT>(q_new_);
  if ((rep.status = finish_step(scene, data, solver_, projection_, q_new_, v_new_, opt_.project, opt_.projection, rep)) !=
      Status::ok)
    return rep;
  state.q = q_new_;
  state.v = v_new_;
  state.t += h;
  last_.keep(state);
  return rep;
}

}  // namespace flexcond::integrators
