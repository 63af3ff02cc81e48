#pragma once
// What every integrator shares: the per-step report, one acceleration evaluation (evaluate,
// optional Baumgarte stabilisation, solve) at a given (q, v), and the end of a fixed step.
#include <limits>

#include "flexcond/solvers/condensed_structured.hpp"
#include "flexcond/stabilization/baumgarte.hpp"
#include "flexcond/stabilization/projection.hpp"
#include "flexcond/system/joint_factors.hpp"

namespace flexcond::integrators {

/// In the scene's scalar S (the integrators' step() returns BasicStepReport<SceneT::Scalar>);
/// StepReport is the double one.
template <class S>
struct BasicStepReport {
  Status status = Status::ok;
  /// max |c(q)| after the projection; NaN when the step did not project (not measured).
  S constraint_violation = std::numeric_limits<S>::quiet_NaN();
  int iterations = 0;      ///< Newton iterations of an implicit step (0 for explicit methods)
  S correction = S(0);     ///< last Newton correction in units of its tolerance (<= 1: converged)
  int evaluations = 0;     ///< full evaluations (masses, forces, joints) in the step
  int factorizations = 0;  ///< solver factorisations in the step
  int kinematic_evaluations = 0;  ///< evaluations of the kinematics alone (projection checks)
  int substeps = 1;       ///< substeps the step was taken in (generalized-alpha halving on non-convergence)
};
using StepReport = BasicStepReport<double>;

/// The default solver of every integrator: the condensed structured solve (seed Eq. 1-2).
template <class SceneT>
using DefaultSolver = solvers::CondensedStructured<SceneT>;

/// Loads an effect takes from the last solve (effects/effect.hpp, reads_last_solve) made those
/// of the solve they enter. The evaluation computes them from the previous (v_dot, lambda), x_0;
/// the solve gives x_1. The force is linear in x, f = f_0 + F x, so x = A^-1 (b + F x) is
/// reached by x_{k+1} = x_k + A^-1 F (x_k - x_{k-1}): one substitution with the solve's own
/// factorisation per iteration, no evaluation. It converges when the spectral radius of A^-1 F is
/// below 1 (the loads act on the accelerations more weakly than the inertia does; for stiffening
/// loads on small deformations it is far below); the stop test uses the contraction rate it
/// measures, so a slow contraction stops as soon as the remaining change is below the tolerance.
/// An empty class for scenes without such effects.
template <class SceneT, bool = SceneT::reads_last_solve>
class LaggedLoadIteration {
 public:
  void remember(const system::SceneData<SceneT>&) noexcept {}
  template <class Solver>
  Status converge(const SceneT&, system::SceneData<SceneT>&, Solver&) noexcept {
    return Status::ok;
  }
};

template <class SceneT>
class LaggedLoadIteration<SceneT, true> {
 public:
  using Scalar = typename SceneT::Scalar;
  /// Iterations before a stage gives up with not_converged (the loads would not settle).
  static constexpr int max_iterations = 30;
  /// Relative change of v_dot and lambda (to their largest entry), with the changes still to
  /// come, at which the loads count as the solution's: 1e-13 in double, 100 epsilons in float.
  static constexpr Scalar tolerance = tolerance_for<Scalar>(1e-13, 100.0);

  /// The (v_dot, lambda) the next evaluation's loads are taken from.
  void remember(const system::SceneData<SceneT>& data) noexcept {
    v_dot_ = data.v_dot;
    lambda_ = data.lambda;
  }
  /// After the solve: iterate data.v_dot, data.lambda to the loads' fixed point. not_converged
  /// when the changes stop shrinking or 30 iterations do not reach the tolerance.
  template <class Solver>
  Status converge(const SceneT& scene, system::SceneData<SceneT>& data, Solver& solver) noexcept {
    dv_dot_ = data.v_dot - v_dot_;
    dlambda_ = data.lambda - lambda_;
    Scalar previous = Scalar(0);
    for (int k = 0; k < max_iterations; ++k) {
      df_.setZero();
      static_for<SceneT::num_effects>([&](auto ec) {
        const auto& e = system::hana::at_c<decltype(ec)::value>(scene.effects);
        if constexpr (effects::reads_last_solve<std::decay_t<decltype(e)>>())
          e.add_lagged_force_change(scene, data, dv_dot_, dlambda_, df_);
      });
      if (df_.isZero(Scalar(0))) return Status::ok;  // nothing read from the solve (loads switched off)
      if (const Status s = solver.substitute(scene, df_, zero_rows_, dv_dot_, dlambda_); s != Status::ok) return s;
      data.v_dot += dv_dot_;
      data.lambda += dlambda_;
      if (!all_finite(data.v_dot) || !all_finite(data.lambda)) return Status::non_finite;
      // Change relative to the solution; with the measured rate theta, the changes still to
      // come sum to theta / (1 - theta) of this one.
      const Scalar change = std::max(relative(dv_dot_, data.v_dot), relative(dlambda_, data.lambda));
      if (change <= tolerance) return Status::ok;
      if (k > 0) {
        const Scalar theta = change / previous;
        if (theta < Scalar(1)) {
          if (theta / (Scalar(1) - theta) * change <= tolerance) return Status::ok;
        } else if (k >= 3) {
          return Status::not_converged;  // not contracting (after a transient); also a NaN rate
        }
      }
      previous = change;
    }
    return Status::not_converged;
  }

