// A user's file, as a new user writes it: a three-body spatial arm (4 modes per body: an
// aluminium arm on a revolute joint to ground, a steel link on a spherical joint, a third link on
// a revolute joint), its links built by the set-up wing, gravity and a generalized-alpha loop.
// scripts/compile_bench.sh compiles it alone (-c) with and without the precompiled kernels; the
// set-up headers only declare (flexcond::setup), so this file compiles no FE or eigen-solver code.
#include <boost/hana/tuple.hpp>
#include <cstdio>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/system/scene.hpp"
#include "flexcond/system/sensors.hpp"

using namespace flexcond;

int main() {
  scenes::LinkSpec arm;
  arm.length = 0.8;
  arm.elements = 10;
  arm.material = fem::Material::from_poisson(7.0e10, 0.33, 2700.0);
  scenes::LinkSpec link;
  link.length = 0.6;
  link.elements = 8;
  const auto scene = system::make_scene(
      boost::hana::make_tuple(scenes::make_link<4>(arm), scenes::make_link<4>(link), scenes::make_link<4>(link)),
      boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}}, joints::Spherical<0, 1>{1, 0, {}},
                              joints::Revolute<1, 2>{1, 0, {}}),
      boost::hana::make_tuple(effects::Gravity{}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = system::initial_state(scene);
  s.position(1) = Vector3d(0.8, 0.0, 0.0);
  s.position(2) = Vector3d(1.4, 0.0, 0.0);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 1000; ++i)
    if (ga.step(scene, data, s, 1e-3).status != Status::ok) return 1;
  const Vector3d tip = system::read_node<2>(scene, s, s.v, 1).position;
  std::printf("tip after 1 s: %.4f %.4f %.4f m\n", tip.x(), tip.y(), tip.z());
  return 0;
}
