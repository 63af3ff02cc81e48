// Modal damping effects (effects/damping.hpp) against the damped oscillator: on a link clamped to
// the ground at its reference node the modes are exactly uncoupled (mass-orthonormal, K_aa
// diagonal, the joint holds only the frame), so a mode started alone decays with the
// logarithmic decrement delta = 2 pi zeta / sqrt(1 - zeta^2) of its damping ratio
// zeta = d / (2 omega). Checked for mass-only and stiffness-only Rayleigh damping, a ratio on
// every mode and a ratio per mode, and the body model's own ratio (LinkSpec::damping_ratio, no
// effect), with each integrator, to bounds set by each scheme's own error (decrement_tol).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "flexcond/effects/damping.hpp"
#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/runs.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

constexpr int NM = 4;
constexpr double zeta = 0.02;

const body::FlexibleBodyModel<NM, double>& link() {
  static const body::FlexibleBodyModel<NM, double> l = scenes::make_link<NM>({});
  return l;
}
int lowest_mode() {
  int k = 0;
  link().omega2.minCoeff(&k);
  return k;
}

template <class Effect>
auto clamped(const Effect& e, const body::FlexibleBodyModel<NM, double>& model = link()) {
  return system::make_scene(hana::make_tuple(model), hana::make_tuple(joints::Fixed<joints::ground, 0>{0, 0, {}}),
                            hana::make_tuple(e));
}

/// Bounds on |decrement / expected - 1|, per integrator, at 200 steps per period (h omega =
/// 0.0314). The decrement is exact for the ODE (peaks T_d apart, ratio exp(2 pi zeta /
/// sqrt(1 - zeta^2))), so what is left is each scheme's own error. Measured (the same on all five
/// damping set-ups): generalized-alpha 1.65e-4 (rho_inf 1) and 1.74e-4 (0.8): its O((h omega)^2)
/// damping error (the period error is 8e-5); RK4 7.5e-8 and Dormand-Prince 5.3e-8: O(h^4) and the
/// controller's 1e-8. Bounds about 2.5x (generalized-alpha) and 7-9x (the explicit ones) those;
/// the old 1 % (really 9 %: doctest::Approx's unit scale on a decrement of 0.126) let a damping
/// 1 % off pass.
struct DecrementTolerances {
  double ga_undamped, ga_default, rk4, dopri;
};
constexpr DecrementTolerances decrement_tol{4e-4, 4e-4, 5e-7, 5e-7};

/// Decrement per period from the first and the last of the peaks of a_k over `periods` periods
/// (peaks refined by a parabola through the three samples around each).
double decrement(const std::vector<double>& a) {
  std::vector<double> peaks;
  for (std::size_t i = 1; i + 1 < a.size(); ++i)
    if (a[i] > a[i - 1] && a[i] >= a[i + 1] && a[i] > 0) {
      const double y0 = a[i - 1], y1 = a[i], y2 = a[i + 1];
      const double denom = y0 - 2 * y1 + y2;
      const double x = denom != 0 ? 0.5 * (y0 - y2) / denom : 0.0;
      peaks.push_back(y1 - 0.25 * (y0 - y2) * x);
    }
  REQUIRE(peaks.size() >= 4);
  return std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
}

template <class Integrator, class SceneT>
std::vector<double> free_decay(const SceneT& scene, Integrator& integrator, double h, double t_end) {
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  s.template modes<0>()[lowest_mode()] = 1e-3;
  std::vector<double> a{s.template modes<0>()[lowest_mode()]};
  const int n = static_cast<int>(std::lround(t_end / h));
  for (int i = 0; i < n; ++i) {
    const auto rep = integrator.step(scene, data, s, h);
    REQUIRE(rep.status == Status::ok);
    a.push_back(s.template modes<0>()[lowest_mode()]);
  }
  return a;
}

