// Conservation laws of the undamped FFR equations: energy of the ten-link chain under gravity,
// and linear and angular momentum of a free, spinning flexible body without gravity.
#include <doctest/doctest.h>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/energy.hpp"
#include "support/runs.hpp"

using namespace flexcond;

TEST_CASE("energy: ten-link flexible chain, no damping, RK4 h = 1e-4, 0.5 s") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  // Projection is off: it is not energy-neutral, and the exact equations need no help here.
  typename integrators::RK4<SceneT>::Options opt;
  opt.project = false;
  integrators::RK4<SceneT> rk4(scene, opt);
  const test::EnergyDrift e = test::energy_drift(scene, s, 5000, 50,
                                                 [&](system::State<SceneT>& x) { return rk4.step(scene, data, x, 1e-4); });
  const double max_drift = e.drift(), kin_max = e.kin_max;
  // Released at rest with V = 0, so E = 0: drift is measured against the energy exchanged, the
  // peak kinetic energy (~ m g L * 50 for ten falling links).
  MESSAGE("energy drift / peak kinetic energy = " << max_drift / kin_max << " (peak T = " << kin_max << " J)");
  CHECK(kin_max > 100.0);
  // Measured 3.9e-11: RK4's O(h^4) energy error at h omega_max ~ 0.1; the bound leaves 25x for other
  // compilers and flags. A missing term of the equations of motion shows up at 1e-4 and above.
  CHECK(max_drift / kin_max < 1e-9);
}

TEST_CASE("momentum: a free spinning flexible body without gravity keeps P and L") {
  // Two modes (the first bending pair): the free body's fastest coupled frequency is ~650 rad/s,
  // so RK4 at h = 1e-5 (h omega = 6.5e-3) has per-step errors ~1e-13 and the check sees the
  // equations, not the integrator. (With 8 modes the free-free coupling reaches 1.3e4 rad/s and
  // RK4 needs h < 1e-6 for the same margin.)
  constexpr int NM = 2;
  namespace hana = boost::hana;
  const auto scene = system::make_scene(hana::make_tuple(scenes::make_link<NM>({})), hana::make_tuple(),
                                        hana::make_tuple());
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = system::initial_state(scene);
  s.v.segment<3>(0) = Vector3d(0.3, -0.2, 0.1);
  s.v.segment<3>(3) = Vector3d(0.5, 2.0, 7.0);  // tumbling spin, mostly about z
  s.q[7] = 0.005;                                // deformed ...
  s.v[7] = 0.3;                                  // ... and vibrating
  integrators::RK4<SceneT> rk4(scene);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  Vector3d P0, L0, P, L;
  system::momentum(scene, data, s.v, P0, L0);
  const double e0 = system::energy(scene, data, s.q, s.v).total();
  for (int i = 0; i < 5000; ++i) REQUIRE(rk4.step(scene, data, s, 1e-5).status == Status::ok);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  system::momentum(scene, data, s.v, P, L);
  MESSAGE("relative change after 0.05 s: P " << (P - P0).norm() / P0.norm() << ", L " << (L - L0).norm() / L0.norm());
  CHECK((P - P0).norm() <= 1e-9 * P0.norm());
  CHECK((L - L0).norm() <= 1e-9 * L0.norm());
  CHECK(std::abs(system::energy(scene, data, s.q, s.v).total() - e0) <= 1e-9 * e0);
}
