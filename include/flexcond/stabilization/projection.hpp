#pragma once
// Projection of positions and velocities onto the constraint manifold, with the scene's solver
// on Eq. 1 with zero forces (mass-weighted):
//   M delta + Phi_q^T mu = 0,  Phi_q delta = -c   =>   delta = -M^-1 Phi_q^T S^-1 c,
// Gauss-Newton on the positions, then one linear step on the velocities (c_dot = Phi_q v -> 0).
// Each correction needs c(q) and Phi_q at the current iterate and a mass metric (or, substituted
// with a factorisation it already holds, c and c_dot alone: the fixed cost below). With
// ProjectionMasses::fresh the masses are re-evaluated at every iterate (full evaluations); with
// ProjectionMasses::held the mass blocks already in `data` (the caller's last full evaluation, at a
// state within its own tolerance of q) weight every correction and only the kinematics are
// evaluated. Phi_q is exact either way, so Gauss-Newton converges as fast; the metric differs by
// O(|q - q_eval|), which changes the projected state and the kinetic energy the velocity
// projection removes only to that order (measured: tests/system/test_redesign_guards.cpp).
// ProjectionMasses::held_once corrects the positions as held does, and then projects the
// velocities with the factorisation of the last position correction instead of one at the
// corrected state, when that correction was small (BasicProjectionOptions::reuse_step): its Phi_q
// is that of a state a drift correction away (1e-9 m in a step), so the velocity correction's
// direction changes to that order and the velocity residual is still evaluated exactly (measured:
// the vibrating chain's projection removes 0.0500149 J in 3 s against held's 0.0500139 J); a
// residual left above velocity_tolerance (a large velocity correction after large position
// corrections) is corrected again with a factorisation at q. One factorisation in a step that
// needs one position correction, against held's two.
// ProjectionMasses::iteration_matrix factors nothing: every correction substitutes with the
// solver's last factorisation, an implicit integrator's iteration matrix [W, Phi_f^T; Phi_f, 0]
// (W = M + K_e is symmetric positive definite, so it is a valid metric), Phi_f the Jacobian of
// the state it was factored at. c(q) and Phi_q v are evaluated exactly at every iterate, so the
// projection converges to the manifold; with Phi_f != Phi_q the iteration is a simplified
// Gauss-Newton, contracting by about |Phi_q - Phi_f| per correction, which is small when the
// factorisation's state is within a step's Newton correction of q (generalized-alpha's).
#include <algorithm>
#include <limits>
#include <type_traits>

#include "flexcond/core/status.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::stabilization {

/// In the scene's scalar S; ProjectionOptions is the double one. The double defaults (1e-12 and
/// 1e-8) lie far below what float resolves: positions of a ten-metre chain round at 2^-20 ~ 1e-6 m
/// there, so c(q) cannot get below that (measured: max |c| = 9.5e-7 m after the float ten-link
/// pendulum's projections, tests/system/test_float_scene.cpp). The defaults are therefore at
/// least 32 and 1000 float epsilons (3.8e-6 and 1.2e-4) in float, and exactly 1e-12 and 1e-8 in
/// double.
template <class S>
struct BasicProjectionOptions {
  S tolerance = tolerance_for<S>(1e-12, 32.0);       ///< max |c| (m or rad-equivalent) to stop position iterations
  S max_violation = tolerance_for<S>(1e-8, 1000.0);  ///< above this after max_iterations the projection fails
  int max_iterations = 4;
  /// held_once: the largest entry of the last position correction (m, rad, modal amplitude) with
  /// which the velocity projection reuses that correction's factorisation; larger ones (the whip of
  /// a chain, 1e-5 and up) refactor at the corrected state, as held does.
  S reuse_step = tolerance_for<S>(1e-6, 32.0);
  /// held_once: the largest velocity residual |Phi_q v + c_t| (m/s, rad/s) a reused factorisation
  /// may leave; above it the velocities are corrected again with a factorisation at the projected q.
  /// 1e-10 m/s moves the positions by 1e-13 m in a 1 ms step, below `tolerance`. Measured on the
  /// ten-link pendulum (2 s, 1 ms): the residuals after a reuse lie between 1e-12 and 1e-10 (2.38
  /// factorisations a step at 1e-10, 2.46 at 1e-11, 2.81 at 1e-12).
  S velocity_tolerance = tolerance_for<S>(1e-10, 1000.0);
  /// Fixed cost (a real-time step): exactly one position correction and one velocity correction,
  /// both with the one factorisation at q, and two kinematic evaluations, whatever the violation.
  /// Gauss-Newton converges quadratically: after a step's drift of about 1e-9 m one correction
  /// leaves at most 8.4e-12 m on the ten-link pendulum (tests/system/test_redesign_guards.cpp),
  /// and what it leaves is corrected in the next step. `violation` is then the one after the
  /// correction, and the projection fails (not_converged) only above max_violation. With
  /// ProjectionMasses::fresh the two evaluations are full ones; iteration_matrix substitutes with
  /// the caller's factorisation.
  bool fixed_cost = false;
};
using ProjectionOptions = BasicProjectionOptions<double>;

