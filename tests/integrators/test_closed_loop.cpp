// A user's closed loop as a hard case (scenes/closed_loop_arm.hpp): a PD torque on a flexible arm's
// shoulder, sampled every 1 ms frame and held over it, at three gains up to a loop near the arm's
// first modes. Generalized-alpha at one step per frame must run without substeps, at a few Newton
// iterations, within a stated distance of an RK4 reference at 50 us under the same held inputs
// (each loop closed on its own state). Without Options::follow_input_jumps the same loop at the
// highest gain needs substeps and leaves the reference: the carried accelerations of the old input
// enter a_{n+1} with weight alpha_f, a delay of about alpha_f h on a loop that has no margin for it.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <numeric>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/closed_loop_arm.hpp"
#include "support/check_untouched.hpp"

using namespace flexcond;
using scenes::ClosedLoopArm;

namespace {
constexpr double kFrame = 1e-3;
constexpr int kFrames = 2000;  // 2 s: the reference's lowest point and back

scenes::ArmController controller(const ClosedLoopArm& scene, double kp, double kd) {
  scenes::ArmController c;
  c.kp = kp;
  c.kd = kd;
  c.frame = kFrame;
  c.hold = scenes::arm_hold(scene);
  return c;
}

scenes::ArmRun rk4_reference(const ClosedLoopArm& scene, const scenes::ArmController& c) {
  integrators::RK4<ClosedLoopArm> rk4(scene);
  return scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    for (int k = 0; k < 20; ++k)
      if (const Status st = rk4.step(scene, data, s, kFrame / 20).status; st != Status::ok) return st;
    it = sub = 0;
    return Status::ok;
  });
}

/// Generalized-alpha (rho_inf 0.8, the default) in `n` steps a frame.
scenes::ArmRun genalpha(const ClosedLoopArm& scene, const scenes::ArmController& c, bool follow_input_jumps, int n = 1) {
  integrators::GeneralizedAlpha<ClosedLoopArm>::Options o;
  o.follow_input_jumps = follow_input_jumps;
  integrators::GeneralizedAlpha<ClosedLoopArm> ga(scene, o);
  return scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    it = sub = 0;
    for (int k = 0; k < n; ++k) {
      const integrators::StepReport rep = ga.step(scene, data, s, kFrame / n);
      if (rep.status != Status::ok) return rep.status;
      it += rep.iterations;
      sub = std::max(sub, rep.substeps);
    }
    return Status::ok;
  });
}

/// The sampled loop over one frame as a map of its state: the arm's state and the controller's
/// filtered rate at the frame's start to those at its end (the torque computed, held, RK4 at 50 us).
struct LoopState {
  system::State<ClosedLoopArm> s;
  double rate_filtered = 0.0;
};
LoopState loop_frame(const ClosedLoopArm& scene, scenes::ArmController c, LoopState x) {
  system::SceneData<ClosedLoopArm> data(scene);
  integrators::RK4<ClosedLoopArm>::Options o;
  o.assembly.enabled = false;  // a perturbed state is off its joints by eps; the projection takes it back
  integrators::RK4<ClosedLoopArm> rk4(scene, o);
  c.rate_filtered = x.rate_filtered;
  data.input_of<effects::JointActuator<0>>()[0] = c.torque(scene, x.s);
  for (int k = 0; k < 20; ++k) REQUIRE(rk4.step(scene, data, x.s, kFrame / 20).status == Status::ok);
  x.rate_filtered = c.rate_filtered;
  return x;
}

/// b - a in tangent coordinates: per body [r; rotation vector of A_a^T A_b; a], then v, then the
/// filtered rate (2 nv + 1 entries).
Eigen::VectorXd loop_difference(const LoopState& a, const LoopState& b) {
  constexpr int nv = ClosedLoopArm::nv;
  Eigen::VectorXd d(2 * nv + 1);
  for (int k = 0; k < ClosedLoopArm::num_bodies; ++k) {
    const int oq = ClosedLoopArm::q_offset(k), ov = ClosedLoopArm::v_offset(k), nm = ClosedLoopArm::nm[k];
    d.segment<3>(ov) = b.s.q.segment<3>(oq) - a.s.q.segment<3>(oq);
    const Eigen::AngleAxisd turn(a.s.rotation(k).conjugate() * b.s.rotation(k));
    d.segment<3>(ov + 3) = turn.angle() * turn.axis();
    d.segment(ov + 6, nm) = b.s.q.segment(oq + 7, nm) - a.s.q.segment(oq + 7, nm);
  }
  d.segment<nv>(nv) = b.s.v - a.s.v;
  d[2 * nv] = b.rate_filtered - a.rate_filtered;
  return d;
}

