// The translation unit a pendulum program compiles (scene, structured solver, generalized-alpha
// step), sized by macros, for scripts/compile_bench.sh: its compile time and peak compiler memory
// versus the body count FC_BODIES and whether the bodies share one mode count (FC_DISTINCT = 0:
// 8 modes each, one body type) or not (FC_DISTINCT = 1: body b keeps 4 + b % 10 modes, up to ten
// body types, each with its own fixed-size blocks). Compiled with -c only; never linked.
#include <boost/hana/tuple.hpp>
#include <utility>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/system/scene.hpp"

#ifndef FC_BODIES
#define FC_BODIES 10
#endif
#ifndef FC_DISTINCT
#define FC_DISTINCT 0
#endif

using namespace flexcond;

namespace {
constexpr int modes_of(std::size_t b) { return FC_DISTINCT ? 4 + static_cast<int>(b % 10) : 8; }

template <std::size_t... B, std::size_t... J>
auto pendulum(std::index_sequence<B...>, std::index_sequence<J...>) {
  return system::make_scene(
      boost::hana::make_tuple(scenes::default_link<modes_of(B)>()...),
      boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}},
                              joints::Revolute<static_cast<int>(J), static_cast<int>(J) + 1>{1, 0, {}}...),
      boost::hana::make_tuple(effects::Gravity{}));
}
}  // namespace

int main() {
  const auto scene = pendulum(std::make_index_sequence<FC_BODIES>{}, std::make_index_sequence<FC_BODIES - 1>{});
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 10; ++i)
    if (ga.step(scene, data, s, 1e-3).status != Status::ok) return 1;
  return 0;
}
