// Must NOT compile: a scene naming two inertia models. tests/CMakeLists.txt runs the compiler on
// this file and expects the scene's static_assert message.
#include <boost/hana/tuple.hpp>

#include "flexcond/system/scene.hpp"

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<0, double> rigid;
  auto scene = system::make_scene(
      boost::hana::make_tuple(rigid), boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{}),
      boost::hana::make_tuple(effects::InertiaModel<body::InertiaCoupling::constant>{},
                              effects::InertiaModel<body::InertiaCoupling::first_order>{}));
  return scene.num_bodies;
}
