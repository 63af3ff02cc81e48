#pragma once
// Implicit generalized-alpha (Chung & Hulbert 1993) in the form of Arnold & Bruls (2007), on
// the Lie group R^3 x SO(3) x R^NM of each body (Bruls, Cardona & Arnold 2012), for the stiff
// modal coordinates. With x_dd the true and a the pseudo accelerations:
//   q_{n+1} = q_n (+) h [v_n + h (1/2 - beta) a_n + h beta a_{n+1}]      ((+): system::retract)
//   v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) x_dd_{n+1} + alpha_f x_dd_n
// and x_dd_{n+1}, lambda_{n+1} solving the constrained equations of motion at (q_{n+1}, v_{n+1})
// with the constraint on acceleration level, Phi_q x_dd = gamma (index 1); the drift this leaves
// is removed by the projection after the step (or damped by Baumgarte). Undamped schemes are
// weakly unstable on index-3 equations, which is why c(q_{n+1}) = 0 is not imposed inside Newton.
// alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m,
// beta = (gamma + 1/2)^2 / 4: second order, spectral radius rho_inf at h omega -> infinity and
// no numerical damping at all for rho_inf = 1.
//
// Newton on (x_dd, lambda) with dq/dx_dd = 1/beta' = h^2 beta (1 - alpha_f)/(1 - alpha_m),
// dv/dx_dd = gamma'/beta' = h gamma (1 - alpha_f)/(1 - alpha_m), and the iteration matrix
//   W = [M + K_e, Phi_q^T; Phi_q, 0],  K_e = K_aa/beta' + D_aa gamma'/beta'
// (the stiff part, exact; the rigid-body terms are left out). Each iteration evaluates the
// residual r = [f - M x_k - Phi_q^T lambda_k; gamma - Phi_q x_k] and solves W d = r. K_e enters
// the solvers as an explicit modal shift: their modal block becomes I + K_e, still diagonal,
// so Eq. 1-2 hold with it. A body with a modal stiffness effect (geometric stiffening,
// effects/effect.hpp) gets the full block I + K_e + K_G/beta' instead (Options::
// stiffness_in_matrix), factored here as L L^T and condensed with L^-T in place of the diagonal
// scaling (solvers::ModalFactors). K_G is symmetric but not definite (compression softens):
// where the block is not positive definite, which takes a compressive stiffness beyond
// beta' + omega^2 (beta' = 4e6 1/s^2 at 1 ms, damping aside), that factorisation keeps the
// diagonal block. By default W is condensed and factored once per step, at the
// predictor, and every iteration only re-substitutes (a frozen iteration matrix: within a step
// q moves by O(h^2 beta |dx|), so W changes far less than the rigid-body terms it omits anyway);
// Options::newton_matrix = per_iteration refactors it every iteration (full Newton as far as W
// goes). Newton stops when the correction, or its estimated remainder theta/(1 - theta) |dx|
// with the measured rate theta, meets the tolerance.
// Projection after the step: mass-weighted, as RK4's (stabilization::project), with c(q) and
// Phi_q v of each iterate from kinematic evaluations. By default the masses are held from the last
// Newton evaluation and the projection matrix is factored once, with Phi_q at q_{n+1}
// (Options::projection_masses = held_once): that evaluation is at a state within the Newton
// tolerance of q_{n+1} (h^2 beta' |dx| away), so the metric is M(q_{n+1}) to that order and the
// two full evaluations of a fresh projection are saved; a position correction moves q by the
// drift of one step, so the velocities are projected with that correction's factorisation. Measured against the fresh
// projection (tests/system/test_redesign_guards.cpp): a vibrating chain loses 1 % more energy at
// rho_inf = 1 (0.0500 J against 0.0495 J in 3 s) and the same to 7e-5 at 0.8. The metric must be
// the masses: the Newton matrix's own (no factorisation at all) damps the vibration as much as
// rho_inf = 0.8 (0.106 J), and a variant that also freezes Phi_q at the predictor loses twice
// the energy and stalls in the whip of the horizontal release.
#include <algorithm>
#include <cmath>

#include "flexcond/core/setup_error.hpp"
#include "flexcond/effects/damping.hpp"
#include "flexcond/integrators/common.hpp"

