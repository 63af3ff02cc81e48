// Guards for a redesign of the run-time headers: properties that must survive any reordering of
// the computation, each checked against something computed outside the code under change.
//  1. Momentum of a free-floating three-link flexible system: the library's system::momentum()
//     against Noether momenta from the kinetic energy alone, and both constant in time.
//  2. Generalized-alpha energy behaviour, signed: no gain at rho_inf = 1, and rho_inf = 0.8
//     losing at least as much as rho_inf = 1.
//  3. The three solvers give the same trajectory (not only the same accelerations at one state)
//     on a flexible closed loop, with RK4 and with generalized-alpha.
//  4. The ten-link pendulum's tip trajectory against numbers recorded before the redesign
//     (support/pendulum_tip_reference.hpp), and conventional against condensed structured.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/stabilization/projection.hpp"
#include "flexcond/system/energy.hpp"
#include "support/energy.hpp"
#include "support/pendulum_tip.hpp"
#include "support/pendulum_tip_reference.hpp"
#include "support/runs.hpp"
#include "support/placement.hpp"
#include "support/solver_list.hpp"
#include "support/check_untouched.hpp"
#include "support/state_of.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

Matrix3d rot(double angle, const Vector3d& axis) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

template <class StateT>
Matrix3d rotation_of(const StateT& s, int oq) {
  return Eigen::Quaterniond(s.q[oq + 3], s.q[oq + 4], s.q[oq + 5], s.q[oq + 6]).normalized().toRotationMatrix();
}

/// Makes an assembled-by-hand state consistent with the library's own mass-weighted projection
/// (positions by Gauss-Newton, then velocities), `passes` times. The one place these tests call
/// the projection directly.
template <class SceneT>
void make_consistent(const SceneT& scene, test::StateOf<SceneT>& s, int passes = 1) {
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  stabilization::ProjectionWorkspace<SceneT> ws;
  for (int pass = 0; pass < passes; ++pass) {
    double violation = 0.0;
    REQUIRE(stabilization::project(scene, data, solver, ws, s.q, s.v, violation) == Status::ok);
  }
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  REQUIRE(data.value.cwiseAbs().maxCoeff() < 1e-11);
}

// ---------------------------------------------------------------------------------------------
// 1. Momentum.
//
// Independent momenta (Noether). The kinetic energy T(q, v) = 1/2 v^T M(q) v is invariant under
// a rigid motion of the whole system, so the momentum conjugate to that motion is
//   P . e = dT/d eps (q, v + eps d_t(e)),   d_t(e) per body = [e; 0; 0],
//   L . e = dT/d eps (q, v + eps d_r(e)),   d_r(e) per body = [e x r; A^T e; 0],
// with d_r(e) the velocity of a rigid rotation with angular velocity e (global) about the
// global origin: every material point r + A x moves with e x (r + A x). T is quadratic in v, so
// the central difference (T(v + d) - T(v - d)) / 2 is exact up to rounding for any size of d.
// This uses only the kinetic energy (system::energy), not the way system::momentum() assembles
// its rows of M v, and not the dynamics: it holds at any state.
template <class SceneT>
Eigen::VectorXd rigid_motion(const test::StateOf<SceneT>& s, const Vector3d& e_t, const Vector3d& e_r) {
  Eigen::VectorXd d = Eigen::VectorXd::Zero(SceneT::nv);
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const int oq = SceneT::q_offset(b), ov = SceneT::v_offset(b);
    d.segment<3>(ov) = e_t + e_r.cross(Vector3d(s.q.template segment<3>(oq)));
    d.segment<3>(ov + 3) = rotation_of(s, oq).transpose() * e_r;
  }
  return d;
}

template <class SceneT>
void noether_momentum(const SceneT& scene, system::SceneData<SceneT>& data, const test::StateOf<SceneT>& s, Vector3d& P,
                      Vector3d& L) {
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  auto dT = [&](const Eigen::VectorXd& d) {
    const Eigen::VectorXd vp = s.v + d, vm = s.v - d;
    return 0.5 * (system::energy(scene, data, s.q, vp).kinetic - system::energy(scene, data, s.q, vm).kinetic);
  };
  for (int k = 0; k < 3; ++k) {
    P[k] = dT(rigid_motion<SceneT>(s, Vector3d::Unit(k), Vector3d::Zero()));
    L[k] = dT(rigid_motion<SceneT>(s, Vector3d::Zero(), Vector3d::Unit(k)));
  }
}

/// The textbook FFR linear momentum from the inertia invariants of the gravity model's first
/// moment: sum m r_dot + A (omega' x s(a) + M_ua a_dot), s(a) = first_moment + M_ua a. The sizes
/// of the two rotating terms, summed over the bodies, go to *rotation and *modal.
template <class SceneT>
Vector3d invariant_linear_momentum(const SceneT& scene, const test::StateOf<SceneT>& s, double* rotation, double* modal) {
  Vector3d P = Vector3d::Zero(), rot_sum = Vector3d::Zero(), modal_sum = Vector3d::Zero();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], oq = SceneT::q_offset(b), ov = SceneT::v_offset(b);
    const auto& m = body::model_of(hana::at_c<b>(scene.bodies));
    const Eigen::Matrix<double, NM, 1> a = s.q.template segment<NM>(oq + 7), ad = s.v.template segment<NM>(ov + 6);
    const Vector3d w = s.v.template segment<3>(ov + 3), sa = m.first_moment + m.M_ua * a;
    const Matrix3d A = rotation_of(s, oq);
    rot_sum += A * w.cross(sa);
    modal_sum += A * (m.M_ua * ad);
    P += m.mass * s.v.template segment<3>(ov) + A * (w.cross(sa) + m.M_ua * ad);
  });
  *rotation = rot_sum.norm();
  *modal = modal_sum.norm();
  return P;
}

}  // namespace