 private:
  /// max |change| / max |value| (0 for an empty or a zero change).
  template <class V>
  static Scalar relative(const V& change, const V& value) noexcept {
    if constexpr (V::SizeAtCompileTime == 0) {
      return Scalar(0);
    } else {
      const Scalar c = change.cwiseAbs().maxCoeff();
      return c > Scalar(0) ? c / value.cwiseAbs().maxCoeff() : Scalar(0);
    }
  }

  VectorN<Scalar, SceneT::nv> v_dot_ = VectorN<Scalar, SceneT::nv>::Zero(), dv_dot_ = VectorN<Scalar, SceneT::nv>::Zero(),
                              df_ = VectorN<Scalar, SceneT::nv>::Zero();
  VectorN<Scalar, SceneT::nc> lambda_ = VectorN<Scalar, SceneT::nc>::Zero(),
                              dlambda_ = VectorN<Scalar, SceneT::nc>::Zero(),
                              zero_rows_ = VectorN<Scalar, SceneT::nc>::Zero();
};

/// data.v_dot and data.lambda at (t, q, v); c_dot_scratch has nc entries (used by Baumgarte only).
/// Loads read from the last solve are iterated to the solve's own (LaggedLoadIteration).
template <class SceneT, class Solver>
Status accelerations(const SceneT& scene, system::SceneData<SceneT>& data, Solver& solver, typename SceneT::Scalar t,
                     const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
                     const stabilization::BasicBaumgarte<typename SceneT::Scalar>& baumgarte,
                     Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot_scratch, LaggedLoadIteration<SceneT>& lagged) noexcept {
  data.time = t;
  lagged.remember(data);
  if (const Status s = system::evaluate(scene, data, q, v); s != Status::ok) return s;
  stabilization::apply_baumgarte(data, v, baumgarte, c_dot_scratch);
  if (const Status s = solver.solve(scene, data); s != Status::ok) return s;
  return lagged.converge(scene, data, solver);
}

/// End of a fixed step: optional projection of (q_new, v_new), then the finite check. On ok the
/// caller commits q_new, v_new to its state; otherwise it returns the status untouched.
template <class SceneT, class Solver>
Status finish_step(const SceneT& scene, system::SceneData<SceneT>& data, Solver& solver,
                   stabilization::ProjectionWorkspace<SceneT>& ws, Eigen::Ref<VectorX<typename SceneT::Scalar>> q_new,
                   Eigen::Ref<VectorX<typename SceneT::Scalar>> v_new, bool project,
                   const stabilization::BasicProjectionOptions<typename SceneT::Scalar>& projection,
                   BasicStepReport<typename SceneT::Scalar>& rep,
                   stabilization::ProjectionMasses masses = stabilization::ProjectionMasses::fresh) noexcept {
  if (project) {
    const Status s =
        stabilization::project(scene, data, solver, ws, q_new, v_new, rep.constraint_violation, projection, masses);
    rep.evaluations += ws.evaluations;
    rep.kinematic_evaluations += ws.kinematic_evaluations;
    rep.factorizations += ws.factorizations;
    if (s != Status::ok) return s;
  }
  if (!all_finite(q_new) || !all_finite(v_new)) return Status::non_finite;
  return Status::ok;
}

/// How far from its constraints a state may be when an integrator meets it first: the user's
/// initial state, or a state changed between steps. Beyond either bound the step returns
/// Status::not_assembled (the report's constraint_violation says by how much) and leaves the
/// state as it is, instead of pulling it onto the constraints silently; system::assemble() makes
/// such a state consistent. A state the integrator left itself is not checked again.
template <class S>
struct BasicAssemblyCheck {
  bool enabled = true;
  S position = tolerance_for<S>(1e-6, 100.0);  ///< max |c(q, t)| (m, rad)
  S velocity = tolerance_for<S>(1e-6, 100.0);  ///< max |c_dot| = |Phi_q v + c_t| (m/s, rad/s)
};

/// The state an integrator left after its last successful step.
template <class SceneT>
class LastState {
 public:
  bool holds(const system::State<SceneT>& s) const noexcept { return valid_ && s.t == t_ && same_values(s.q, q_) && same_values(s.v, v_); }
  /// Whether a state is kept (what holds() compares with).
  bool valid() const noexcept { return valid_; }
  void keep(const system::State<SceneT>& s) noexcept {
    t_ = s.t;
    q_ = s.q;
    v_ = s.v;
    valid_ = true;
  }
  void forget() noexcept { valid_ = false; }