/// x moved by dx in tangent coordinates (the layout of loop_difference).
LoopState moved(LoopState x, const Eigen::VectorXd& dx) {
  constexpr int nv = ClosedLoopArm::nv;
  Eigen::VectorXd dq = dx.head(nv);
  system::retract<ClosedLoopArm>(x.s.q, dq);
  x.s.v += dx.segment(nv, nv);
  x.rate_filtered += dx[2 * nv];
  return x;
}

/// The Jacobian of the frame map at x0, by central differences in tangent coordinates.
/// Perturbations off the joints are projected back by RK4's projection (eigenvalues near 0); the
/// link's twist on its spherical joint and the cube's turn about the wrist are free (eigenvalue 1,
/// twice: angle and rate).
Eigen::MatrixXd frame_map_jacobian(const ClosedLoopArm& scene, const scenes::ArmController& c, const LoopState& x0) {
  constexpr int n = 2 * ClosedLoopArm::nv + 1;
  const double eps = 1e-6;  // the moduli agree to 1e-5 with eps = 1e-5 and 1e-7
  Eigen::MatrixXd J(n, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd e = eps * Eigen::VectorXd::Unit(n, i);
    J.col(i) = loop_difference(loop_frame(scene, c, moved(x0, -e)), loop_frame(scene, c, moved(x0, e))) / (2 * eps);
  }
  return J;
}

/// The largest eigenvalue modulus of J, and the largest among the eigenvalues farther than 1e-6
/// from 1 (the free twist and turn left out).
struct Moduli {
  double largest = 0.0, off_one = 0.0;
};
Moduli moduli(const Eigen::MatrixXd& J) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
  Moduli m;
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    m.largest = std::max(m.largest, std::abs(ev[i]));
    if (std::abs(ev[i] - 1.0) > 1e-6) m.off_one = std::max(m.off_one, std::abs(ev[i]));
  }
  return m;
}

/// The loop's equilibrium for a held reference (c.amplitude = 0: the arm level, the link and the
/// cube hanging, every body sagging under gravity): the fixed point of the frame map, by Newton on
/// F(x) - x with the Jacobian above. The free twist and turn make J - I singular; the corrections
/// are the least-squares ones of minimum norm, singular values below 1e-8 taken as zero (the
/// free directions' come out near 1e-11, the smallest of the others near 2e-5).
LoopState equilibrium(const ClosedLoopArm& scene, const scenes::ArmController& c, double& residual) {
  LoopState x{scenes::closed_loop_arm_start(scene), 0.0};
  for (int it = 0;; ++it) {
    const Eigen::VectorXd r = loop_difference(x, loop_frame(scene, c, x));
    residual = r.norm();  // of the state returned
    if (residual < 1e-11 || it == 10) break;
    Eigen::MatrixXd A = frame_map_jacobian(scene, c, x);
    A.diagonal().array() -= 1.0;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(1e-8 / svd.singularValues()[0]);
    x = moved(x, svd.solve(-r));
  }
  return x;
}

double mean(const std::vector<int>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size()); }
}  // namespace

TEST_CASE("closed loop: a sampled PD loop on a flexible arm, generalized-alpha at 1 ms against RK4 at 50 us") {
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  struct Gain {
    double kp, kd, bound;  ///< bound: the payload's distance from the reference (m), see below
  };
  // The bounds: generalized-alpha's own error at 1 ms, measured 0.67, 0.63 and 1.62 mm for a
  // payload that moves 0.47, 0.33 and 0.25 m, with about 50 % margin. The reference's own error is
  // 1e-6 m (RK4 at 100 us against 50 us).
  for (const Gain g : {Gain{200, 6, 1e-3}, Gain{500, 15, 1e-3}, Gain{2000, 60, 2.5e-3}}) {
    CAPTURE(g.kp);
    const scenes::ArmController c = controller(scene, g.kp, g.kd);
    const scenes::ArmRun ref = rk4_reference(scene, c);
    REQUIRE(ref.status == Status::ok);
    const scenes::ArmRun run = genalpha(scene, c, true);
    REQUIRE(run.status == Status::ok);
    const double gap = scenes::worst_payload_gap(run, ref);
    const int most = *std::max_element(run.iterations.begin(), run.iterations.end());
    MESSAGE("kp " << g.kp << ": payload within " << gap << " m of the reference, Newton " << mean(run.iterations)
                  << " iterations a frame (at most " << most << "), arm rate at most " << run.max_body_rate[0]
                  << " rad/s (reference " << ref.max_body_rate[0] << ")");
    CHECK(gap <= g.bound);
    CHECK(std::all_of(run.substeps.begin(), run.substeps.end(), [](int n) { return n <= 1; }));
    CHECK(mean(run.iterations) <= 3.0);
    CHECK(most <= 10);
    // No motion the reference does not have: the arm's rate stays of the reference's order.
    CHECK(run.max_body_rate[0] <= 3.0 * ref.max_body_rate[0]);
  }
}