TEST_CASE("momentum: free-floating three-link flexible system (spherical + revolute), no gravity, 1 s") {
  // Two modes per link (the first bending pair, 103 rad/s clamped); the fastest coupled elastic
  // frequency of a free link is FlexibleBodyModel::max_frequency = 1049 rad/s (joints only lower
  // it). RK4 at h = 2e-5 has h omega = 0.021 there; the run is repeated at 4e-5 to show that
  // what drift there is, is the integrator's O(h^4) truncation and not the equations.
  // Projection off, so only the equations of motion act on the state.
  constexpr int NM = 2;
  const auto link = scenes::make_link<NM>({});
  const auto scene = system::make_scene(hana::make_tuple(link, link, link),
                                        hana::make_tuple(joints::Spherical<0, 1>{1, 0, {}}, joints::Revolute<1, 2>{1, 0, {}}),
                                        hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);

  // A bent, tumbling, vibrating configuration. Revolute<1, 2> turns about body 1's tip z axis,
  // so body 2 is body 1 turned about its own z. Then deform every link and give every body an
  // arbitrary velocity; the library's projection makes the state consistent (its velocity step
  // is mass-weighted, M dv = Phi_q^T mu, so it keeps the momenta of the arbitrary velocity:
  // joints do not resist a rigid motion of the whole system).
  auto s0 = system::initial_state(scene);
  const Matrix3d R[3] = {rot(0.3, Vector3d(1, 0, 0)), rot(0.8, Vector3d(0, 1, 1)), rot(0.8, Vector3d(0, 1, 1)) * rot(1.1, Vector3d::UnitZ())};
  const Vector3d origin[3] = {Vector3d(0.1, -0.2, 0.3), Vector3d(0.1, -0.2, 0.3) + R[0] * Vector3d::UnitX(),
                              Vector3d(0.1, -0.2, 0.3) + R[0] * Vector3d::UnitX() + R[1] * Vector3d::UnitX()};
  test::place_bodies<SceneT>(s0, R, origin);
  const double rdot[3][3] = {{0.3, -0.2, 0.1}, {-0.4, 0.5, 0.2}, {0.1, 0.3, -0.6}};
  const double omega[3][3] = {{0.5, 2.0, 7.0}, {-3.0, 1.0, 2.5}, {1.5, -2.0, 4.0}};
  for (int b = 0; b < 3; ++b) {
    const int oq = SceneT::q_offset(b), ov = SceneT::v_offset(b);
    s0.q[oq + 7] = 0.004 * (b + 1);
    s0.q[oq + 8] = -0.003;
    for (int k = 0; k < 3; ++k) {
      s0.v[ov + k] = rdot[b][k];
      s0.v[ov + 3 + k] = omega[b][k];
    }
    s0.v[ov + 6] = 0.3;
    s0.v[ov + 7] = -0.2 * b;
  }
  make_consistent(scene, s0, 3);  // from ~5 mm of violation: three passes of four iterations
  REQUIRE(system::evaluate(scene, data, s0.q, s0.v) == Status::ok);

  Vector3d P0, L0, Pn, Ln;
  system::momentum(scene, data, s0.v, P0, L0);
  noether_momentum(scene, data, s0, Pn, Ln);
  double rotation_term = 0.0, modal_term = 0.0;
  const Vector3d Pi = invariant_linear_momentum(scene, s0, &rotation_term, &modal_term);
  MESSAGE("t = 0: |P| = " << P0.norm() << " kg m/s, |L| = " << L0.norm() << " kg m^2/s; momentum() vs Noether: dP "
                          << (P0 - Pn).norm() << ", dL " << (L0 - Ln).norm() << "; invariant-formula P differs by "
                          << (Pi - Pn).norm() / Pn.norm() << " relative (its terms A omega x s " << rotation_term
                          << ", A M_ua a_dot " << modal_term << " kg m/s)");
  // Non-trivial momenta (three 3.1 kg links moving at ~1 m/s and spinning at several rad/s), so
  // a momentum() that returned zeros, or lost a term, cannot pass the comparison below.
  CHECK(P0.norm() > 1.0);
  CHECK(L0.norm() > 1.0);
  // The two computations differ only by rounding (measured ~3e-15 relative); 1e-12 is ~4500 eps.
  CHECK((P0 - Pn).norm() <= 1e-12 * Pn.norm());
  CHECK((L0 - Ln).norm() <= 1e-12 * Ln.norm());
  // The textbook first-moment formula is close to, but not exactly, the model's conjugate
  // momentum (measured 1.1e-5): the model's rotation of the deformation (Gamma_rj in
  // reduction/inertia_invariants.hpp) turns only the translational FE DOFs, while M_ua also
  // carries the consistent mass's coupling to the modal rotations. 1e-4 still catches a lost
  // or misrotated term: both rotating terms are far above 1e-4 |P| here (checked).
  CHECK((Pi - Pn).norm() <= 1e-4 * Pn.norm());
  CHECK(rotation_term > 1e-2 * Pn.norm());
  CHECK(modal_term > 1e-3 * Pn.norm());

  struct Drift {
    double P = 0.0, L = 0.0, noether = 0.0, energy = 0.0, a_max = 0.0, violation = 0.0;
  };
  auto run = [&](double h) {
    auto s = s0;
    typename integrators::RK4<SceneT>::Options opt;
    opt.project = false;
    integrators::RK4<SceneT> rk4(scene, opt);
    const double e0 = test::total_energy(scene, data, s);
    const int n = static_cast<int>(std::lround(1.0 / h)), every = n / 50;
    Drift d;
    for (int i = 1; i <= n; ++i) {
      REQUIRE(rk4.step(scene, data, s, h).status == Status::ok);
      for (int b = 0; b < 3; ++b)
        d.a_max = std::max(d.a_max, s.q.segment<NM>(SceneT::q_offset(b) + 7).cwiseAbs().maxCoeff());
      if (i % every == 0) {
        Vector3d P, L, Pq, Lq;
        REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
        system::momentum(scene, data, s.v, P, L);
        d.P = std::max(d.P, (P - P0).norm() / P0.norm());
        d.L = std::max(d.L, (L - L0).norm() / L0.norm());
        noether_momentum(scene, data, s, Pq, Lq);
        d.noether = std::max({d.noether, (P - Pq).norm() / P0.norm(), (L - Lq).norm() / L0.norm()});
        d.energy = std::max(d.energy, std::abs(test::total_energy(scene, data, s) - e0) / e0);
        d.violation = data.value.cwiseAbs().maxCoeff();
      }
    }
    return d;
  };
  const Drift fine = run(2e-5), coarse = run(4e-5);
  for (const auto& [h, d] : {std::pair{2e-5, fine}, std::pair{4e-5, coarse}})
    MESSAGE("1 s, RK4 h = " << h << ", no projection: max relative change of P " << d.P << ", L " << d.L
                            << ", energy " << d.energy << "; momentum() vs Noether along the run " << d.noether
                            << "; final violation " << d.violation << " m; max |a| " << d.a_max);
  CHECK(fine.a_max > 1e-3);  // the links do vibrate
  // Along the whole run the library's momenta are the Noether momenta of its own kinetic energy.
  CHECK(fine.noether <= 1e-12);
  // Measured 1.1e-9 (P) and 1.4e-9 (L) at 2e-5, 16x that at 4e-5, and 16x less at 1e-5
  // (6.9e-11, 8.8e-11): pure fourth-order truncation. 1e-8 leaves a factor 7 over it; a coupling
  // term missing from the equations changes L by O(1) relative within the first turn.
  CHECK(fine.P <= 1e-8);
  CHECK(fine.L <= 1e-8);
  CHECK(fine.energy <= 4e-8);  // measured 3.9e-9
  // Fourth order: halving h divides the drift by ~16; an error in the equations would not shrink.
  CHECK(coarse.P >= 8.0 * fine.P);
  CHECK(coarse.L >= 8.0 * fine.L);
}