enum class ProjectionMasses { fresh, held, held_once, iteration_matrix };

/// Scratch of a projection: zero forces, the increment, the multipliers (all in v / c layout).
template <class SceneT>
struct ProjectionWorkspace {
  using Scalar = typename SceneT::Scalar;
  using VelocityVector = VectorN<Scalar, SceneT::nv>;
  using ConstraintVector = VectorN<Scalar, SceneT::nc>;
  VelocityVector zero_v = VelocityVector::Zero(), delta = VelocityVector::Zero();
  ConstraintVector rhs_c = ConstraintVector::Zero(), mu = ConstraintVector::Zero();
  int evaluations = 0, kinematic_evaluations = 0, factorizations = 0;  ///< of the last project() call
};

/// Projects q (positions, Gauss-Newton) then v (velocity, one linear step) in place, each with a
/// mass-weighted factorisation at the current iterate (iteration_matrix: the solver's last
/// factorisation, which the caller must not have replaced). Writes the remaining position violation
/// max|c| into `violation`. Afterwards data holds the kinematics of the projected (q, v) (but for
/// the Jacobian blocks of the fixed-cost correction in Newton's metric, below), and its
/// masses and forces too when `masses` is fresh (with held: those of the caller's evaluation);
/// with held masses data.gamma is the caller's evaluation's (the kinematic evaluations here form
/// c and Phi_q alone, system::JointDepth::jacobians). The fixed-cost correction in the caller's
/// factorisation reads no Jacobian: c alone before its position step (JointDepth::values), c and
/// c_dot = data.rate before its velocity step (JointDepth::values_and_rates), so afterwards the
/// built-in joints' Jacobian blocks in data are still the caller's evaluation's. A failed status
/// leaves data as the failing part left it, to be evaluated again.
template <class SceneT, class Solver>
Status project(const SceneT& scene, system::SceneData<SceneT>& data, Solver& solver, ProjectionWorkspace<SceneT>& ws,
               Eigen::Ref<VectorX<typename SceneT::Scalar>> q, Eigen::Ref<VectorX<typename SceneT::Scalar>> v,
               typename SceneT::Scalar& violation, const BasicProjectionOptions<typename SceneT::Scalar>& opt = {},
               ProjectionMasses masses = ProjectionMasses::fresh) noexcept {
  ws.evaluations = ws.kinematic_evaluations = ws.factorizations = 0;
  if constexpr (SceneT::nc == 0) {
    violation = 0;
    return Status::ok;
  } else {
    using S = typename SceneT::Scalar;
    const auto evaluate_at = [&]() noexcept {
      if (masses == ProjectionMasses::fresh) {
        ++ws.evaluations;
        return system::evaluate(scene, data, q, v);
      }
      ++ws.kinematic_evaluations;  // c and Phi_q: the corrections read no gamma
      return system::evaluate_kinematics<system::JointDepth::jacobians>(scene, data, q, v);
    };
    // c alone (or c and c_dot), where a correction substitutes with the caller's factorisation and
    // reads no Jacobian.
    const auto evaluate_values = [&](auto depth) noexcept {
      ++ws.kinematic_evaluations;
      return system::evaluate_kinematics<decltype(depth)::value>(scene, data, q, v);
    };
    using values_only = std::integral_constant<system::JointDepth, system::JointDepth::values>;
    using values_and_rates = std::integral_constant<system::JointDepth, system::JointDepth::values_and_rates>;
    S last_step = std::numeric_limits<S>::infinity();  // largest entry of the last position correction
    // One Gauss-Newton correction of q from the c(q) and Phi_q in data, factored there unless the
    // metric is the caller's factorisation.
    const auto correct_positions = [&]() noexcept {
      if (masses != ProjectionMasses::iteration_matrix) {
        ++ws.factorizations;
        if (const Status s = solver.factor(scene, data); s != Status::ok) return s;
      }
      ws.rhs_c = -data.value;
      if (const Status s = solver.substitute(scene, ws.zero_v, ws.rhs_c, ws.delta, ws.mu); s != Status::ok) return s;
      last_step = ws.delta.cwiseAbs().maxCoeff();
      system::retract<SceneT>(q, ws.delta);
      return Status::ok;
    };
    // One velocity correction from the residual c_dot in ws.rhs_c, refactored at q unless reused.
    const auto correct_velocities = [&](bool refactor) noexcept {
      if (refactor) {
        ++ws.factorizations;
        if (const Status s = solver.factor(scene, data); s != Status::ok) return s;
      }
      ws.rhs_c = -ws.rhs_c;
      if (const Status s = solver.substitute(scene, ws.zero_v, ws.rhs_c, ws.delta, ws.mu); s != Status::ok) return s;
      v += ws.delta;
      return Status::ok;
    };
    if (opt.fixed_cost) {
      const bool newton_metric = masses == ProjectionMasses::iteration_matrix;
      if (const Status s = newton_metric ? evaluate_values(values_only{}) : evaluate_at(); s != Status::ok) return s;
      if (const Status s = correct_positions(); s != Status::ok) return s;
      // c and c_dot at the corrected q: from its Phi_q, or without it where the velocity correction
      // substitutes with the caller's factorisation.
      if (const Status s = newton_metric ? evaluate_values(values_and_rates{}) : evaluate_at(); s != Status::ok) return s;
      violation = data.value.cwiseAbs().maxCoeff();
      if (!(violation <= opt.max_violation)) return Status::not_converged;
      if (newton_metric) ws.rhs_c = data.rate;
      else system::constraint_rate(data, v, ws.rhs_c);
      return correct_velocities(false);  // the same factorisation: Phi_q a drift correction away
    }
    for (int it = 0; it <= opt.max_iterations; ++it) {
      if (const Status s = evaluate_at(); s != Status::ok) return s;
      violation = data.value.cwiseAbs().maxCoeff();
      if (violation <= opt.tolerance) break;
      if (it == opt.max_iterations) {
        if (violation > opt.max_violation) return Status::not_converged;
        break;
      }
      if (const Status s = correct_positions(); s != Status::ok) return s;
    }
    const bool reuse = masses == ProjectionMasses::iteration_matrix ||
                       (masses == ProjectionMasses::held_once && last_step <= opt.reuse_step);
    system::constraint_rate(data, v, ws.rhs_c);
    if (const Status s = correct_velocities(!reuse); s != Status::ok) return s;
    if (masses == ProjectionMasses::held_once && reuse) {
      // The reused factorisation's Phi_q is a correction away from q: the velocity residual after
      // it is about |Phi_q(q) - Phi_q(q_last)| |delta v|. Where that is above the tolerance (a large
      // velocity correction after large position corrections), refactor here and correct again.
      system::constraint_rate(data, v, ws.rhs_c);
      if (!(ws.rhs_c.cwiseAbs().maxCoeff() <= opt.velocity_tolerance)) return correct_velocities(true);
    }
    return Status::ok;
  }
}

}  // namespace flexcond::stabilization