TEST_CASE("closed loop: without following the input jumps the stiff loop needs substeps and leaves the reference") {
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  const scenes::ArmController c = controller(scene, 2000, 60);
  const scenes::ArmRun ref = rk4_reference(scene, c);
  const scenes::ArmRun lagged = genalpha(scene, c, false);
  const long with_substeps = std::count_if(lagged.substeps.begin(), lagged.substeps.end(), [](int n) { return n > 1; });
  MESSAGE("without: " << with_substeps << " frames with substeps, payload " << scenes::worst_payload_gap(lagged, ref)
                      << " m off, arm rate up to " << lagged.max_body_rate[0] << " rad/s");
  // Measured: 839 of 2000 frames with substeps, 0.12 m off, arm rates of 165 rad/s against 1.9.
  CHECK((lagged.status != Status::ok || with_substeps > 100));
  CHECK((lagged.status != Status::ok || scenes::worst_payload_gap(lagged, ref) > 0.02));
}

TEST_CASE("closed loop: the gap to the reference is generalized-alpha's truncation error, amplified by the loop") {
  // Open loop (the feed-forward alone) the gap falls with the step as a second-order method's
  // (measured 1.7e-4, 1.0e-5 m at 1 and 0.5 ms); the kp 2000 loop, lightly damped, feeds the
  // error back and the gap falls more slowly (1.62e-3, 2.9e-4 m at 1 and 0.25 ms: 5.6 times),
  // reaching second order only below that (5.7e-5 m at 0.1 ms).
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  const scenes::ArmController open = controller(scene, 0.0, 0.0);
  const scenes::ArmRun open_ref = rk4_reference(scene, open);
  const double open_1 = scenes::worst_payload_gap(genalpha(scene, open, true, 1), open_ref);
  const double open_2 = scenes::worst_payload_gap(genalpha(scene, open, true, 2), open_ref);
  const scenes::ArmController stiff = controller(scene, 2000, 60);
  const scenes::ArmRun stiff_ref = rk4_reference(scene, stiff);
  const double stiff_1 = scenes::worst_payload_gap(genalpha(scene, stiff, true, 1), stiff_ref);
  const double stiff_4 = scenes::worst_payload_gap(genalpha(scene, stiff, true, 4), stiff_ref);
  MESSAGE("open loop: " << open_1 << " m at 1 ms, " << open_2 << " m at 0.5 ms; kp 2000: " << stiff_1 << " m at 1 ms, "
                        << stiff_4 << " m at 0.25 ms");
  CHECK(open_1 / open_2 >= 3.0);    // at least second order
  CHECK(stiff_1 / stiff_4 >= 4.0);  // at least first order, measured 5.6
}

