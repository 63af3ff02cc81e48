// Must NOT compile: geometric stiffening on a scene whose inertia model drops the elastic
// quadratic velocity terms (the centrifugal softening K_G balances). tests/CMakeLists.txt runs
// the compiler on this file and expects the effect's static_assert message.
#include <boost/hana/tuple.hpp>

#include "flexcond/effects/geometric_stiffening.hpp"
#include "flexcond/effects/inertia_coupling.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<1, double> link;
  const auto scene = system::make_scene(
      boost::hana::make_tuple(link), boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{}),
      boost::hana::make_tuple(effects::make_geometric_stiffening<0>(body::ModalGeometricStiffness<1, double>{}),
                              effects::InertiaModel<body::InertiaCoupling::full, false>{}));
  system::SceneData<std::decay_t<decltype(scene)>> data(scene);
  const auto s = system::initial_state(scene);
  return system::evaluate(scene, data, s.q, s.v) == Status::ok ? 0 : 1;
}