 private:
  bool valid_ = false;
  typename SceneT::Scalar t_ = 0;
  typename system::State<SceneT>::PositionVector q_;
  typename system::State<SceneT>::VelocityVector v_;
};

/// The checks of a state met for the first time: every rotation a unit quaternion (to 1e-9, 100
/// float epsilons in float; Status::not_unit_quaternion), then the assembly check
/// (BasicAssemblyCheck): one kinematic evaluation at (t, q, v), every joint's Ja = Ca [Phi; Psi]
/// (system/joint_factors.hpp; Status::inconsistent_joint), then c and c_dot. violation: max |c| found (m, rad), or max |c_dot| (m/s, rad/s) when
/// the positions pass; the integrators report it only with not_assembled.
template <class SceneT>
Status check_assembled(const SceneT& scene, system::SceneData<SceneT>& data, const system::State<SceneT>& state,
                       const BasicAssemblyCheck<typename SceneT::Scalar>& check,
                       Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot_scratch, typename SceneT::Scalar& violation,
                       int& kinematic_evaluations) noexcept {
  using S = typename SceneT::Scalar;
  // Unit rotations first: a scaled quaternion scales every rotation matrix built from it.
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const S n = state.q.template segment<4>(SceneT::q_offset(b) + 3).norm();
    if (!(std::abs(n - S(1)) <= tolerance_for<S>(1e-9, 100.0))) {
      violation = std::abs(n - S(1));
      return Status::not_unit_quaternion;
    }
  }
  if constexpr (SceneT::nc == 0) {
    return Status::ok;
  } else {
    if (!check.enabled) return Status::ok;
    data.time = state.t;
    ++kinematic_evaluations;
    if (const Status s = system::evaluate_kinematics(scene, data, state.q, state.v); s != Status::ok) return s;
    if (system::first_inconsistent_joint(scene, data) >= 0) return Status::inconsistent_joint;
    violation = data.value.cwiseAbs().maxCoeff();
    if (!(violation <= check.position)) return Status::not_assembled;
    system::constraint_rate(data, state.v, c_dot_scratch);
    violation = c_dot_scratch.cwiseAbs().maxCoeff();
    if (!(violation <= check.velocity)) return Status::not_assembled;
    return Status::ok;
  }
}

/// The explicit integrators' start of a step: a state they did not leave themselves is checked
/// (check_assembled); on failure the report gets the status and the violation.
template <class SceneT, class ReportT>
bool passes_assembly_check(const SceneT& scene, system::SceneData<SceneT>& data, const system::State<SceneT>& state,
                           const LastState<SceneT>& last, const BasicAssemblyCheck<typename SceneT::Scalar>& check,
                           Eigen::Ref<VectorX<typename SceneT::Scalar>> c_dot_scratch, ReportT& rep) noexcept {
  if (last.holds(state)) return true;
  typename SceneT::Scalar violation = 0;
  rep.status = check_assembled(scene, data, state, check, c_dot_scratch, violation, rep.kinematic_evaluations);
  if (rep.status == Status::ok) return true;
  rep.constraint_violation = violation;
  return false;
}

/// A step size an integrator can take: positive and finite (NaN fails both).
template <class Scalar>
constexpr bool valid_step_size(Scalar h) noexcept {
  return h > Scalar(0) && h < std::numeric_limits<Scalar>::infinity();
}

/// The checks every fixed step starts with: a positive finite h and a finite state.
template <class StateT>
Status check_step_input(const StateT& state, typename StateT::Scalar h) noexcept {
  if (!valid_step_size(h)) return Status::invalid_step;
  if (!all_finite(state.q) || !all_finite(state.v)) return Status::non_finite;
  return Status::ok;
}

}  // namespace flexcond::integrators