TEST_CASE("closed loop: the real-time contract caps a step's work and keeps the state consistent") {
  // The kp 2000 loop with the cap at 2 Newton iterations (it needs 2.1 on average, up to 7), no
  // substeps. Every frame must end ok or iteration_limit, the state advanced, finite and on its
  // joints (the projection runs after a capped step as after any other), the work of every step
  // within the stated bound, and the payload still near the reference.
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  const scenes::ArmController c = controller(scene, 2000, 60);
  integrators::GeneralizedAlpha<ClosedLoopArm>::Options o;
  o.accept_iteration_limit = true;
  o.max_iterations = 2;
  o.max_halvings = 0;
  integrators::GeneralizedAlpha<ClosedLoopArm> ga(scene, o);
  int capped = 0, worst_evaluations = 0, worst_factorizations = 0;
  double worst_violation = 0.0, t_before = 0.0;
  bool advanced = true;
  const scenes::ArmRun run = scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    t_before = s.t;
    const integrators::StepReport rep = ga.step(scene, data, s, kFrame);
    it = rep.iterations;
    sub = rep.substeps;
    worst_evaluations = std::max(worst_evaluations, rep.evaluations);
    worst_factorizations = std::max(worst_factorizations, rep.factorizations);
    if (rep.status == Status::iteration_limit) {
      ++capped;
      worst_violation = std::max(worst_violation, rep.constraint_violation);
      advanced = advanced && s.t > t_before && s.q.allFinite() && s.v.allFinite();
      return Status::ok;
    }
    return rep.status;
  });
  const double gap = scenes::worst_payload_gap(run, rk4_reference(scene, c));
  MESSAGE("capped at 2 iterations: " << capped << " of " << run.iterations.size() << " frames at the cap, at most "
                                     << worst_evaluations << " evaluations and " << worst_factorizations
                                     << " factorisations a step, constraint violation after a capped step up to "
                                     << worst_violation << " m; payload within " << gap << " m of the reference");
  REQUIRE(run.status == Status::ok);
  CHECK(run.iterations.size() == static_cast<std::size_t>(kFrames));
  CHECK(capped > 0);
  CHECK(advanced);
  CHECK(worst_violation <= 1e-8);  // the projection's max_violation
  CHECK(std::all_of(run.iterations.begin(), run.iterations.end(), [](int n) { return n <= 2; }));
  CHECK(std::all_of(run.substeps.begin(), run.substeps.end(), [](int n) { return n <= 1; }));
  CHECK(worst_evaluations <= 2 + 1);  // max_iterations + 1 (a start or an input jump)
  CHECK(gap <= 2.5e-3);               // the uncapped run's bound
  // per_step Newton matrix: one factorisation in Newton, one for a start, the projection's (held
  // masses: one per position correction and one for the velocities, at most 4 + 1).
  CHECK(worst_factorizations <= 2 + 5);

  // A loop that converges anyway is not changed by the option, bit for bit.
  const scenes::ArmRun plain = genalpha(scene, c, true);
  integrators::GeneralizedAlpha<ClosedLoopArm>::Options capped_options;
  capped_options.accept_iteration_limit = true;
  integrators::GeneralizedAlpha<ClosedLoopArm> ga2(scene, capped_options);
  const scenes::ArmRun with_option = scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    const integrators::StepReport rep = ga2.step(scene, data, s, kFrame);
    it = rep.iterations;
    sub = rep.substeps;
    return rep.status;
  });
  REQUIRE(with_option.status == Status::ok);
  CHECK(scenes::worst_payload_gap(plain, with_option) == 0.0);
}

TEST_CASE("closed loop: the real-time scheme does the same work in every frame and stays near the reference") {
  // GeneralizedAlpha::real_time(2) on the kp 2000 loop: the inputs change every frame, so every
  // step moves the carried accelerations to them (follow_input_jumps: one evaluation and one
  // factorisation) and then does the scheme's fixed work: 2 + 1 full evaluations, 2 + 1
  // factorisations, 2 kinematic evaluations, in every frame after the first. The payload must stay
  // within the converged loop's bound of the RK4 reference (2.5e-3 m).
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  const scenes::ArmController c = controller(scene, 2000, 60);
  using GA = integrators::GeneralizedAlpha<ClosedLoopArm>;
  GA ga(scene, GA::real_time(2));
  int frame = 0, lo_ev = 1 << 20, hi_ev = 0, lo_fa = 1 << 20, hi_fa = 0, lo_kin = 1 << 20, hi_kin = 0;
  const scenes::ArmRun run = scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    const integrators::StepReport rep = ga.step(scene, data, s, kFrame);
    it = rep.iterations;
    sub = rep.substeps;
    if (frame++ > 0) {
      lo_ev = std::min(lo_ev, rep.evaluations), hi_ev = std::max(hi_ev, rep.evaluations);
      lo_fa = std::min(lo_fa, rep.factorizations), hi_fa = std::max(hi_fa, rep.factorizations);
      lo_kin = std::min(lo_kin, rep.kinematic_evaluations), hi_kin = std::max(hi_kin, rep.kinematic_evaluations);
    }
    return rep.status;
  });
  REQUIRE(run.status == Status::ok);
  const double gap = scenes::worst_payload_gap(run, rk4_reference(scene, c));
  const double to_converged = scenes::worst_payload_gap(run, genalpha(scene, c, true));
  MESSAGE("real_time(2): evaluations " << lo_ev << ".." << hi_ev << ", factorisations " << lo_fa << ".." << hi_fa
                                       << ", kinematic evaluations " << lo_kin << ".." << hi_kin << " a frame; payload within "
                                       << gap << " m of the reference, " << to_converged << " m of the converged loop");
  CHECK(run.iterations.size() == static_cast<std::size_t>(kFrames));
  CHECK(std::all_of(run.iterations.begin(), run.iterations.end(), [](int n) { return n == 2; }));
  CHECK(lo_ev == 3);  // 2 iterations + the input-jump solve, every frame
  CHECK(hi_ev == 3);
  CHECK(lo_fa == 3);  // Newton's, the input jump's, the projection's
  CHECK(hi_fa == 3);
  CHECK(lo_kin == 2);  // the projection's, before and after its correction
  CHECK(hi_kin == 2);
  CHECK(gap <= 2.5e-3);
  // Two iterations against Newton to its tolerance: measured 2.2e-6 m, the bound 50 times that and
  // still 16 times below the gap to the reference.
  CHECK(to_converged <= 1e-4);
  // One iteration (real_time(1)) is for smooth motion, not for this loop: measured, the one
  // projection correction leaves 8.1e-8 m in the first frame, above its 1e-8 m (two iterations:
  // 1.5e-10 m). The documented limit: the step fails (not_converged) and the state is left as it was.
  GA one(scene, GA::real_time(1));
  bool untouched = true;
  double violation = 0.0;  // of the failed step
  const scenes::ArmRun failed = scenes::run_closed_loop_arm(scene, c, kFrames, [&](auto& data, auto& s, int& it, int& sub) {
    const auto before = s;
    const integrators::StepReport rep = one.step(scene, data, s, kFrame);
    it = rep.iterations;
    sub = rep.substeps;
    if (rep.status != Status::ok) {
      untouched = untouched && test::untouched(before, s);
      violation = rep.constraint_violation;
    }
    return rep.status;
  });
  MESSAGE("real_time(1): " << to_string(failed.status) << " at frame " << failed.failed_frame
                           << ", the projection leaving " << violation << " m");
  CHECK(failed.status == Status::not_converged);
  CHECK(failed.failed_frame == 0);  // the first frame
  CHECK(untouched);
}

