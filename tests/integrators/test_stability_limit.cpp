// RK4's stability limit (integrators/stability_limit.hpp) on damped bodies: the default 8-mode
// link free, pinned at node 0 by a revolute joint and clamped there by a fixed joint, each with
// Rayleigh stiffness damping and with 5 % modal damping. Where the reference frame moves, damping
// acts through the modal mass the frame leaves (S = I - M_ya^T M_yy^-1 M_ya when free), not on
// the clamped modes, so a limit from the clamped damping ratios was up to 5x too long. Checked
// for each body and damping:
//   - 0.99 x the reported limit runs 20 000 steps without growth, 1.01 x is refused with
//     step_unstable and the state untouched;
//   - the measured limit (bisection on the growth of a small modal disturbance, the check off)
//     is at or above the reported one (the bound is safe) and within a stated factor of it;
//   - the old limit lies above the measured one on the free and pinned links (the cases it got
//     wrong).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "flexcond/effects/damping.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "support/check_untouched.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

constexpr int NM = 8;
using Link = body::FlexibleBodyModel<NM, double>;

const Link& link() {
  static const Link l = scenes::default_link<NM>();
  return l;
}

auto pinned(const effects::ModalDamping<>& d) {
  return system::make_scene(hana::make_tuple(link()), hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}}),
                            hana::make_tuple(d));
}
auto clamped(const effects::ModalDamping<>& d) {
  return system::make_scene(hana::make_tuple(link()), hana::make_tuple(joints::Fixed<joints::ground, 0>{0, 0, {}}),
                            hana::make_tuple(d));
}
auto free_body(const effects::ModalDamping<>& d) {
  return system::make_scene(hana::make_tuple(link()), hana::make_tuple(), hana::make_tuple(d));
}

/// The limit of the previous bound: the clamped damping ratios D_ii / (2 omega_i), with the
/// free-reference omega_max.
double clamped_ratio_limit(const Link& m, const Link::ModalVector& d) {
  double zeta = 0.0;
  for (int i = 0; i < NM; ++i) zeta = std::max(zeta, d[i] / (2.0 * std::sqrt(m.omega2[i])));
  const double w = m.max_frequency, lambda = zeta > 1.0 ? w * (zeta + std::sqrt(zeta * zeta - 1.0)) : w;
  return (zeta <= 0.3 ? 2.78 : 2.61) / lambda;
}

/// Every modal coordinate and rate disturbed by 1e-6 (m, m/s in the orthonormal modes), at rest
/// otherwise; node 0 does not move in the clamped-interface modes, so the pin stays assembled.
template <class SceneT>
system::State<SceneT> disturbed(const SceneT& scene) {
  system::State<SceneT> s = system::initial_state(scene);
  s.template modes<0>().setConstant(1e-6);
  s.v.template segment<NM>(6).setConstant(1e-6);
  return s;
}

/// Largest |a_i| over `steps` RK4 steps of h with the stability check off (infinite on a failed
/// step).
template <class SceneT>
double max_modal_amplitude(const SceneT& scene, double h, int steps) {
  typename integrators::RK4<SceneT>::Options opt;
  opt.check_stability = false;
  integrators::RK4<SceneT> rk(scene, opt);
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = disturbed(scene);
  double amax = 0.0;
  for (int i = 0; i < steps; ++i) {
    if (rk.step(scene, data, s, h).status != Status::ok || !s.q.allFinite()) return INFINITY;
    amax = std::max(amax, s.template modes<0>().cwiseAbs().maxCoeff());
    if (amax > 1e-3) return amax;  // grown a thousandfold: unstable, no need to go on
  }
  return amax;
}

/// The measured limit: the step where 4000 steps first grow the disturbance tenfold, by bisection
/// to 0.2 % (near the limit the growth per step is about 1 + c (h / h_limit - 1), c ~ 1, so 4000
/// steps resolve some 0.1 %).
template <class SceneT>
double measured_limit(const SceneT& scene, double guess) {
  auto grows = [&](double h) { return max_modal_amplitude(scene, h, 4000) > 1e-5; };
  double lo = 0.5 * guess, hi = 2.0 * guess;
  while (grows(lo)) lo *= 0.5;
  while (!grows(hi)) hi *= 2.0;
  while (hi - lo > 2e-3 * lo) {
    const double mid = 0.5 * (lo + hi);
    (grows(mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

template <class SceneT>
void check_limit(const SceneT& scene, const std::string& what, double max_conservatism) {
  const bool clamped_body = what.rfind("clamped", 0) == 0;
  CAPTURE(what);
  integrators::RK4<SceneT> rk(scene);
  const double h_limit = rk.step_limit();
  const double h_measured = measured_limit(scene, h_limit);
  const double h_old = clamped_ratio_limit(link(), effects::total_modal_damping<0>(scene));
  MESSAGE(what << ": reported limit " << h_limit * 1e3 << " ms, measured " << h_measured * 1e3 << " ms (ratio "
               << h_measured / h_limit << "), clamped-ratio bound " << h_old * 1e3 << " ms");
  CHECK(h_limit <= h_measured);                     // safe
  CHECK(h_measured <= max_conservatism * h_limit);  // and not far from the truth
  if (!clamped_body) CHECK(h_old > h_measured);     // the old bound accepted unstable steps here

  // 0.99 x: 20 000 steps, the disturbance does not grow (it decays: every mode is damped).
  CHECK(max_modal_amplitude(scene, 0.99 * h_limit, 20000) <= 1e-5);
  // 1.01 x: refused, state untouched.
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = disturbed(scene);
  const system::State<SceneT> s0 = s;
  CHECK(rk.step(scene, data, s, 1.01 * h_limit).status == Status::step_unstable);
  test::check_untouched(s0, s);
  CHECK(rk.step(scene, data, s, 0.99 * h_limit).status == Status::ok);
}

/// Stiffness-proportional damping giving 2 % at the link's lowest mode: beta = 2 zeta / omega_1,
/// so the highest mode is heavily overdamped in the clamped basis.
effects::ModalDamping<> rayleigh() {
  return {0.0, 2.0 * 0.02 / std::sqrt(link().omega2.minCoeff()), 0.0};
}
effects::ModalDamping<> five_percent() { return {0.0, 0.0, 0.05}; }

}  // namespace

// The factors bound the measured h_measured / h_limit (the bisection resolves 0.2 %):
//   free     1.059 (Rayleigh), 1.053 (5 %): the trace bound and the 2.61 of the worst angle;
//   pinned   1.134, 1.276: the revolute's axis is treated as free (spherical);
//   clamped  1.340, 1.053: with Rayleigh beta the top modes sit at a ratio near 0.7, where the
//            bound for real eigenvalues (2.78 / mu) binds although none is real.
TEST_CASE("RK4 stability limit: a damped pinned link (Rayleigh beta, 5 % modal)") {
  check_limit(pinned(rayleigh()), "pinned, Rayleigh beta 2 % at mode 1", 1.35);
  check_limit(pinned(five_percent()), "pinned, 5 % modal", 1.35);
}

TEST_CASE("RK4 stability limit: a damped clamped link (Rayleigh beta, 5 % modal)") {
  check_limit(clamped(rayleigh()), "clamped, Rayleigh beta 2 % at mode 1", 1.4);
  check_limit(clamped(five_percent()), "clamped, 5 % modal", 1.1);
}

TEST_CASE("RK4 stability limit: a damped free link (Rayleigh beta, 5 % modal)") {
  check_limit(free_body(rayleigh()), "free, Rayleigh beta 2 % at mode 1", 1.1);
  check_limit(free_body(five_percent()), "free, 5 % modal", 1.1);
}