// ---------------------------------------------------------------------------------------------
// 2. Generalized-alpha energy, signed.
namespace {

struct SignedEnergy {
  double max_gain = 0.0;    ///< max (E - E0) over the samples (J)
  double t_gain = 0.0;      ///< when (s)
  double max_loss = 0.0;    ///< max (E0 - E) (J)
  double end_error = 0.0;   ///< E - E0 at the end (J)
  double mean_error = 0.0;  ///< mean of E - E0 over the second half (J)
  double kin_max = 0.0;     ///< peak kinetic energy (J)
};

/// The 30 deg release with every link's second bending pair (modes 3-4 of 4, 644 rad/s, h omega =
/// 0.64 at 1 ms) set vibrating at +-0.3, made consistent by the library's projection.
template <class SceneT>
test::StateOf<SceneT> vibrating_start(const SceneT& scene) {
  test::StateOf<SceneT> s0 = scenes::chain_initial_state(scene, 1.0, -M_PI / 6);
  for (int b = 0; b < SceneT::num_bodies; ++b)
    for (int j = 2; j < SceneT::nm[b]; ++j) s0.v[SceneT::v_offset(b) + 6 + j] = (b + j) % 2 ? 0.3 : -0.3;
  make_consistent(scene, s0);
  return s0;
}

/// Generalized-alpha with the default options (projection on, with the masses held from the last
/// Newton evaluation unless `masses` says fresh) from s; E - E0 every 5 steps.
template <class SceneT>
SignedEnergy ga_energy(const SceneT& scene, test::StateOf<SceneT> s, double rho, double h, double t_end,
                       stabilization::ProjectionMasses masses = stabilization::ProjectionMasses::held) {
  system::SceneData<SceneT> data(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = rho;
  opt.projection_masses = masses;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  const test::EnergyDrift e = test::energy_drift(scene, s, std::lround(t_end / h), 5,
                                                 [&](test::StateOf<SceneT>& x) { return ga.step(scene, data, x, h); });
  SignedEnergy r;
  r.max_gain = e.max_gain;
  r.t_gain = e.t_gain;
  r.max_loss = e.max_loss;
  r.end_error = e.end_error;
  r.mean_error = e.mean_second;
  r.kin_max = e.kin_max;
  return r;
}

void report(const char* name, const SignedEnergy& r) {
  MESSAGE(std::string(name) << ": (E - E0) / peak T: max gain " << r.max_gain / r.kin_max << " (at t = " << r.t_gain
                            << " s), max loss " << r.max_loss / r.kin_max << ", mean over the second half "
                            << r.mean_error / r.kin_max << ", at the end " << r.end_error / r.kin_max << " (peak T "
                            << r.kin_max << " J; at the end E - E0 = " << r.end_error << " J)");
}

}  // namespace

TEST_CASE("projection: held_once reuses the position correction's factorisation only after a small correction") {
  // A moving ten-link chain pushed off its joints by a step's drift (1e-9) and by a whip's (1e-4):
  // the factorisations each metric takes, and the state it leaves on the constraints.
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using stabilization::ProjectionMasses;
  auto s0 = scenes::chain_initial_state(scene, 1.0, -M_PI / 6);
  for (int b = 0; b < SceneT::num_bodies; ++b) s0.v[SceneT::v_offset(b) + 5] = 0.5 * (b + 1);
  make_consistent(scene, s0, 2);
  struct Projected {
    int factorizations = 0, kinematic_evaluations = 0;
    double violation = 0.0, velocity_residual = 0.0;
  };
  // s0 pushed by `push` in every tangent direction (and its velocities by velocity_push times it),
  // projected with `masses`; the solver is factored first, at the pushed state, as the iteration
  // matrix iteration_matrix reuses.
  const auto projected = [&](ProjectionMasses masses, double push, double velocity_push) {
    test::StateOf<SceneT> s = s0;
    Eigen::VectorXd dq(SceneT::nv);
    for (int i = 0; i < SceneT::nv; ++i) dq[i] = push * std::sin(1.0 + 7.0 * i);
    system::retract<SceneT>(s.q, dq);
    s.v += velocity_push * dq;
    system::SceneData<SceneT> data(scene);
    solvers::CondensedStructured<SceneT> solver(scene);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    REQUIRE(solver.factor(scene, data) == Status::ok);
    stabilization::ProjectionWorkspace<SceneT> ws;
    Projected r;
    REQUIRE(stabilization::project(scene, data, solver, ws, s.q, s.v, r.violation, {}, masses) == Status::ok);
    Eigen::VectorXd rate(SceneT::nc);
    system::constraint_rate(data, s.v, rate);  // data: the kinematics at the projected q
    r.factorizations = ws.factorizations;
    r.kinematic_evaluations = ws.kinematic_evaluations;
    r.velocity_residual = rate.cwiseAbs().maxCoeff();
    MESSAGE("push " << push << ", metric " << static_cast<int>(masses) << ": " << r.factorizations << " factorisations, "
                    << r.kinematic_evaluations << " kinematic evaluations, violation " << r.violation
                    << " m, velocity residual " << r.velocity_residual << " m/s");
    return r;
  };
  struct Case {
    ProjectionMasses masses;
    int factorizations;  ///< expected
  };
  // A small push (1e-9, velocities 1e-6): held takes one factorisation for its position correction
  // and one for the velocities; held_once reuses the first for the velocities; iteration_matrix
  // takes none.
  for (const Case c : {Case{ProjectionMasses::held, 2}, Case{ProjectionMasses::held_once, 1},
                       Case{ProjectionMasses::iteration_matrix, 0}}) {
    CAPTURE(static_cast<int>(c.masses));
    const Projected r = projected(c.masses, 1e-9, 1e3);
    CHECK(r.factorizations == c.factorizations);
    CHECK(r.violation <= 1e-12);
    CHECK(r.velocity_residual <= 1e-12);
  }
  // A large push (1e-4): several position corrections; after the last (small) one held_once reuses its
  // factorisation for the velocities and, the residual that leaves being above velocity_tolerance
  // (1e-10; measured 3.9e-9 m/s), refactors at the projected state and corrects again: as many
  // factorisations as held in all (4), the same residual (4e-15 m/s).
  for (const ProjectionMasses m : {ProjectionMasses::held, ProjectionMasses::held_once}) {
    CAPTURE(static_cast<int>(m));
    const Projected r = projected(m, 1e-4, 0.0);
    CHECK(r.factorizations == r.kinematic_evaluations);  // held: each correction and the velocities
    CHECK(r.velocity_residual <= 1e-12);
  }
}

TEST_CASE("energy, signed: generalized-alpha at 1 ms, rho_inf = 1 gains nothing but O(h^2); 0.8 loses more") {
  // Ten-link chain, 4 modes per link, conservative (no damping), released at rest 30 deg below
  // the horizontal (hard case 1c's release), 3 s at h = 1 ms, default options (projection on).
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  const auto s0 = scenes::chain_initial_state(scene, 1.0, -M_PI / 6);
  const SignedEnergy one = ga_energy(scene, s0, 1.0, 1e-3, 3.0);
  const SignedEnergy half_step = ga_energy(scene, s0, 1.0, 5e-4, 3.0);
  const SignedEnergy damped = ga_energy(scene, s0, 0.8, 1e-3, 3.0);
  report("rho_inf = 1,   h = 1 ms  ", one);
  report("rho_inf = 1,   h = 0.5 ms", half_step);
  report("rho_inf = 0.8, h = 1 ms  ", damped);
  MESSAGE("largest gain, 1 ms / 0.5 ms: " << one.max_gain / half_step.max_gain);
  CHECK(one.kin_max > 100.0);  // the chain has fallen: ~765 J exchanged
  // rho_inf = 1 adds no numerical damping, and the velocity projection can only remove kinetic
  // energy; E - E0 stays below zero except for a brief excursion at the whip of the last links
  // (t ~ 1.4 s), measured 2.8e-6 of peak T. It is truncation error: it falls with h^2 (ratio 4.0
  // measured). A force term that created energy would give a gain that does not fall with h.
  CHECK(one.max_gain <= 1e-5 * one.kin_max);
  CHECK(damped.max_gain <= 1e-5 * damped.kin_max);
  CHECK(one.max_gain >= 3.0 * half_step.max_gain);
  // Numerical damping only removes energy: rho_inf = 0.8 ends, averages and bottoms out lower.
  // (Here the margins are small, 1e-8 to 1e-7 of peak T: this release barely excites the modes that
  // rho_inf = 0.8 damps at 1 ms; the next test case excites them.)
  CHECK(damped.end_error <= one.end_error);
  CHECK(damped.mean_error <= one.mean_error);
  CHECK(damped.max_loss >= one.max_loss);
}

TEST_CASE("energy, signed: with the links vibrating, rho_inf = 0.8 loses clearly more than rho_inf = 1") {
  // The same 30 deg release with every link's second bending pair (modes 3-4, 644 rad/s, h omega
  // = 0.64 at 1 ms) set vibrating, made consistent by the library's projection.
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const test::StateOf<SceneT> s0 = vibrating_start(scene);
  system::SceneData<SceneT> data(scene);
  double t0 = 0.0;
  test::total_energy(scene, data, s0, &t0);
  CHECK(t0 > 0.5);
  // The projection's metrics: masses fresh at every projected state (full evaluations), held from
  // the last Newton evaluation (refactored at each correction, or factored once: the default), and
  // the Newton iteration matrix itself (no factorisation).
  using stabilization::ProjectionMasses;
  constexpr int n_metrics = 4, iteration_matrix = 3;
  const ProjectionMasses metrics[n_metrics] = {ProjectionMasses::fresh, ProjectionMasses::held, ProjectionMasses::held_once,
                                               ProjectionMasses::iteration_matrix};
  const char* names[n_metrics] = {"projection masses fresh (full evaluations at the projected states)",
                                  "projection masses held from the last Newton evaluation, refactored per correction",
                                  "projection masses held, factored once (default)",
                                  "projection in the metric of the Newton iteration matrix"};
  SignedEnergy loss[n_metrics][2];  // [metric][rho 1, rho 0.8]
  for (int m = 0; m < n_metrics; ++m) {
    INFO(std::string(names[m]));
    const SignedEnergy one = ga_energy(scene, s0, 1.0, 1e-3, 3.0, metrics[m]);
    const SignedEnergy damped = ga_energy(scene, s0, 0.8, 1e-3, 3.0, metrics[m]);
    loss[m][0] = one;
    loss[m][1] = damped;
    MESSAGE(std::string(names[m]));
    report("vibrating, rho_inf = 1  ", one);
    report("vibrating, rho_inf = 0.8", damped);
    MESSAGE("initial kinetic energy (vibration) " << t0 << " J; lost at 3 s: rho_inf = 1 " << -one.end_error
                                                  << " J, rho_inf = 0.8 " << -damped.end_error << " J (ratio "
                                                  << damped.end_error / one.end_error << ")");
    // No gain, as in the previous case (measured: E < E0 at every sample for every metric).
    CHECK(one.max_gain <= 1e-5 * one.kin_max);
    CHECK(damped.max_gain <= 1e-5 * damped.kin_max);
    if (m == iteration_matrix) {
      // The metric W = M + K_e is not the kinetic energy's: the velocity correction is not
      // M-orthogonal to the constraints' tangent space and changes the motion along it to first
      // order. Measured: 0.106 J lost at rho_inf = 1, 0.104 J at 0.8 -- the projection damps the
      // vibration as much as rho_inf = 0.8 does, which is why it is not the default.
      CHECK(-one.end_error > 1.5 * -loss[0][0].end_error);
      continue;
    }
    // Measured losses at 3 s with fresh masses: 0.050 J (rho_inf = 1: the velocity projection's;
    // without projection the same run loses nothing) and 0.094 J (0.8), unchanged by the redesign
    // (0.0495 J and 0.0941 J before it). (An earlier variant that also froze Phi_q at the predictor
    // lost 0.094 J and 0.101 J: as much as rho_inf = 0.8 dissipates.)
    // Requiring 1.5x separates a working numerical damping from none with a margin either way.
    CHECK(-one.end_error > 0.0);
    CHECK(damped.max_loss >= one.max_loss);
    CHECK(-damped.end_error >= 1.5 * -one.end_error);
  }
  // Held masses weight the projection with M from within the Newton tolerance of the end state:
  // the energy the projection removes must be the fresh projection's to first order, factored once
  // or per correction. Measured relative difference of the loss at 3 s: 1.0 % refactored (held),
  // 1.0 % factored once (held_once: 0.0500149 against 0.0500139 J; 7e-5 at 0.8); required below 2 %
  // and 3 % (the Newton matrix as the metric is 114 % off).
  for (int m = 1; m < iteration_matrix; ++m)
    for (int r = 0; r < 2; ++r) {
      const double other = -loss[m][r].end_error, fresh = -loss[0][r].end_error;
      MESSAGE("loss at 3 s, " << std::string(names[m]) << " vs fresh masses (rho_inf " << (r ? 0.8 : 1.0) << "): " << other
                              << " J vs " << fresh << " J, relative difference " << std::abs(other - fresh) / fresh);
      CHECK(std::abs(other - fresh) <= (metrics[m] == ProjectionMasses::held ? 0.02 : 0.03) * fresh);
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Trajectories of the three solvers on a flexible closed loop.
namespace {

auto make_four_bar() { return test::rssr_four_bar(scenes::make_link<4>({})); }

/// Square configuration (links up, across, down) with the crank turning at 2 rad/s: the state
/// is consistent after the library's projection.
template <class SceneT>
test::StateOf<SceneT> four_bar_start(const SceneT& scene) {
  return test::four_bar_square(scene, 2.0);
}

/// q at t = 0, every `every` steps, ... of one run.
template <class SceneT, class Integrator>
std::vector<Eigen::VectorXd> record(const SceneT& scene, Integrator& integrator, test::StateOf<SceneT> s, double h, int steps,
                                    int every) {
  system::SceneData<SceneT> data(scene);
  std::vector<Eigen::VectorXd> out{s.q};
  for (int i = 1; i <= steps; ++i) {
    REQUIRE(integrator.step(scene, data, s, h).status == Status::ok);
    if (i % every == 0) out.push_back(s.q);
  }
  return out;
}

/// Largest disagreement of run b with run a over every sample: positions (m) and modal
/// coordinates separately, each relative to its own largest magnitude over run a.
template <class SceneT>
void trajectory_difference(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b, double& dr,
                           double& dp, double& da, double& a_scale) {
  double r_scale = 0.0;
  a_scale = 0.0;
  dr = dp = da = 0.0;
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int bd = 0; bd < SceneT::num_bodies; ++bd) {
      const int o = SceneT::q_offset(bd), nm = SceneT::nm[bd];
      r_scale = std::max(r_scale, a[k].segment<3>(o).cwiseAbs().maxCoeff());
      a_scale = std::max(a_scale, a[k].segment(o + 7, nm).cwiseAbs().maxCoeff());
    }
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int bd = 0; bd < SceneT::num_bodies; ++bd) {
      const int o = SceneT::q_offset(bd), nm = SceneT::nm[bd];
      dr = std::max(dr, (a[k].segment<3>(o) - b[k].segment<3>(o)).cwiseAbs().maxCoeff() / r_scale);
      // Quaternions p and -p are the same rotation: compare the sign-aligned ones.
      const Eigen::Vector4d pa = a[k].segment<4>(o + 3), pb = b[k].segment<4>(o + 3);
      dp = std::max(dp, std::min((pa - pb).cwiseAbs().maxCoeff(), (pa + pb).cwiseAbs().maxCoeff()));
      da = std::max(da, (a[k].segment(o + 7, nm) - b[k].segment(o + 7, nm)).cwiseAbs().maxCoeff() / a_scale);
    }
}

}  // namespace

TEST_CASE("solvers agree along trajectories: flexible RSSR four-bar, RK4 and generalized-alpha, 0.5 s") {
  const auto loop = make_four_bar();
  using SceneT = std::decay_t<decltype(loop)>;
  auto s0 = four_bar_start(loop);
  make_consistent(loop, s0);
  for (int method = 0; method < 2; ++method) {
    std::vector<Eigen::VectorXd> run[3];
    const char* solver_name[3] = {};
    int k = 0;
    test::for_each_solver<SceneT>([&](auto tag) {  // conventional, condensed_dense, condensed_structured
      using Solver = typename decltype(tag)::type;
      solver_name[k] = Solver::name;
      if (method == 0) {
        integrators::RK4<SceneT, Solver> rk4(loop);
        run[k] = record(loop, rk4, s0, 1e-4, 5000, 100);  // 0.5 s, sampled every 0.01 s
      } else {
        integrators::GeneralizedAlpha<SceneT, Solver> ga(loop);
        run[k] = record(loop, ga, s0, 1e-3, 500, 10);
      }
      ++k;
    });
    REQUIRE(k == 3);
    REQUIRE(std::string(solver_name[2]) == "condensed_structured");
    for (k = 0; k < 2; ++k) {
      double dr = 0.0, dp = 0.0, da = 0.0, a_scale = 0.0;
      trajectory_difference<SceneT>(run[2], run[k], dr, dp, da, a_scale);
      const char* name = method == 0 ? "RK4 h = 0.1 ms" : "GA h = 1 ms, rho_inf = 0.8";
      MESSAGE(std::string(name) << ", " << std::string(solver_name[k]) << " vs condensed_structured over 51 samples: positions "
                   << dr << ", quaternions " << dp << ", modal coordinates " << da << " (relative; max |a| "
                   << a_scale << ")");
      INFO(std::string(name) << ", solver " << std::string(solver_name[k]));
      // The solvers' round-off differences (~1e-14 of the accelerations) grow with the loop's
      // motion over 0.5 s; 1e-8 leaves four orders for that growth and still catches any real
      // difference in the equations (a single term wrong by 1e-6 of the mass matrix shows here).
      CHECK(dr <= 1e-8);
      CHECK(dp <= 1e-8);
      CHECK(da <= 1e-8);
    }
    // And the loop moved: the crank turned by ~1 rad, the links deformed.
    CHECK((run[2].back().segment<3>(SceneT::q_offset(1)) - run[2].front().segment<3>(SceneT::q_offset(1))).norm() > 0.3);
  }
}

// ---------------------------------------------------------------------------------------------
// 4. Tip-trajectory regression of the ten-link pendulum.

TEST_CASE("regression: ten-link pendulum tip over 2 s equals the pre-redesign reference; conventional agrees") {
  constexpr int NM = 8;
  namespace ref = test::pendulum_tip_reference;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  // Recorded every 0.01 s so the conventional comparison below sees 51 samples in 0.5 s.
  const int every = ref::steps_per_sample / 10;
  const test::TipTrajectory structured =
      test::chain_tip_trajectory(scene, solvers::Solver::condensed_structured, ref::h, (ref::samples - 1) * ref::steps_per_sample, every);
  REQUIRE(structured.status == Status::ok);
  REQUIRE(static_cast<int>(structured.tip.size()) == 10 * (ref::samples - 1) + 1);
  double worst = 0.0;
  int worst_at = 0;
  for (int k = 0; k < ref::samples; ++k) {
    const Vector3d r(ref::tip[k][0], ref::tip[k][1], ref::tip[k][2]);
    const double d = (structured.tip[10 * k] - r).norm();
    if (d > worst) worst_at = k;
    worst = std::max(worst, d);
    INFO("t = " << 0.1 * k << " s");
    // The reference was made by the same code; a redesign that only reorders floating-point
    // operations perturbs the state by ~1e-16 relative, which this chain's motion amplifies to
    // ~1e-12 m over 2 s (conventional vs condensed differ by 8.9e-13 m, README). 1e-8 m allows
    // that growth with a wide margin and rejects any change of the dynamics or the projection.
    CHECK((structured.tip[10 * k] - r).norm() <= 1e-8);
  }
  MESSAGE("tip vs reference, 21 samples over 2 s: max |d| " << worst << " m (at t = " << 0.1 * worst_at
                                                            << " s); tip at 2 s (" << structured.tip.back().transpose()
                                                            << ") m");
  // The motion is far from trivial: the tip has swept metres.
  CHECK((structured.tip.back() - structured.tip.front()).norm() > 1.0);

  const test::TipTrajectory conventional = test::chain_tip_trajectory(scene, solvers::Solver::conventional, ref::h, 50 * every, every);
  REQUIRE(conventional.status == Status::ok);
  double dconv = 0.0;
  for (std::size_t k = 0; k < conventional.tip.size(); ++k) {
    INFO("t = " << 0.01 * static_cast<double>(k) << " s");
    dconv = std::max(dconv, (conventional.tip[k] - structured.tip[k]).norm());
    CHECK((conventional.tip[k] - structured.tip[k]).norm() <= 1e-8);  // same argument as above
  }
  MESSAGE("conventional vs condensed_structured, 51 samples over 0.5 s: max tip difference " << dconv << " m");
}

TEST_CASE("accuracy: generalized-alpha at 1 ms follows the RK4 0.2 ms reference tip; issue 8's defaults cost nothing") {
  // The real-time configuration (defaults: Newton matrix once per step, tolerance 1e-4 / 1e-6,
  // extrapolated predictor, projection with held masses) against the settings before issue 8
  // (Newton matrix every iteration, 1e-6 / 1e-8, no extrapolation, fresh masses), both against the
  // stored RK4 0.2 ms tip. Measured: 5.86e-5 m max over the 0.1 s samples (3.10e-5 m at 2 s) for
  // both, which is the 1 ms step's truncation error; the two settings agree to far below that.
  constexpr int NM = 8;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  namespace ref = test::pendulum_tip_reference;
  auto tips = [&](const typename GA::Options& opt) {
    system::SceneData<SceneT> data(scene);
    test::StateOf<SceneT> s = scenes::chain_initial_state(scene);
    GA ga(scene, opt);
    std::vector<Vector3d> out{test::node_position<SceneT::num_bodies - 1>(scene, s, 1)};
    for (int k = 1; k < ref::samples; ++k) {
      for (int i = 0; i < 100; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      out.push_back(test::node_position<SceneT::num_bodies - 1>(scene, s, 1));
    }
    return out;
  };
  typename GA::Options before;
  before.newton_matrix = integrators::NewtonMatrix::per_iteration;
  before.newton_atol = 1e-6;
  before.newton_rtol = 1e-8;
  before.extrapolate = false;
  before.projection_masses = stabilization::ProjectionMasses::fresh;
  const std::vector<Vector3d> now = tips({}), old = tips(before);
  double err_now = 0.0, err_old = 0.0, between = 0.0;
  for (int k = 0; k < ref::samples; ++k) {
    const Vector3d r(ref::tip[k][0], ref::tip[k][1], ref::tip[k][2]);
    err_now = std::max(err_now, (now[k] - r).norm());
    err_old = std::max(err_old, (old[k] - r).norm());
    between = std::max(between, (now[k] - old[k]).norm());
  }
  MESSAGE("GA 1 ms vs RK4 0.2 ms reference, max over 2 s: defaults " << err_now << " m, settings before issue 8 "
                                                                     << err_old << " m; between them " << between << " m");
  CHECK(err_now <= 1e-4);              // the 1 ms truncation error, measured 5.9e-5 m
  CHECK(between <= 0.01 * err_old);    // the cheaper defaults change the tip by < 1 % of it
}

TEST_CASE("real-time scheme: the same work in every step and the converged step's tip error at 1 ms") {
  // GeneralizedAlpha::real_time(k): k Newton iterations, one projection correction. Against the
  // stored RK4 0.2 ms tip over 2 s of the horizontal release: measured 5.856e-5 m with k = 2 and
  // 5.858e-5 m with k = 3, the converged default's 5.858e-5 m (the 1 ms truncation error), and
  // 6.308e-5 m with k = 1 (real_time(1): rho_inf 0.7); with k = 1 and the projection in the Newton
  // matrix's metric (one factorisation a step) 6.239e-5 m. The bound is the study's 1e-4 m. After
  // the first step (one start evaluation and factorisation more) every step must report exactly k
  // full evaluations, two kinematic evaluations and two factorisations (one with the Newton
  // metric), and ok. One iteration at the default rho_inf 0.8 diverges at t = 1.447 s
  // (not_converged from the projection, the state left as it was), which is checked too.
  constexpr int NM = 8;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  namespace ref = test::pendulum_tip_reference;
  struct Variant {
    int k;
    bool newton_metric;
  };
  for (const Variant var : {Variant{1, false}, Variant{1, true}, Variant{2, false}, Variant{3, false}}) {
    const int k = var.k;
    CAPTURE(k);
    CAPTURE(var.newton_metric);
    system::SceneData<SceneT> data(scene);
    test::StateOf<SceneT> s = scenes::chain_initial_state(scene);
    typename GA::Options o = GA::real_time(k);
    if (var.newton_metric) o.projection_masses = stabilization::ProjectionMasses::iteration_matrix;
    GA ga(scene, o);
    CHECK(ga.options().rho_inf == (k == 1 ? integrators::real_time_one_iteration_rho : 0.8));
    const int factorizations = var.newton_metric ? 1 : 2;
    double err = 0.0, violation = 0.0, reported_off = 0.0, rate = 0.0;
    bool same_work = true;
    system::SceneData<SceneT> check(scene);
    VectorX<double> c_dot(SceneT::nc);
    for (int n = 1; n < ref::samples; ++n) {
      for (int i = 0; i < 100; ++i) {
        const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
        REQUIRE(r.status == Status::ok);
        const int start = n == 1 && i == 0 ? 1 : 0;
        same_work = same_work && r.iterations == k && r.evaluations == k + start &&
                    r.factorizations == factorizations + start && r.kinematic_evaluations == 2 + start && r.substeps == 1;
        violation = std::max(violation, r.constraint_violation);
        // The end state, evaluated afresh (in full): the reported violation is its max |c|, and
        // the velocity correction, with the one factorisation and the Phi_q of the corrected q,
        // leaves |Phi_q v| far below the assembly check's 1e-6 m/s (measured at most 1.2e-9; with
        // the Phi_q of the uncorrected q, one Jacobian evaluation less, it was 2.3e-6 and a
        // restarted integrator refused the state).
        REQUIRE(system::evaluate_kinematics(scene, check, s.q, s.v) == Status::ok);
        reported_off = std::max(reported_off, std::abs(check.value.cwiseAbs().maxCoeff() - r.constraint_violation));
        system::constraint_rate(check, s.v, c_dot);
        rate = std::max(rate, c_dot.cwiseAbs().maxCoeff());
      }
      const Vector3d p = test::node_position<SceneT::num_bodies - 1>(scene, s, 1);
      err = std::max(err, (p - Vector3d(ref::tip[n][0], ref::tip[n][1], ref::tip[n][2])).norm());
    }
    MESSAGE("real_time(" << k << ")" << std::string(var.newton_metric ? ", Newton metric" : "") << ": tip within " << err
                         << " m of the RK4 reference over 2 s, max |c| after a step " << violation << " m (reported to "
                         << reported_off << " m), max |Phi_q v| " << rate << " m/s");
    CHECK(same_work);
    CHECK(err <= 1e-4);
    CHECK(violation <= 1e-10);  // one Gauss-Newton correction of a 1e-9 m drift: measured 8.4e-12 m
    CHECK(reported_off <= 1e-15);
    CHECK(rate <= 1e-8);
  }
  system::SceneData<SceneT> data(scene);
  test::StateOf<SceneT> s = scenes::chain_initial_state(scene);
  typename GA::Options undamped = GA::real_time(1);
  undamped.rho_inf = 0.8;
  GA one(scene, undamped);
  integrators::StepReport r;
  for (int i = 0; i < 2000; ++i) {
    const test::StateOf<SceneT> before = s;
    if ((r = one.step(scene, data, s, 1e-3)).status != Status::ok) {
      CHECK(test::untouched(before, s));
      break;
    }
  }
  MESSAGE("real_time(1) at rho_inf 0.8: " << to_string(r.status) << " at t = " << s.t << " s");
  CHECK(r.status != Status::ok);  // documented limit: one iteration needs rho_inf <= 0.75 here
}

TEST_CASE("real-time scheme, one iteration: the release 30 deg below the horizontal over 10 s") {
  // real_time(1) (rho_inf 0.7) beside the converged default (rho_inf 0.8, Newton to its
  // tolerance) from the same start, 1 ms: every step ok, the tips at most 3.71e-5 m apart over the
  // 10 s (measured; build/release/bench/real_time_reach --iterations 1 --angle -30 --beside-default
  // prints the same). The bound is the study's 1e-4 m.
  constexpr int NM = 8;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  system::SceneData<SceneT> data_one(scene), data_default(scene);
  test::StateOf<SceneT> one = scenes::chain_initial_state(scene, 1.0, -M_PI / 6), converged = one;
  GA ga_one(scene, GA::real_time(1)), ga_default(scene);
  double apart = 0.0;
  for (int n = 0; n < 10000; ++n) {
    REQUIRE(ga_one.step(scene, data_one, one, 1e-3).status == Status::ok);
    REQUIRE(ga_default.step(scene, data_default, converged, 1e-3).status == Status::ok);
    apart = std::max(apart, (test::tip_position(scene, one) - test::tip_position(scene, converged)).norm());
  }
  MESSAGE("real_time(1), -30 deg release: tips at most " << apart << " m from the converged run's over 10 s");
  CHECK(apart <= 1e-4);
}

TEST_CASE("real-time scheme on vibrating links: the matrix frozen at the predictor diverges, refactored per iteration it runs") {
  // The ten links' second bending pair vibrating (vibrating_start, h omega = 0.64 at 1 ms): Newton to
  // its tolerance needs 5.8 iterations a step over 3 s (7 to 15 in the first 40 ms, at most 16) with
  // the matrix frozen at the predictor, 4 to 7 in the first steps refactored every iteration.
  // Measured (build/release/bench/newton_contraction --vibrating 0.005): the frozen matrix contracts
  // at 0.12 per iteration at t = 5 ms, against a first correction of 6.1e3 on accelerations up to
  // 6.3e3 rad/s^2, so two iterations leave about 1e2 and the one projection correction cannot reach
  // 1e-8 m: real_time(2) and real_time(3) stop within 4 ms (not_converged, the state untouched). real_time(k, per_iteration) refactors at every iterate: measured, its tip
  // stays within 9.3e-5 m (k = 2) and 5.1e-6 m (k = 3) of the converged default run over 3 s, with
  // k full evaluations, k + 1 factorisations and two kinematic evaluations in every step.
  // Bounds: 2e-4 m and 2e-5 m (2x and 4x the measured values, both far below the 2 mm the links
  // move about their rigid motion); the converged run is the reference (its own 1 ms error aside).
  // The frozen runs are the documented limit (the failure within the first 5 ms is checked): a
  // Newton matrix that carries them must update this test and docs/stability.md.
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  const test::StateOf<SceneT> s0 = vibrating_start(scene);
  constexpr int steps = 3000, every = 10;
  std::vector<Vector3d> converged;
  {
    system::SceneData<SceneT> data(scene);
    test::StateOf<SceneT> s = s0;
    GA ga(scene);
    for (int i = 1; i <= steps; ++i) {
      REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      if (i % every == 0) converged.push_back(test::tip_position(scene, s));
    }
  }
  for (const int k : {2, 3}) {
    CAPTURE(k);
    {  // frozen: the documented limit
      system::SceneData<SceneT> data(scene);
      test::StateOf<SceneT> s = s0;
      GA frozen(scene, GA::real_time(k));
      integrators::StepReport r;
      int i = 0;
      for (; i < 100; ++i) {
        const test::StateOf<SceneT> before = s;
        if ((r = frozen.step(scene, data, s, 1e-3)).status != Status::ok) {
          CHECK(test::untouched(before, s));
          break;
        }
      }
      MESSAGE("real_time(" << k << ", per_step) on vibrating links: " << to_string(r.status) << " at t = " << s.t << " s");
      CHECK(r.status == Status::not_converged);
      CHECK(s.t <= 0.005);
    }
    system::SceneData<SceneT> data(scene);
    test::StateOf<SceneT> s = s0;
    GA ga(scene, GA::real_time(k, integrators::NewtonMatrix::per_iteration));
    double err = 0.0;
    bool same_work = true;
    for (int i = 1; i <= steps; ++i) {
      const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
      REQUIRE(r.status == Status::ok);
      const int start = i == 1 ? 1 : 0;
      same_work = same_work && r.iterations == k && r.evaluations == k + start && r.factorizations == k + 1 + start &&
                  r.kinematic_evaluations == 2 + start && r.substeps == 1;
      if (i % every == 0)
        err = std::max(err, (test::tip_position(scene, s) - converged[static_cast<std::size_t>(i / every - 1)]).norm());
    }
    MESSAGE("real_time(" << k << ", per_iteration) on vibrating links: tip within " << err
                         << " m of the converged run over 3 s");
    CHECK(same_work);
    CHECK(err <= (k == 2 ? 2e-4 : 2e-5));
  }
}