namespace flexcond::integrators {

enum class NewtonMatrix { per_step, per_iteration };

/// rho_inf of GeneralizedAlpha::real_time(1): below the 0.75-0.78 where one Newton iteration with
/// the extrapolated predictor stops being stable on the ten-link pendulum (measured, see real_time).
inline constexpr double real_time_one_iteration_rho = 0.7;

template <class SceneT, class Solver = DefaultSolver<SceneT>>
class GeneralizedAlpha {
 public:
  using State = system::State<SceneT>;
  using Scalar = typename SceneT::Scalar;
  using Report = BasicStepReport<Scalar>;
  using SolverType = Solver;
  using VelocityVector = typename State::VelocityVector;
  using PositionVector = typename State::PositionVector;
  using ConstraintVector = VectorN<Scalar, SceneT::nc>;

  struct Options {
    Scalar rho_inf = Scalar(0.8);  ///< spectral radius at infinite frequency, [0, 1]; 1: no numerical damping
    /// Newton stops when every acceleration correction |dx_dd_i| <= atol + rtol |x_dd_i|. An
    /// acceleration error d moves the positions by h^2 beta' d and the velocities by h gamma' d
    /// (3e-11 m and 6e-8 m/s at 1 ms for d = 1e-4). Measured on the ten-link pendulum (2 s, 1 ms,
    /// docs/performance.md): the tip moves 4e-9 m against atol 1e-6 / rtol 1e-8, four orders below
    /// the step's own truncation error (3e-5 m), for 2.8 instead of 4.0 iterations per step.
    /// In float the relative tolerance is at least 100 float epsilons (1.2e-5): a solve there
    /// resolves the accelerations to a few epsilons times the condition, so 1e-6 would only
    /// count rounding noise as non-convergence. atol is unchanged (1e-4 is far above float noise).
    Scalar newton_rtol = tolerance_for<Scalar>(1e-6, 100.0), newton_atol = Scalar(1e-4);
    /// The noise floor of the corrections, relative to the largest acceleration: each bound above
    /// is widened by newton_noise max_i |x_dd_i|. A float evaluation and solve resolve the
    /// accelerations only to some hundred epsilons of the largest (the residual sums inertia
    /// forces of 1e5 N in the whip): measured on the ten-link pendulum, Newton stalls with
    /// corrections of 7e-5 to 3e-4 of max |x_dd| oscillating in sign, and failed after 0.3 s from
    /// the -30 deg release. 1000 float epsilons (1.2e-4) run it 10 s (tests/system/
    /// test_float_scene.cpp). 0 in double, whose noise is eight orders below its tolerances.
    Scalar newton_noise = sizeof(Scalar) < sizeof(double) ? Scalar(1000) * Eigen::NumTraits<Scalar>::epsilon() : Scalar(0);
    int max_iterations = 25;  ///< measured: 3 per step typical, more in the whip of the horizontal release
    /// When Newton does not converge in a step of h, the step is retried as 2, 4, ... 2^k
    /// substeps of h / 2^k, k <= max_halvings, from the same state (0: fail at once). The ten-link
    /// pendulum released horizontally needs them from t = 4.35 s at 1 ms: its last link whips at
    /// 35 rad/s and its modes are excited ten-fold (RK4 at 0.1 ms shows the same), and the step's
    /// predictor lies beyond the iteration's reach (docs/stability.md). Worst case
    /// per step: 1 + 2 + ... + 2^k attempts; StepReport::substeps says how many were used.
    int max_halvings = 4;
    /// The real-time contract: true finishes a step whose Newton iteration reaches max_iterations
    /// without meeting the tolerance with its last iterate (projected as every step) and returns
    /// Status::iteration_limit, the state advanced and consistent, instead of not_converged and
    /// substeps. With max_halvings = 0 a step's work is then bounded: at most max_iterations + 1
    /// full evaluations and 2 factorisations (newton_matrix = per_step; the one extra for a start
    /// or an input jump), plus the projection's (docs/stability.md).
    bool accept_iteration_limit = false;
    /// A step of fixed cost (0: off): exactly this many Newton iterations, no convergence test,
    /// no substeps (max_halvings is not used); the step returns ok with the last iterate, and
    /// StepReport::correction still says how far that last correction was from the tolerance. The
    /// projection after it can still fail (not_converged, the state untouched) when that iterate is
    /// too far off for it.
    /// real_time() combines it with the fixed-cost projection.
    int fixed_iterations = 0;
    NewtonMatrix newton_matrix = NewtonMatrix::per_step;
    /// Modal stiffness effects (geometric stiffening) in the iteration matrix: their K_G / beta'
    /// joins the modal block of their body. Off: the matrix has the diagonal K_e only, as for a
    /// body without them. Measured on the spin-up beam (tests/effects/test_spin_up.cpp).
    bool stiffness_in_matrix = true;
    /// Newton's starting guess for x_dd_{n+1}: linear extrapolation 2 x_dd_n - x_dd_{n-1} (the
    /// error drops from O(h x_dddot) to O(h^2 x_ddddot), saving about one iteration), or false:
    /// x_dd_n (constant acceleration). The first step after a (re)start always uses x_dd_n.
    bool extrapolate = true;
    /// The step holds the inputs (SceneData::inputs) over [t_n, t_n + h], so when they changed
    /// since the last step the force jumps at t_n. true: the carried accelerations are moved to
    /// the new inputs first (x_dd_n from a solve at t_n with them, and a_n, x_dd_{n-1} shifted by
    /// the same jump), one more evaluation and factorisation in such a step. false: the recurrence
    /// averages the old inputs' x_dd_n into a_{n+1} with weight alpha_f, an input delay of about
    /// alpha_f h that destabilises a stiff sampled loop (docs/stability.md, closed-loop arm:
    /// kp 2000 at 1 ms runs at 2.1 iterations with it, and without it needs substeps in 839 of
    /// 2000 frames and ends 0.12 m off).
    bool follow_input_jumps = true;
    bool project = true;  ///< position and velocity projection after the step
    /// held_once (default): the projection weights its corrections with the masses of the last
    /// Newton evaluation, evaluates only the kinematics and factors once, with Phi_q at the step's
    /// end state (two kinematic evaluations and one factorisation when the drift needs one
    /// correction); held: the same, refactored at every correction (two factorisations); fresh:
    /// full evaluations at every projected state, as RK4 (two more evaluations per step);
    /// iteration_matrix: no factorisation, the Newton matrix as the metric, which damps vibration
    /// like rho_inf = 0.8 (stabilization/projection.hpp, tests/system/test_redesign_guards.cpp).
    stabilization::ProjectionMasses projection_masses = stabilization::ProjectionMasses::held_once;
    stabilization::BasicProjectionOptions<Scalar> projection{};
    stabilization::BasicBaumgarte<Scalar> baumgarte{};
    BasicAssemblyCheck<Scalar> assembly{};  ///< a state met first must satisfy its constraints
  };

