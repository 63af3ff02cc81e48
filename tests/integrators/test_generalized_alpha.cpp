// Generalized-alpha against independent references: the published linear recurrence (its
// amplification matrix) on the modal oscillators of a clamped link, the exact large-amplitude
// pendulum period with its second-order convergence, the flexible pendulum's tip converging at
// second order once h omega_max is small (against RK4), and the status/state contract.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "flexcond/effects/loads.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/check_untouched.hpp"
#include "support/elliptic.hpp"
#include "support/negative_mass.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {
/// One step of the scheme on x_dd = -w^2 x as a matrix on (x, v, a), from its three equations.
Eigen::Matrix3d amplification(double w, double h, double am, double af, double g, double b) {
  Eigen::Matrix3d L, R;
  L << 1, 0, -h * h * b, 0, 1, -h * g, (1 - af) * w * w, 0, 1 - am;
  R << 1, h, h * h * (0.5 - b), 0, 1, h * (1 - g), -af * w * w, 0, -am;
  return L.inverse() * R;
}

/// The single flexible pendulum (NM modes) released horizontally: the tip of the link every 10 ms
/// over T, stepped by GA (h > 0) or by RK4 (h < 0, step -h).
template <int NM>
std::vector<Eigen::Vector3d> pendulum_tips(const body::FlexibleBodyModel<NM, double>& link, double h, double T) {
  const auto scene = scenes::make_pendulum_chain<1, NM>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  integrators::RK4<SceneT> rk(scene);
  const VectorN<double, SceneT::nv> no_acc = VectorN<double, SceneT::nv>::Zero();
  std::vector<Eigen::Vector3d> tips{system::read_node<0>(scene, s, no_acc, 1).position};
  const int per_sample = static_cast<int>(std::lround(0.01 / std::abs(h)));
  for (int k = 0; k < static_cast<int>(std::lround(T / 0.01)); ++k) {
    for (int i = 0; i < per_sample; ++i)
      REQUIRE((h > 0 ? ga.step(scene, data, s, h).status : rk.step(scene, data, s, -h).status) == Status::ok);
    tips.push_back(system::read_node<0>(scene, s, no_acc, 1).position);
  }
  return tips;
}

/// Largest tip distance of GA at each step in hs from RK4 at 5 us (its own step error: 3e-12 m).
template <int NM>
std::vector<double> pendulum_tip_errors(const std::vector<double>& hs, double T, double& omega_max) {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  omega_max = std::sqrt(link.omega2.maxCoeff());
  const std::vector<Eigen::Vector3d> ref = pendulum_tips<NM>(link, -5e-6, T);
  std::vector<double> err;
  for (double h : hs) {
    const std::vector<Eigen::Vector3d> tips = pendulum_tips<NM>(link, h, T);
    double d = 0.0;
    for (std::size_t i = 0; i < ref.size(); ++i) d = std::max(d, (tips[i] - ref[i]).norm());
    err.push_back(d);
  }
  return err;
}
}  // namespace

