// The smallest complete program: the ten-link flexible pendulum, 8 modes a link, one second at
// the real-time step of 1 ms. README.md shows it whole.
#include <cstdio>
#include <string>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"

using namespace flexcond;

int main() {
  const body::FlexibleBodyModel<8, double> link = scenes::default_link<8>();  // 1 m steel beam, 8 ECB modes
  const auto scene = scenes::make_pendulum_chain<10, 8>(link);                // pinned chain, gravity along -y
  using Scene = std::decay_t<decltype(scene)>;
  system::SceneData<Scene> data(scene);                                       // the evaluation's workspace
  system::State<Scene> state = scenes::chain_initial_state(scene);            // straight, horizontal, at rest
  integrators::GeneralizedAlpha<Scene> integrator(scene);
  for (int i = 0; i < 1000; ++i) {
    const integrators::StepReport r = integrator.step(scene, data, state, 1e-3);  // no allocation, no throw
    if (r.status != Status::ok) {
      std::printf("step %d: %s\n", i, std::string(to_string(r.status)).c_str());
      return 1;
    }
  }
  const Vector3d tip = system::read_node<9>(scene, state, integrator.accelerations_at_end(), 1).position;
  std::printf("t = %.3f s: tip of link 10 at (%.6f, %.6f) m\n", state.t, tip.x(), tip.y());
  return 0;
}