  /// The real-time scheme: `iterations` Newton iterations with the matrix factored once at the
  /// predictor, then one position and one velocity correction with one factorisation
  /// (BasicProjectionOptions::fixed_cost). One iteration (`real_time(1)`) also sets rho_inf to
  /// real_time_one_iteration_rho (0.7, not the default 0.8; below). Every step does the same work:
  /// `iterations` full evaluations, two factorisations (`iterations` + 1 with per_iteration, below)
  /// and two kinematic evaluations, plus one evaluation and one factorisation in the first step and
  /// in a step whose inputs changed (follow_input_jumps). A step whose projection cannot bring the
  /// joints below their bound fails (not_converged) and leaves the state as it was.
  /// Measured on the ten-link pendulum, 8 modes, 1 ms, horizontal release (tests/system/
  /// test_redesign_guards.cpp; step times from bench/step_ab.cpp, clang-14 -O3, docs/stability.md):
  /// two iterations give the converged step's tip error (5.86e-5 m against the RK4 reference over
  /// 2 s) in 38 us a step against the default's 46 us. Like the default without substeps, the scheme
  /// stops in the whip at t = 4.34 s: no fixed number of iterations carries that step at 1 ms (twelve,
  /// refactored at every iterate, stop there too), while with geometric stiffening on the links it
  /// runs past it (docs/stability.md).
  /// `matrix` = NewtonMatrix::per_iteration refactors the Newton matrix at every iterate
  /// (`iterations` + 1 factorisations a step; with one iteration it changes nothing): links
  /// vibrating at h omega = 0.64 need it, where the frozen matrix contracts at only 0.12, two or
  /// three iterations leave more than the one projection correction removes, and the step fails
  /// within 4 ms; refactored, two iterations stay within 9.3e-5 m of the converged run (same test
  /// file).
  /// One iteration is a linearly implicit step: one evaluation and one Newton solve, besides the
  /// projection's factorisation, kinematic evaluations and substitutions. It needs more numerical
  /// damping than two. On the horizontal release above it diverges at rho_inf 0.8 and 0.78
  /// (t = 1.447 s, 1.638 s, the correction growing by about 5 % a step over 70 steps first) and runs
  /// at 0.75, 0.72, 0.7 and 0.6; the likely reason is that what one iteration leaves enters the
  /// next extrapolated predictor up to three-fold. This range was measured on that scene only
  /// (bench/step_ab.cpp -DSTEP_AB_ITERATIONS=1 -DSTEP_AB_RHO=r checks it). At 0.7 the tip is
  /// 6.31e-5 m from the reference in 29 us a step. One iteration is for smooth motion: vibrating
  /// links need two refactored iterations, the stiff sampled loop of the closed-loop arm (kp 2000,
  /// tests/integrators/test_closed_loop.cpp) fails in its first frame where two iterations run it,
  /// the pendulum's PD loop of examples/hil_loop at frame 46, and a float scene stops at t = 1.605 s
  /// of the -30 deg release.
  /// iterations >= 1 (set-up code: an error otherwise).
  static Options real_time(int iterations = 2, NewtonMatrix matrix = NewtonMatrix::per_step) {
    if (iterations < 1) setup_error("flexcond: GeneralizedAlpha::real_time needs at least one Newton iteration");
    Options o;
    if (iterations == 1) o.rho_inf = Scalar(real_time_one_iteration_rho);
    o.fixed_iterations = iterations;
    o.newton_matrix = matrix;
    o.max_halvings = 0;
    o.projection.fixed_cost = true;
    return o;
  }