TEST_CASE("modal oscillators of a clamped link follow the generalized-alpha recurrence exactly") {
  // With the root frame fixed (CB/ECB modes vanish at the reference node), no gravity and no
  // rotation, the modal equations are a_dd + diag(omega2) a = 0: the integrator must reproduce
  // the linear recurrence to round-off, for every mode at once (h omega printed below).
  constexpr int NM = 4;
  const auto link = scenes::make_link<NM>({});
  const auto scene = system::make_scene(hana::make_tuple(link), hana::make_tuple(joints::Fixed<joints::ground, 0>{0, 0, {}}),
                                        hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  const double h = 1e-2;
  for (double rho : {0.0, 0.5, 0.8, 1.0}) {
    CAPTURE(rho);
    system::SceneData<SceneT> data(scene);
    system::State s = system::initial_state(scene);
    for (int i = 0; i < NM; ++i) s.q[7 + i] = 1e-3 / (i + 1);
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.rho_inf = rho;
    integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
    std::vector<Eigen::Vector3d> ref(NM);
    std::vector<Eigen::Matrix3d> A(NM);
    for (int i = 0; i < NM; ++i) {
      const double w = std::sqrt(link.omega2[i]);
      ref[i] = Eigen::Vector3d(s.q[7 + i], 0.0, -link.omega2[i] * s.q[7 + i]);
      A[i] = amplification(w, h, ga.alpha_m(), ga.alpha_f(), ga.gamma(), ga.beta());
    }
    double worst = 0.0;
    int it_min = 1000, it_max = 0;
    double second = 0.0;  // largest correction of a second iteration, in units of the tolerance
    for (int n = 0; n < 500; ++n) {
      const integrators::StepReport rep = ga.step(scene, data, s, h);
      REQUIRE(rep.status == Status::ok);
      // The iteration matrix is exact for this linear system: the first correction lands on the
      // solution to round-off and the second, round-off itself, stops Newton. Only a first
      // correction already within the tolerance stops at one (rho_inf = 0 annihilates the
      // modes' amplitude within a few steps, then the predictor is within 1e-4).
      it_min = std::min(it_min, rep.iterations);
      it_max = std::max(it_max, rep.iterations);
      if (rep.iterations == 2) second = std::max(second, rep.correction);
      for (int i = 0; i < NM; ++i) {
        ref[i] = A[i] * ref[i];
        worst = std::max(worst, std::abs(s.q[7 + i] - ref[i][0]) / (1e-3 / (i + 1)));
      }
    }
    MESSAGE("rho_inf = " << rho << ": max |a - recurrence| / amplitude over 500 steps = " << worst << " (h omega "
                         << h * std::sqrt(link.omega2[0]) << " .. " << h * std::sqrt(link.omega2[NM - 1])
                         << "); Newton iterations per step " << it_min << " .. " << it_max
                         << ", largest second correction / tolerance " << second);
    CHECK(it_max == 2);
    if (rho > 0.0) CHECK(it_min == 2);  // the amplitudes stay far above the tolerance
    // A second correction is the round-off of the solve (measured 2.5e-9 .. 4.8e-8 of the
    // tolerance over the four rho_inf): one above 1e-6 would be a Newton matrix that is not exact.
    CHECK(second <= 1e-6);
    // Exact up to round-off: each step of either recurrence rounds a few dozen flops on values of
    // the amplitude's size (a few eps relative), and with spectral radius <= 1 those errors add up
    // at most linearly: 500 steps x 16 eps = 1.8e-12 (measured 1.5e-15 at rho_inf = 0, 7.5e-14 at
    // 0.5, 9.1e-14 at 0.8, 1.5e-13 at 1).
    CHECK(worst < 500 * 16 * DBL_EPSILON);
    CHECK(s.q.head<7>().isApprox(system::initial_state(scene).q.head<7>(), 1e-12));
  }
}

TEST_CASE("generalized-alpha coefficients equal their closed forms (Chung & Hulbert) for rho_inf in [0, 1]") {
  // alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m,
  // beta = (gamma + 1/2)^2 / 4, worked out by hand to exact fractions for each rho_inf below:
  //   rho 0: -1, 0, 3/2, 1        rho 1/2: 0, 1/3, 5/6, 4/9
  //   rho 0.8: 1/3, 4/9, 11/18, 25/81   rho 1 (trapezoidal, no damping): 1/2, 1/2, 1/2, 1/4.
  // The recurrence and spectral-radius tests use the object's own coefficients, so only this
  // one sees a wrong formula. Bound: a handful of roundings of O(1) values, 4 eps.
  const auto scene = scenes::make_pendulum_chain<1, 0>(scenes::make_link<0>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  struct Expected {
    double rho, alpha_m, alpha_f, gamma, beta;
  };
  const Expected table[] = {{0.0, -1.0, 0.0, 1.5, 1.0},
                            {0.5, 0.0, 1.0 / 3, 5.0 / 6, 4.0 / 9},
                            {0.8, 1.0 / 3, 4.0 / 9, 11.0 / 18, 25.0 / 81},
                            {1.0, 0.5, 0.5, 0.5, 0.25}};
  const double tol = 4 * DBL_EPSILON;
  for (const Expected& e : table) {
    CAPTURE(e.rho);
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.rho_inf = e.rho;
    const integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
    CHECK(std::abs(ga.alpha_m() - e.alpha_m) <= tol);
    CHECK(std::abs(ga.alpha_f() - e.alpha_f) <= tol);
    CHECK(std::abs(ga.gamma() - e.gamma) <= tol);
    CHECK(std::abs(ga.beta() - e.beta) <= tol);
    // Second order needs gamma = 1/2 - alpha_m + alpha_f; unconditional stability needs
    // alpha_m <= alpha_f <= 1/2 and beta >= 1/4 + (alpha_f - alpha_m)/2.
    CHECK(ga.alpha_m() <= ga.alpha_f());
    CHECK(ga.alpha_f() <= 0.5);
    CHECK(ga.beta() >= 0.25 + 0.5 * (ga.alpha_f() - ga.alpha_m()) - tol);
  }
}

TEST_CASE("generalized-alpha coefficients: spectral radius rho_inf at infinite frequency, 1 at low frequency") {
  const auto scene = scenes::make_pendulum_chain<1, 0>(scenes::make_link<0>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  for (double rho : {0.0, 0.3, 0.8, 1.0}) {
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.rho_inf = rho;
    const integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
    auto radius = [&](double hw) {
      return amplification(hw, 1.0, ga.alpha_m(), ga.alpha_f(), ga.gamma(), ga.beta()).eigenvalues().cwiseAbs().maxCoeff();
    };
    CAPTURE(rho);
    CHECK(std::abs(radius(1e6) - rho) < 2e-4);  // rho(h omega) = rho_inf + O(1 / (h omega))
    CHECK(radius(1e-2) == doctest::Approx(1.0).epsilon(1e-6));
  }
  typename integrators::GeneralizedAlpha<SceneT>::Options bad;
  bad.rho_inf = 1.5;
  CHECK_THROWS_WITH_AS(integrators::GeneralizedAlpha<SceneT>(scene, bad), doctest::Contains("rho_inf"), std::invalid_argument);
}

TEST_CASE("rigid pendulum at a 1 ms step: period error is second order and below 1e-5") {
  const body::FlexibleBodyModel<0, double> link = scenes::make_link<0>({});
  const auto scene = scenes::make_pendulum_chain<1, 0>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  const double I_O = link.J0(2, 2), m_d = link.first_moment.norm();
  const double T = 4.0 * std::sqrt(I_O / (m_d * 9.81)) * test::elliptic_k(std::sin(M_PI / 4));
  for (double rho : {1.0, 0.8}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      const double h = k == 0 ? 1e-3 : 5e-4;
      system::SceneData<SceneT> data(scene);
      system::State s = scenes::chain_initial_state(scene);
      typename integrators::GeneralizedAlpha<SceneT>::Options opt;
      opt.rho_inf = rho;
      integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
      // Three swings, ends interpolated from omega crossing zero (cubic Hermite on omega, omega_dot).
      double w_prev = 0.0, wd_prev = 0.0, t_first = -1.0, t_last = -1.0;
      int ends = 0;
      while (ends < 7 && s.t < 10.0) {
        REQUIRE(ga.step(scene, data, s, h).status == Status::ok);
        const double w = s.v[5], wd = ga.accelerations_at_end()[5];
        if (s.t > 2 * h && (w_prev < 0.0) != (w < 0.0)) {
          // Newton on the Hermite interpolant of omega over the step.
          double x = w_prev / (w_prev - w);
          for (int it = 0; it < 20; ++it) {
            const double h00 = 2 * x * x * x - 3 * x * x + 1, h10 = x * x * x - 2 * x * x + x;
            const double h01 = -2 * x * x * x + 3 * x * x, h11 = x * x * x - x * x;
            const double d00 = 6 * x * x - 6 * x, d10 = 3 * x * x - 4 * x + 1, d01 = -d00, d11 = 3 * x * x - 2 * x;
            const double f = h00 * w_prev + h10 * h * wd_prev + h01 * w + h11 * h * wd;
            const double df = d00 * w_prev + d10 * h * wd_prev + d01 * w + d11 * h * wd;
            x -= f / df;
          }
          const double tc = s.t - h + x * h;
          if (ends == 0) t_first = tc;
          t_last = tc;
          ++ends;
        }
        w_prev = w;
        wd_prev = wd;
      }
      REQUIRE(ends == 7);
      err[k] = std::abs((t_last - t_first) / 3.0 / T - 1.0);
    }
    MESSAGE("rho_inf = " << rho << ": period error " << err[0] << " (h = 1 ms), " << err[1] << " (0.5 ms), ratio "
                         << err[0] / err[1]);
    CHECK(err[0] < 1e-5);
    CHECK(err[0] / err[1] == doctest::Approx(4.0).epsilon(0.25));  // order 2
  }
}

TEST_CASE("flexible pendulum: the tip converges at second order once h omega_max is small") {
  // GA's phase error on a mode of frequency omega grows as (h omega)^2 omega t / 12. Over 0.5 s it
  // is below 0.02 rad for the 2-mode link's top mode (103 rad/s) at every step here, and the tip
  // error falls by 4 per halving (measured 3.94, 4.00, 4.00). The 8-mode link's top mode (3526
  // rad/s) is 18 rad out of phase at 0.1 ms: its error is capped by its amplitude, and halving h
  // gains only 2.5-2.7 until the drift falls below about a radian (ratio 3.45 from 25 to 12.5 us).
  // This is what the accuracy study sees as "about first order" at 8 modes and more.
  const double T = 0.5;
  double w2 = 0.0, w8 = 0.0;
  const std::vector<double> e2 = pendulum_tip_errors<2>({2e-4, 1e-4, 5e-5, 2.5e-5}, T, w2);
  const std::vector<double> e8 = pendulum_tip_errors<8>({1e-4, 5e-5, 2.5e-5, 1.25e-5}, T, w8);
  auto phase = [&](double w, double h) { return h * h * w * w * w * T / 12.0; };
  for (std::size_t i = 1; i < e2.size(); ++i) {
    MESSAGE("2 modes: h " << 2e-4 / (1 << i) << " error " << e2[i] << " m, ratio " << e2[i - 1] / e2[i]
                          << ", top-mode phase drift " << phase(w2, 2e-4 / (1 << i)) << " rad");
    CHECK(e2[i - 1] / e2[i] == doctest::Approx(4.0).epsilon(0.05));
  }
  for (std::size_t i = 1; i < e8.size(); ++i)
    MESSAGE("8 modes: h " << 1e-4 / (1 << i) << " error " << e8[i] << " m, ratio " << e8[i - 1] / e8[i]
                          << ", top-mode phase drift " << phase(w8, 1e-4 / (1 << i)) << " rad");
  CHECK(w2 < 200.0);
  CHECK(w8 > 3000.0);
  CHECK(e8[0] / e8[1] < 3.0);                    // pre-asymptotic while the top mode dephases
  CHECK(e8[2] / e8[3] > 3.2);                    // towards 4 as it stops doing so
  CHECK(e8[3] < 2e-7);                           // measured 1.19e-7 m
}

TEST_CASE("generalized-alpha status contract: failures leave the state untouched") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<3, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.max_iterations = 1;  // cannot meet the tolerance in one iteration from the predictor
  opt.max_halvings = 0;
  integrators::GeneralizedAlpha<SceneT> one(scene, opt);
  const system::State before = s;
  const integrators::StepReport rep = one.step(scene, data, s, 1e-3);
  CHECK(rep.status == Status::not_converged);
  CHECK(rep.iterations == 1);
  test::check_untouched(before, s);
  // The same with substeps: every halving fails too (h / 4 is still too long for one iteration
  // here), and the state is still the one passed in after the substeps that did succeed.
  opt.max_halvings = 2;
  integrators::GeneralizedAlpha<SceneT> halving(scene, opt);
  const integrators::StepReport rep_h = halving.step(scene, data, s, 1e-3);
  MESSAGE("one iteration allowed, up to 4 substeps: " << to_string(rep_h.status) << " after " << rep_h.iterations
                                                      << " iterations");
  CHECK(rep_h.status == Status::not_converged);
  CHECK(rep_h.iterations > 1);
  test::check_untouched(before, s);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  CHECK(ga.step(scene, data, s, 0.0).status == Status::invalid_step);
  test::check_untouched(before, s);
  s.v[3] = std::nan("");
  const system::State poisoned = s;
  CHECK(ga.step(scene, data, s, 1e-3).status == Status::non_finite);
  test::check_untouched(poisoned, s);  // bitwise: the NaN payload too
  s = before;
  // A mass that is not positive (link 1's made negative): the condensation's Cholesky fails,
  // singular_matrix, not retried in substeps; the state untouched.
  const auto bad = test::with_negative_mass<1>(scene);
  const integrators::StepReport rep_s = ga.step(bad, data, s, 1e-3);
  CHECK(rep_s.status == Status::singular_matrix);
  CHECK(rep_s.substeps == 1);
  test::check_untouched(before, s);
  // A state changed behind the integrator's back restarts it from a consistent acceleration.
  for (int i = 0; i < 10; ++i) REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
  system::State fresh_run = s, restarted = s;
  restarted.v *= 0.5;
  fresh_run.v *= 0.5;
  integrators::GeneralizedAlpha<SceneT> fresh(scene);
  REQUIRE(ga.step(scene, data, restarted, 1e-3).status == Status::ok);
  REQUIRE(fresh.step(scene, data, fresh_run, 1e-3).status == Status::ok);
  CHECK(test::untouched(fresh_run, restarted));  // bit for bit the same step
}

TEST_CASE("generalized-alpha: substeps that succeed before one fails leave state and carried accelerations as they were") {
  // A load on link 1's tip that turns NaN after t_bad: every Newton solve whose end time is past
  // t_bad is non-finite (retried in substeps), every one before it succeeds. A step of h from t
  // with t_bad = t + 0.7 h fails as a whole step, and at every halving k = 1..4 the first
  // floor(0.7 2^k) substeps succeed (1, 2, 5, 11) before the one that crosses t_bad fails.
  constexpr int NM = 2;
  double t_bad = 1e300;
  const auto load = effects::make_time_load<1>(1, [bad = &t_bad](double t, const effects::NodeMotion<double>&) noexcept {
    Vector6d w = Vector6d::Zero();
    if (t > *bad) w[1] = std::numeric_limits<double>::quiet_NaN();
    return w;
  });
  const auto scene = scenes::make_pendulum_chain<2, NM>(scenes::make_link<NM>({}), hana::make_tuple(effects::Gravity{}, load));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  const double h = 1e-3;
  system::SceneData<SceneT> data(scene);
  auto fail_from = [&](GA& ga, system::State<SceneT>& s) {
    t_bad = s.t + 0.7 * h;
    const system::State<SceneT> before = s;
    const integrators::StepReport rep = ga.step(scene, data, s, h);
    CHECK(rep.status == Status::non_finite);
    CHECK(rep.substeps == 1);
    // 1 + 2 + 5 + 11 successful substeps and 5 failed attempts, each at least one iteration.
    CHECK(rep.iterations >= 19 + 5);
    test::check_untouched(before, s);
    t_bad = s.t + 0.9 * h;  // the next step of h / 2 ends before it
  };
  // The next step of h / 2 of ga from s and of a reference integrator from its state: the states
  // and the accelerations carried out of the step are bitwise equal.
  auto same_next_step = [&](GA& ga, system::State<SceneT>& s, GA& reference, system::State<SceneT> reference_state) {
    system::SceneData<SceneT> reference_data(scene);
    REQUIRE(ga.step(scene, data, s, h / 2).status == Status::ok);
    REQUIRE(reference.step(scene, reference_data, reference_state, h / 2).status == Status::ok);
    CHECK(test::untouched(reference_state, s));
    CHECK(std::memcmp(ga.accelerations_at_end().data(), reference.accelerations_at_end().data(),
                      sizeof(double) * SceneT::nv) == 0);
  };
  // (a) The very first step fails: the next one equals a fresh integrator's first step.
  {
    GA ga(scene);
    system::State<SceneT> s = scenes::chain_initial_state(scene);
    fail_from(ga, s);
    GA fresh(scene);
    same_next_step(ga, s, fresh, s);
  }
  // (b) After ten steps (accelerations carried, extrapolated predictor): the next step after the
  // failure equals that of a copy made before it, i.e. the carried x_dd, a, x_dd_prev and lambda
  // were restored exactly, not left at the last successful substep.
  {
    GA ga(scene);
    system::State<SceneT> s = scenes::chain_initial_state(scene);
    t_bad = 1e300;
    for (int i = 0; i < 10; ++i) REQUIRE(ga.step(scene, data, s, h).status == Status::ok);
    GA twin = ga;
    const system::State<SceneT> at_failure = s;
    fail_from(ga, s);
    same_next_step(ga, s, twin, at_failure);
    // ... which is not the restart a fresh integrator makes from there: the comparison sees the
    // carried state.
    GA fresh(scene);
    system::State<SceneT> fresh_state = at_failure;
    system::SceneData<SceneT> fresh_data(scene);
    REQUIRE(fresh.step(scene, fresh_data, fresh_state, h / 2).status == Status::ok);
    CHECK_FALSE(test::untouched(fresh_state, s));
  }
}

TEST_CASE("generalized-alpha substeps where Newton stops contracting: the horizontal release past its whip") {
  // The seed's ten-link pendulum, 8 modes, released horizontally, rho_inf = 0.8 at 1 ms: at
  // t = 4.35 s the last link whips (35 rad/s) and its modes are excited ten-fold (RK4 at 0.1 ms
  // shows the same growth), and Newton no longer converges in 25 iterations at 1 ms (measured:
  // the step that ends at t = 4.355 s; main before the redesign fails at 4.369 s). With
  // max_halvings = 0 the step must fail and leave the state as it was; with the default the
  // same run continues in substeps and stays on the constraint manifold.
  constexpr int NM = 8;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  const double h = 1e-3;
  auto run = [&](int max_halvings, double t_end, system::State<SceneT>& s, int& substepped, double& violation) {
    system::SceneData<SceneT> data(scene);
    typename GA::Options opt;
    opt.max_halvings = max_halvings;
    GA ga(scene, opt);
    substepped = 0;
    violation = 0.0;
    const int steps = static_cast<int>(std::lround(t_end / h));
    for (int i = 1; i <= steps; ++i) {
      const system::State<SceneT> before = s;
      const integrators::StepReport r = ga.step(scene, data, s, h);
      if (r.status != Status::ok) {
        test::check_untouched(before, s);
        return r.status;
      }
      if (r.substeps > 1) ++substepped;
      violation = std::max(violation, r.constraint_violation);
    }
    return Status::ok;
  };
  int substepped = 0;
  double violation = 0.0;
  system::State<SceneT> plain = scenes::chain_initial_state(scene);
  const Status without = run(0, 5.0, plain, substepped, violation);
  MESSAGE("without substeps: " << to_string(without) << " at t = " << plain.t << " s");
  // The limit substeps lift, documented, not required: a better predictor, or a model that
  // carries the whip (geometric stiffening, docs/stability.md), would remove it and must not fail
  // this test. The failure path itself
  // (status, state and carried accelerations untouched) is provoked deterministically in
  // "generalized-alpha: substeps that succeed before one fails ...".
  WARN(without == Status::not_converged);
  WARN(plain.t > 4.0);
  // The real-time scheme (two iterations, one projection correction) meets the same limit: it
  // stops at t = 4.339 s (the projection left 1.4e-8 m, above max_violation). What is required is
  // the status contract there: a failed step reports it and leaves the state as it was.
  {
    system::SceneData<SceneT> data(scene);
    GA rt(scene, GA::real_time(2));
    system::State<SceneT> s = scenes::chain_initial_state(scene);
    integrators::StepReport r;
    for (int i = 0; i < 5000; ++i) {
      const system::State<SceneT> before = s;
      if ((r = rt.step(scene, data, s, h)).status != Status::ok) {
        test::check_untouched(before, s);
        break;
      }
    }
    MESSAGE("real_time(2): " << to_string(r.status) << " at t = " << s.t << " s");
    CHECK(s.t > 4.0);  // the whip, not before
    WARN(r.status != Status::ok);
  }
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  REQUIRE(run(GA::Options{}.max_halvings, 5.0, s, substepped, violation) == Status::ok);
  MESSAGE("with substeps: 5 s reached, " << substepped << " steps of 1 ms taken in substeps, max violation "
                                         << violation << " m");
  CHECK(s.t == doctest::Approx(5.0).epsilon(1e-9));
  CHECK(substepped > 0);
  CHECK(violation <= 1e-8);
}