TEST_CASE("closed loop: the linearised sampled loop tells the unstable loop from the three stable gains") {
  // A loop that the 1 ms sampling and the filter's lag cannot carry grows in its own linearisation,
  // with no integrator but the reference: kp 3000, kd 250, tau 5 ms (RK4 at 50 us reaches body
  // rates of 720-1250 rad/s, docs/stability.md) against the three gains of the runs above.
  // Linearised at the equilibrium of a held reference (the level arm, every body sagging at rest),
  // where moduli above 1 mean growth. Measured there: 1 + 6e-11 for the three gains (the free twist
  // and turn, eigenvalue 1 to the differences' noise) and 1 - 1.3e-9 (kp 500: 1 - 1.3e-9, kp 2000:
  // 1 - 4.7e-10) away from them, the hanging link's swing, which nothing damps; 1.576 for the
  // unstable loop. Bounds: 1 + 1e-6 and 1 + 1e-8 (the noise of eps = 1e-6 central differences is
  // about 1e-10). At the runs' start, a transient (the reference moves at 0.94 rad/s, the links do
  // not sag yet), the stable gains show a real pair slightly above 1 (1.0046, 1.0044, 1.0032) that
  // a perturbed nonlinear run does not show growing: the map changes along the transient, so its
  // moduli there do not decide stability; the unstable loop shows 1.586 there too.
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  struct Loop {
    double kp, kd, filter;
    bool stable;
  };
  for (const Loop l : {Loop{200, 6, 0.02, true}, Loop{500, 15, 0.02, true}, Loop{2000, 60, 0.02, true},
                       Loop{3000, 250, 0.005, false}}) {
    scenes::ArmController c = controller(scene, l.kp, l.kd);
    c.filter = l.filter;
    const double at_start = moduli(frame_map_jacobian(scene, c, {scenes::closed_loop_arm_start(scene), 0.0})).largest;
    c.amplitude = 0.0;
    double residual = 0.0;
    const LoopState rest = equilibrium(scene, c, residual);
    const Moduli at_rest = moduli(frame_map_jacobian(scene, c, rest));
    const double rho = at_rest.largest, swing = at_rest.off_one;
    const double angle = system::revolute_motion<0>(scene, rest.s).angle;
    MESSAGE("kp " << l.kp << ", kd " << l.kd << ", filter " << l.filter << " s: spectral radius of the frame map "
                  << rho << " = 1 + " << rho - 1.0 << " at the equilibrium (shoulder " << angle << " rad, fixed-point residual " << residual
                  << "; largest away from the free directions " << swing << "), " << at_start << " at the runs' start");
    REQUIRE(residual < 1e-9);
    CHECK(rest.s.v.norm() < 1e-8);  // a state at rest, not a periodic orbit
    if (l.stable) {
      CHECK(rho <= 1.0 + 1e-6);
      CHECK(swing <= 1.0 + 1e-8);
    } else {
      CHECK(rho >= 1.2);
      CHECK(at_start >= 1.2);
    }
  }
}