  explicit GeneralizedAlpha(const SceneT& scene, Options opt = {})
      : opt_(opt), solver_(scene) {
    if (!(opt.rho_inf >= Scalar(0) && opt.rho_inf <= Scalar(1)))
      setup_error("flexcond: generalized-alpha rho_inf must lie in [0, 1]");
    if (!(opt.newton_rtol >= Scalar(0)) || !(opt.newton_atol > Scalar(0)) || !(opt.newton_noise >= Scalar(0)) ||
        opt.max_iterations < 1)
      setup_error("flexcond: generalized-alpha needs newton_atol > 0, newton_rtol >= 0, newton_noise >= 0, max_iterations >= 1");
    if (opt.fixed_iterations < 0) setup_error("flexcond: generalized-alpha fixed_iterations must be >= 0");
    if (opt.max_halvings < 0 || opt.max_halvings > 10)
      setup_error("flexcond: generalized-alpha max_halvings must lie in [0, 10]");
    const Scalar r = opt.rho_inf;
    alpha_m_ = (Scalar(2) * r - Scalar(1)) / (r + Scalar(1));
    alpha_f_ = r / (r + Scalar(1));
    gamma_ = Scalar(0.5) + alpha_f_ - alpha_m_;
    beta_ = Scalar(0.25) * (gamma_ + Scalar(0.5)) * (gamma_ + Scalar(0.5));
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b) + 6;
      const auto& m = body::model_of(system::hana::at_c<b>(scene.bodies));
      stiff_.template segment<NM>(o) = m.omega2;
      damp_.template segment<NM>(o) = effects::total_modal_damping<b>(scene);  // model + damping effects
    });
  }

  const Options& options() const noexcept { return opt_; }
  Solver& solver() noexcept { return solver_; }
  Scalar alpha_m() const noexcept { return alpha_m_; }
  Scalar alpha_f() const noexcept { return alpha_f_; }
  Scalar gamma() const noexcept { return gamma_; }
  Scalar beta() const noexcept { return beta_; }
  /// How a step of size h moves the end positions and velocities with the Newton unknown x_dd_{n+1}:
  /// a_{n+1} = c_a x_dd_{n+1} + (alpha_f x_dd_n - alpha_m a_n) / (1 - alpha_m), c_a = (1 - alpha_f) /
  /// (1 - alpha_m), so dq/dx = h^2 beta c_a (1/beta') and dv/dx = h gamma c_a (gamma'/beta').
  struct Sensitivities {
    Scalar dq_dx, dv_dx;
  };
  Sensitivities sensitivities(Scalar h) const noexcept {
    const Scalar c_a = (Scalar(1) - alpha_f_) / (Scalar(1) - alpha_m_);
    return {h * h * beta_ * c_a, h * gamma_ * c_a};
  }
  /// The modal shift K_e = (dq/dx) omega^2 + (dv/dx) d that a step of size h adds to the iteration
  /// matrix's modal diagonal (v layout, zero on the reference coordinates; d includes the scene's
  /// damping effects): what a measuring tool passes to the solver to factor the step's own matrix.
  VelocityVector modal_shift(Scalar h) const noexcept {
    const Sensitivities d = sensitivities(h);
    return d.dq_dx * stiff_ + d.dv_dx * damp_;
  }

  /// Forget the accelerations carried between steps; the next step restarts from a solve at
  /// its state. Done automatically when the state passed in is not the one this object left.
  void reset() noexcept { last_.forget(); }

  /// Advances state by h (in substeps if Newton needs them, Options::max_halvings). `data` is
  /// scratch, as for RK4::step(). On failure state is untouched.
  Report step(const SceneT& scene, system::SceneData<SceneT>& data, State& state, Scalar h) noexcept;

 private:
  /// One step of h without substeps; step() has checked state and h (substeps start from a state
  /// a successful attempt produced, with h / 2^k > 0). same_state: last_ holds state (step()
  /// compares once; a substep's start is last_'s whenever last_ is valid).
  Report attempt(const SceneT& scene, system::SceneData<SceneT>& data, State& state, Scalar h, bool same_state) noexcept {
    Report rep;
    if (!same_state) {  // consistent start: x_dd_0 from the equations, a_0 = x_dd_0
      last_.forget();  // x_dd_, acc_ belong to no committed state until this step succeeds
      ++rep.evaluations;
      ++rep.factorizations;
      if ((rep.status = accelerations(scene, data, solver_, state.t, state.q, state.v, opt_.baumgarte, c_dot_, lagged_)) != Status::ok)
        return rep;
      x_dd_ = data.v_dot;
      acc_ = x_dd_;
      lambda_last_ = data.lambda;
      x_dd_prev_ = x_dd_;
      lambda_prev_ = lambda_last_;
    } else if constexpr (SceneT::num_inputs > 0) {
      if (opt_.follow_input_jumps && data.inputs != inputs_last_) {  // the force jumps at t_n
        ++rep.evaluations;
        ++rep.factorizations;
        if ((rep.status = accelerations(scene, data, solver_, state.t, state.q, state.v, opt_.baumgarte, c_dot_, lagged_)) != Status::ok)
          return rep;
        dx_ = data.v_dot - x_dd_;
        dlambda_ = data.lambda - lambda_last_;
        x_dd_ += dx_;
        acc_ += dx_;
        x_dd_prev_ += dx_;
        lambda_last_ += dlambda_;
        lambda_prev_ += dlambda_;
      }
    }
    const Sensitivities sens = sensitivities(h);
    const Scalar dq_dx = sens.dq_dx, dv_dx = sens.dv_dx;
    incr_ = h * state.v;
    incr_.noalias() += (h * h * (Scalar(0.5) - beta_) - h * h * beta_ * alpha_m_ / (Scalar(1) - alpha_m_)) * acc_;
    incr_.noalias() += (h * h * beta_ * alpha_f_ / (Scalar(1) - alpha_m_)) * x_dd_;
    v_base_ = state.v;
    v_base_.noalias() += (h * (Scalar(1) - gamma_) - h * gamma_ * alpha_m_ / (Scalar(1) - alpha_m_)) * acc_;
    v_base_.noalias() += (h * gamma_ * alpha_f_ / (Scalar(1) - alpha_m_)) * x_dd_;
    k_e_ = modal_shift(h);

    x_k_ = x_dd_;
    lambda_k_ = lambda_last_;
    if (opt_.extrapolate) {  // x_dd_prev_ == x_dd_ right after a start: constant acceleration
      x_k_ += x_dd_ - x_dd_prev_;
      lambda_k_ += lambda_last_ - lambda_prev_;
    }
    bool converged = false;
    Scalar previous = Scalar(0);
    const bool fixed = opt_.fixed_iterations > 0;
    const int iterations = fixed ? opt_.fixed_iterations : opt_.max_iterations;
    for (int it = 1; it <= iterations && (fixed || !converged); ++it) {
      rep.iterations = it;
      position_and_velocity(state, dq_dx, dv_dx);
      ++rep.evaluations;
      data.time = state.t + h;
      // The iterate is the latest solution: effects that read the last solve (lagged loads,
      // effects/geometric_stiffening.hpp) see it, as they see each stage's solve in RK4.
      data.v_dot = x_k_;
      data.lambda = lambda_k_;
      if ((rep.status = system::evaluate(scene, data, q_new_, v_new_)) != Status::ok) return rep;
      stabilization::apply_baumgarte(data, v_new_, opt_.baumgarte, c_dot_);
      bool fresh_diagonal = false;  // W factored at this evaluation, with the diagonal modal shift alone
      if (it == 1 || opt_.newton_matrix == NewtonMatrix::per_iteration) {
        ++rep.factorizations;
        const solvers::ModalFactors<SceneT>* full = modal_blocks(scene, data, dq_dx);
        if ((rep.status = solver_.factor(scene, data, &k_e_, full)) != Status::ok) return rep;
        fresh_diagonal = full == nullptr;
      }
      if (fresh_diagonal) {  // the iterate from W^-1 (f + K_e x_k, gamma - E lambda_k), then its correction
        system::iteration_rhs(scene, data, k_e_, x_k_, lambda_k_, r_v_, r_c_);
      } else {
        system::dynamic_residual(data, x_k_, lambda_k_, r_v_, r_c_);
      }
      if ((rep.status = solver_.substitute(scene, r_v_, r_c_, dx_, dlambda_)) != Status::ok) return rep;
      if (fresh_diagonal) {  // the iterate, as its correction
        dx_ -= x_k_;
        dlambda_ -= lambda_k_;
      }
      x_k_ += dx_;
      lambda_k_ += dlambda_;
      rep.correction = Scalar(0);
      // Only float pays for the floor: newton_noise is 0 in double (Options).
      const Scalar floor = opt_.newton_noise > Scalar(0) ? opt_.newton_noise * x_k_.cwiseAbs().maxCoeff() : Scalar(0);
      for (Eigen::Index i = 0; i < x_k_.size(); ++i)
        rep.correction = std::max(rep.correction,
                                  std::abs(dx_[i]) / (opt_.newton_atol + opt_.newton_rtol * std::abs(x_k_[i]) + floor));
      const Scalar theta = it > 1 ? rep.correction / previous : Scalar(1);
      converged = rep.correction <= Scalar(1) ||
                  (theta < Scalar(0.5) && theta / (Scalar(1) - theta) * rep.correction <= Scalar(1));
      previous = rep.correction;
    }
    const bool finite = all_finite(x_k_) && all_finite(lambda_k_);
    if (fixed) converged = finite;  // the scheme's step, whatever the remainder
    if (!converged && !(opt_.accept_iteration_limit && finite)) {
      rep.status = finite ? Status::not_converged : Status::non_finite;
      return rep;
    }
    position_and_velocity(state, dq_dx, dv_dx);
    // data holds the last Newton evaluation: the masses a held projection weights with.
    if ((rep.status = finish_step(scene, data, solver_, projection_, q_new_, v_new_, opt_.project, opt_.projection, rep,
                                  opt_.projection_masses)) != Status::ok)  // non_finite too
      return rep;
    // Commit: pseudo-acceleration recurrence, then the state.
    acc_ = (alpha_f_ * x_dd_ - alpha_m_ * acc_ + (Scalar(1) - alpha_f_) * x_k_) / (Scalar(1) - alpha_m_);
    x_dd_prev_ = x_dd_;
    lambda_prev_ = lambda_last_;
    x_dd_ = x_k_;
    lambda_last_ = lambda_k_;
    inputs_last_ = data.inputs;
    state.q = q_new_;
    state.v = v_new_;
    state.t += h;
    last_.keep(state);
    if (!converged) rep.status = Status::iteration_limit;
    return rep;
  }


 public:
  /// True accelerations x_dd at the end of the last step (valid after a successful step).
  const VelocityVector& accelerations_at_end() const noexcept { return x_dd_; }
  /// Multipliers at the end of the last step.
  const ConstraintVector& multipliers_at_end() const noexcept { return lambda_last_; }

 private:
  // What a step carries to the next; substeps that fail part-way are undone with these.
  struct Carried {
    LastState<SceneT> last;
    VelocityVector x_dd = VelocityVector::Zero(), acc = VelocityVector::Zero(), x_dd_prev = VelocityVector::Zero();
    ConstraintVector lambda = ConstraintVector::Zero(), lambda_prev = ConstraintVector::Zero();
  };
  void save_carried() noexcept {
    saved_ = {last_, x_dd_, acc_, x_dd_prev_, lambda_last_, lambda_prev_};
  }
  void restore_carried() noexcept {
    last_ = saved_.last;
    x_dd_ = saved_.x_dd;
    acc_ = saved_.acc;
    x_dd_prev_ = saved_.x_dd_prev;
    lambda_last_ = saved_.lambda;
    lambda_prev_ = saved_.lambda_prev;
  }

  /// Entries before body b's in storage kept for the bodies with a modal stiffness effect: its full
  /// modal block in modal_storage_ (nm^2 each, block), its inverse diagonal in
  /// modal_inverse_diagonal_ (nm each).
  static constexpr int stiffened_offset(int b, bool block) {
    int o = 0;
    for (int i = 0; i < b; ++i)
      if (SceneT::stiffened(i)) o += block ? SceneT::nm[i] * SceneT::nm[i] : SceneT::nm[i];
    return o;
  }
  static constexpr int modal_block_offset(int b) { return stiffened_offset(b, true); }
  static constexpr int modal_diagonal_offset(int b) { return stiffened_offset(b, false); }
  static constexpr int modal_storage_size = modal_block_offset(SceneT::num_bodies);

  /// The full modal blocks D = I + diag(K_e) + K_G dq_dx of the stiffened bodies at the state
  /// evaluated into data, factored as L L^T for the solver; null when there are none or they are
  /// off. A block that is not positive definite is left out (the body keeps its diagonal).
  const solvers::ModalFactors<SceneT>* modal_blocks(const SceneT& scene, const system::SceneData<SceneT>& data,
                                                   Scalar dq_dx) noexcept {
    if constexpr (modal_storage_size == 0) {
      return nullptr;
    } else {
      if (!opt_.stiffness_in_matrix) return nullptr;
      static_for<SceneT::num_bodies>([&](auto bc) {
        constexpr int b = decltype(bc)::value, NM = SceneT::nm[b];
        if constexpr (SceneT::stiffened(b) && NM > 0) {
          Eigen::Map<Eigen::Matrix<Scalar, NM, NM>> D(modal_storage_.data() + modal_block_offset(b));
          D.setZero();
          static_for<SceneT::num_effects>([&](auto ec) {
            const auto& e = system::hana::at_c<decltype(ec)::value>(scene.effects);
            if constexpr (effects::stiffened_body_of<std::decay_t<decltype(e)>>() == b) e.add_modal_stiffness(scene, data, D);
          });
          D *= dq_dx;
          D.diagonal().array() += Scalar(1) + k_e_.template segment<NM>(SceneT::v_offset(b) + 6).array();
          Scalar* inverse_diagonal = modal_inverse_diagonal_.data() + modal_diagonal_offset(b);
          if (solvers::detail::cholesky_in_place<NM>(D, nullptr, inverse_diagonal)) {
            D.template triangularView<Eigen::StrictlyUpper>().setZero();  // L alone, as ModalFactors describes it
            modal_.factor[b] = D.data();
            modal_.inverse_diagonal[b] = inverse_diagonal;
          } else {
            modal_.factor[b] = nullptr;
            modal_.inverse_diagonal[b] = nullptr;
          }
        }
      });
      return &modal_;
    }
  }

  void position_and_velocity(const State& state, Scalar dq_dx, Scalar dv_dx) noexcept {
    q_new_ = state.q;
    v_new_ = incr_;  // v_new_ as scratch for the tangent increment
    v_new_.noalias() += dq_dx * x_k_;
    system::retract<SceneT>(q_new_, v_new_);
    v_new_ = v_base_;
    v_new_.noalias() += dv_dx * x_k_;
  }

  Options opt_;
  Solver solver_;  ///< W = M + K_e in Newton, then M in the projection
  stabilization::ProjectionWorkspace<SceneT> projection_;
  Carried saved_;
  State trial_ = State{};
  Scalar alpha_m_ = Scalar(0), alpha_f_ = Scalar(0), gamma_ = Scalar(0), beta_ = Scalar(0);
  LastState<SceneT> last_;  ///< the state the last step left, which x_dd_, acc_ and lambda_last_ belong to
  PositionVector q_new_ = PositionVector::Zero();
  VelocityVector v_new_ = VelocityVector::Zero(), x_dd_ = VelocityVector::Zero(),
                 acc_ = VelocityVector::Zero(), x_k_ = VelocityVector::Zero(), dx_ = VelocityVector::Zero(),
                 incr_ = VelocityVector::Zero(), v_base_ = VelocityVector::Zero(), stiff_ = VelocityVector::Zero(),
                 damp_ = VelocityVector::Zero(), k_e_ = VelocityVector::Zero(), r_v_ = VelocityVector::Zero(),
                 x_dd_prev_ = VelocityVector::Zero();
  VectorN<Scalar, SceneT::num_inputs> inputs_last_ = VectorN<Scalar, SceneT::num_inputs>::Zero();  ///< the last step's
  ConstraintVector lambda_last_ = ConstraintVector::Zero(), lambda_k_ = ConstraintVector::Zero(),
                   dlambda_ = ConstraintVector::Zero(), r_c_ = ConstraintVector::Zero(),
                   c_dot_ = ConstraintVector::Zero(), lambda_prev_ = ConstraintVector::Zero();
  LaggedLoadIteration<SceneT> lagged_;  ///< the starting accelerations' loads (Newton settles the step's)
  VectorN<Scalar, modal_storage_size> modal_storage_ = VectorN<Scalar, modal_storage_size>::Zero();  ///< L of each full block
  VectorN<Scalar, modal_diagonal_offset(SceneT::num_bodies)> modal_inverse_diagonal_ =
      VectorN<Scalar, modal_diagonal_offset(SceneT::num_bodies)>::Zero();  ///< 1 / L(j, j) of each
  solvers::ModalFactors<SceneT> modal_{};
};

