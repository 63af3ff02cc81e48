// Limits with exact answers: the rigid (NM = 0) pendulum's large-amplitude period, and the
// static deflection of a damped flexible cantilever under gravity.
#include <doctest/doctest.h>

#include <cmath>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "support/elliptic.hpp"

using namespace flexcond;

using test::elliptic_k;

TEST_CASE("rigid limit: NM = 0 pendulum released from horizontal has the elliptic-integral period") {
  const body::FlexibleBodyModel<0, double> link = scenes::make_link<0>({});
  const auto scene = scenes::make_pendulum_chain<1, 0>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::RK4<SceneT> rk4(scene);
  // Compound pendulum: T = 4 sqrt(I_O / (m g d)) K(sin(theta0 / 2)), theta0 = 90 deg from the
  // hanging position; I_O and m d from the link's own inertia invariants.
  const double I_O = link.J0(2, 2), m_d = link.first_moment.norm(), g = 9.81;
  const double T = 4.0 * std::sqrt(I_O / (m_d * g)) * elliptic_k(std::sin(M_PI / 4));
  const double h = 1e-4;
  double w_prev = 0.0, half_period = -1.0;
  for (int i = 1; i < 30000 && half_period < 0.0; ++i) {
    REQUIRE(rk4.step(scene, data, s, h).status == Status::ok);
    const double w = s.v[5];
    // The swing ends (omega back to zero) at T / 2; interpolate the crossing linearly.
    if (s.t > 0.1 && w_prev < 0.0 && w >= 0.0) half_period = s.t - h * w / (w - w_prev);
    w_prev = w;
  }
  REQUIRE(half_period > 0.0);
  MESSAGE("period: simulated " << 2 * half_period << " s, exact " << T << " s");
  // RK4 error (h omega)^4 ~ 1e-13 per step and the O(h^2 omega_dot) interpolation error ~1e-8
  // are both far below the 1e-6 bound.
  CHECK(std::abs(2.0 * half_period / T - 1.0) < 1e-6);
}

TEST_CASE("static limit: damped flexible cantilever under gravity settles to rho A g L^4 / (8 E I)") {
  constexpr int NM = 8;
  scenes::LinkSpec spec;
  spec.damping_ratio = 0.7;
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>(spec);
  namespace hana = boost::hana;
  const auto scene = system::make_scene(hana::make_tuple(link), hana::make_tuple(joints::Fixed<joints::ground, 0>{0, 0, {}}),
                                        hana::make_tuple(effects::Gravity{}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = system::initial_state(scene);
  integrators::RK4<SceneT> rk4(scene);
  for (int i = 0; i < 5000; ++i) REQUIRE(rk4.step(scene, data, s, 1e-4).status == Status::ok);
  const Eigen::Matrix<double, NM, 1> a = s.q.segment<NM>(7);
  const double tip_y = (link.nodes[1].Phi * a).y();
  const double EI = spec.material.E * spec.section.I_z;
  const double exact = -spec.material.rho * spec.section.A * 9.81 / (8.0 * EI);
  MESSAGE("tip deflection " << tip_y << " m, exact " << exact << " m");
  // 0.5 s is ~35 time constants of the slowest mode at zeta = 0.7; what remains is the static
  // truncation of 8 ECB modes (the brief's bound: 0.5 %).
  CHECK(std::abs(tip_y / exact - 1.0) < 5e-3);
  CHECK(s.v.norm() < 1e-6);
}
