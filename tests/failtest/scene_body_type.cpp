// Must NOT compile: a scene's body is neither a body::FlexibleBodyModel nor a body::SharedModel.
// tests/CMakeLists.txt runs the compiler on this file and expects the scene's static_assert message.
#include <boost/hana/tuple.hpp>

#include "flexcond/system/scene.hpp"

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<0, double> rigid;
  auto scene = system::make_scene(boost::hana::make_tuple(rigid, 3.0), boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{}),
                                  boost::hana::make_tuple());
  return scene.num_bodies;
}