// Out of the class body, so not inline: a unit that declares the class extern
// (FLEXCOND_EXTERN_INTEGRATORS, integrators/instantiate.hpp) compiles none of the step.
template <class SceneT, class Solver>
auto GeneralizedAlpha<SceneT, Solver>::step(const SceneT& scene, system::SceneData<SceneT>& data, State& state,
                                            Scalar h) noexcept -> Report {
  Report rep;
  if ((rep.status = check_step_input(state, h)) != Status::ok) return rep;
  const bool continues = last_.holds(state);
  int checked = 0;
  Scalar violation = Scalar(0);
  if (!continues &&
      (rep.status = check_assembled(scene, data, state, opt_.assembly, c_dot_, violation, checked)) != Status::ok) {
    rep.kinematic_evaluations = checked;
    rep.constraint_violation = violation;
    return rep;
  }
  rep = attempt(scene, data, state, h, continues);
  rep.kinematic_evaluations += checked;
  // Newton failing to converge, or diverging to non-finite values from a finite state, is what
  // a smaller step can cure; a singular matrix is not.
  const auto retry = [](Status st) { return st == Status::not_converged || st == Status::non_finite; };
  if (!retry(rep.status) || opt_.max_halvings == 0 || opt_.fixed_iterations > 0) return rep;
  save_carried();
  for (int k = 1; k <= opt_.max_halvings; ++k) {
    const int n = 1 << k;
    trial_ = state;
    Status st = Status::ok;
    bool capped = false;  // a substep finished at its iteration cap (accept_iteration_limit)
    for (int i = 0; i < n && st == Status::ok; ++i) {
      // Restored, last_ holds trial_ (the step's start) where it is valid; after a substep, always.
      const Report sub = attempt(scene, data, trial_, h / Scalar(n), last_.valid());
      st = sub.status;
      if (st == Status::iteration_limit) {
        capped = true;
        st = Status::ok;
      }
      rep.iterations += sub.iterations;
      rep.evaluations += sub.evaluations;
      rep.factorizations += sub.factorizations;
      rep.kinematic_evaluations += sub.kinematic_evaluations;
      rep.correction = sub.correction;
      rep.constraint_violation = sub.constraint_violation;
    }
    if (st == Status::ok) {
      state = trial_;
      rep.status = capped ? Status::iteration_limit : Status::ok;
      rep.substeps = n;
      return rep;
    }
    restore_carried();
    rep.status = st;
    if (!retry(st)) break;
  }
  return rep;
}

}  // namespace flexcond::integrators