template <class Effect>
void check_decrement(const Effect& e, const char* name, const body::FlexibleBodyModel<NM, double>& model = link()) {
  const auto scene = clamped(e, model);
  using SceneT = std::decay_t<decltype(scene)>;
  const double omega = std::sqrt(model.omega2[lowest_mode()]), period = 2 * std::numbers::pi / omega;
  const double expected = 2 * std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta);
  const double t_end = 6 * period;
  INFO(std::string(name));
  const auto relative = [&](double measured) { return std::abs(measured / expected - 1.0); };
  // Generalized-alpha without numerical damping (rho_inf = 1), 200 steps per period.
  double ga1 = 0.0, ga08 = 0.0, rk4 = 0.0, dopri = 0.0;
  {
    typename integrators::GeneralizedAlpha<SceneT>::Options opt;
    opt.rho_inf = 1.0;
    integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
    ga1 = relative(decrement(free_decay(scene, ga, period / 200, t_end)));
  }
  // Default generalized-alpha (rho_inf = 0.8): its numerical damping at h omega = 2 pi / 200 is
  // far below the bound.
  {
    integrators::GeneralizedAlpha<SceneT> ga(scene);
    ga08 = relative(decrement(free_decay(scene, ga, period / 200, t_end)));
  }
  // RK4 below its stability limit, which sees the damping effects (stiffness-proportional
  // damping overdamps the high modes and shrinks it).
  {
    integrators::RK4<SceneT> rk(scene);
    const double h = std::min(period / 200, 0.9 * rk.step_limit());
    rk4 = relative(decrement(free_decay(scene, rk, h, t_end)));
  }
  // Dormand-Prince with its own step control, sampled every period / 200.
  {
    integrators::DormandPrince45<SceneT> dp(scene);
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = system::initial_state(scene);
    s.template modes<0>()[lowest_mode()] = 1e-3;
    std::vector<double> a{1e-3};
    double h = period / 200;
    const double sample = period / 200;
    for (int i = 1; i <= static_cast<int>(std::lround(t_end / sample)); ++i) {
      REQUIRE(test::dopri_run_to(scene, data, dp, s, i * sample, h).status == Status::ok);
      a.push_back(s.template modes<0>()[lowest_mode()]);
    }
    dopri = relative(decrement(a));
  }
  MESSAGE(std::string(name) << ": relative decrement error, generalized-alpha rho 1 " << ga1 << ", rho 0.8 " << ga08 << ", RK4 "
               << rk4 << ", Dormand-Prince " << dopri);
  CHECK(ga1 <= decrement_tol.ga_undamped);
  CHECK(ga08 <= decrement_tol.ga_default);
  CHECK(rk4 <= decrement_tol.rk4);
  CHECK(dopri <= decrement_tol.dopri);
}

}  // namespace

TEST_CASE("Rayleigh damping, mass-proportional only: the decrement of the set ratio") {
  const double omega = std::sqrt(link().omega2[lowest_mode()]);
  check_decrement(effects::ModalDamping<>{2 * zeta * omega, 0.0, 0.0}, "alpha only");
}

TEST_CASE("Rayleigh damping, stiffness-proportional only, acts (alpha = 0, beta > 0)") {
  const double omega = std::sqrt(link().omega2[lowest_mode()]);
  const effects::ModalDamping<> beta_only{0.0, 2 * zeta / omega, 0.0};
  check_decrement(beta_only, "beta only");
  // It damps every mode by beta omega_i^2: heavy enough to overdamp the modes (beta = 0.02 s gives
  // zeta_i = 0.01 omega_i > 1), the explicit step limit shrinks with it (brief: |lambda| grows to
  // omega (zeta + sqrt(zeta^2 - 1))).
  const auto plain = clamped(effects::ModalDamping<>{});
  const auto damped = clamped(effects::ModalDamping<>{0.0, 0.02, 0.0});
  CHECK(integrators::rk4_step_limit(damped) < 0.5 * integrators::rk4_step_limit(plain));
}

TEST_CASE("Damping ratio on every mode, and per mode") {
  check_decrement(effects::ModalDamping<>{0.0, 0.0, zeta}, "ratio on every mode");
  effects::ModalDampingRatios<0, NM> per_mode;
  per_mode.ratios.setConstant(0.3);  // the other modes, heavily damped: they stay at rest anyway
  per_mode.ratios[lowest_mode()] = zeta;
  check_decrement(per_mode, "ratio per mode");
}

TEST_CASE("the body model's own damping ratio (LinkSpec::damping_ratio): the decrement of that ratio") {
  // BodyModelOptions::damping_ratio puts D_aa = diag(2 zeta omega) into the model itself; a scene
  // with no damping effect must then decay at that ratio, with each integrator.
  scenes::LinkSpec spec;
  spec.damping_ratio = zeta;
  const body::FlexibleBodyModel<NM, double> damped = scenes::make_link<NM>(spec);
  CHECK(damped.omega2 == link().omega2);  // the same modes, only D_aa differs
  CHECK(damped.damping[lowest_mode()] == doctest::Approx(2 * zeta * std::sqrt(link().omega2[lowest_mode()])).epsilon(1e-12));
  // The scene's whole damping is the model's (the zero effect adds nothing).
  CHECK(effects::total_modal_damping<0>(clamped(effects::ModalDamping<>{}, damped)) == damped.damping);
  check_decrement(effects::ModalDamping<>{}, "the model's own ratio (no damping effect)", damped);
}

TEST_CASE("Damping effects: the undamped mode keeps its amplitude, the effect only on its body") {
  // ModalDamping<1> on a scene whose only body is 0 does nothing: the mode keeps its amplitude.
  const auto scene = clamped(effects::ModalDamping<1>{0.0, 0.0, zeta});
  using SceneT = std::decay_t<decltype(scene)>;
  const double period = 2 * std::numbers::pi / std::sqrt(link().omega2[lowest_mode()]);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = 1.0;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  CHECK(std::abs(decrement(free_decay(scene, ga, period / 200, 6 * period))) <= 1e-6);
  CHECK(effects::total_modal_damping<0>(scene).norm() == 0.0);
}
