// The ten-body pendulum step as an embedded target compiles it: run-time headers only
// (FLEXCOND_RUNTIME_ONLY makes every set-up header an #error), -fno-exceptions, -fno-rtti.
// Runs 200 generalized-alpha steps of 1 ms with each solver and checks the status and a finite,
// moving state; the link models come from the separately compiled set-up unit.
#include <cstdio>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"

#if defined(__cpp_exceptions) || defined(__GXX_RTTI)
#error "this unit must be compiled with -fno-exceptions -fno-rtti"
#endif

using namespace flexcond;

template <template <class, class> class Integrator, class Solver, class SceneT>
bool run(const SceneT& scene, const char* name, double h) {
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  Integrator<SceneT, Solver> integrator(scene);
  for (int i = 0; i < 200; ++i) {
    const integrators::StepReport r = integrator.step(scene, data, s, h);
    if (r.status != Status::ok) {
      std::printf("%s: step %d: %s\n", name, i, to_string(r.status).data());
      return false;
    }
  }
  const bool moved = s.position(9).y() < -1e-3;  // free fall: 0.2 s -> -0.2 m, 0.02 s -> -2e-3 m
  std::printf("%s: 200 steps ok, tip frame y %.6f\n", name, s.position(9).y());
  return s.q.allFinite() && moved;
}

int main() {
  const auto scene = scenes::make_pendulum_chain<10, 8>(scenes::default_link<8>());
  using Scene = std::decay_t<decltype(scene)>;
  bool ok = run<integrators::GeneralizedAlpha, solvers::CondensedStructured<Scene>>(scene, "genalpha structured", 1e-3);
  ok = run<integrators::GeneralizedAlpha, solvers::CondensedDense<Scene>>(scene, "genalpha dense", 1e-3) && ok;
  ok = run<integrators::GeneralizedAlpha, solvers::Conventional<Scene>>(scene, "genalpha conventional", 1e-3) && ok;
  ok = run<integrators::RK4, solvers::CondensedStructured<Scene>>(scene, "rk4 structured", 1e-4) && ok;
  std::printf("%s\n", ok ? "runtime wing: ok" : "runtime wing: FAILED");
  return ok ? 0 : 1;
}
