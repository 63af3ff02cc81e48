#pragma once
// The consumer's scene, included by every file: three links of 4 modes, steps compiled once.
#include <cstdio>
#include <string_view>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"

using DeployScene = flexcond::scenes::PendulumChain<3, 4>;
FLEXCOND_EXTERN_INTEGRATORS(DeployScene)

/// 200 generalized-alpha steps of 1 ms from the horizontal release of links `length` long;
/// prints the last tip.
inline int run_deploy(const char* who, const flexcond::body::FlexibleBodyModel<4, double>& link, double length) {
  using namespace flexcond;
  const DeployScene scene = scenes::make_pendulum_chain<3, 4>(link);
  system::SceneData<DeployScene> data(scene);
  system::State<DeployScene> s = scenes::chain_initial_state(scene, length);
  integrators::GeneralizedAlpha<DeployScene> ga(scene);
  for (int i = 0; i < 200; ++i)
    if (const Status st = ga.step(scene, data, s, 1e-3).status; st != Status::ok) {
      const std::string_view name = to_string(st);
      std::fprintf(stderr, "%s: step %d: %.*s\n", who, i, static_cast<int>(name.size()), name.data());
      return 1;
    }
  const Vector3d tip = system::read_node<2>(scene, s, ga.accelerations_at_end(), 1).position;
  std::printf("%s tip %.17g %.17g\n", who, tip.x(), tip.y());
  return 0;
}
