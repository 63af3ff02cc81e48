// Must NOT compile: float bodies with a double joint (Revolute's scalar defaults to double).
// tests/CMakeLists.txt runs the compiler on this file and expects the scene's static_assert message.
#include <boost/hana/tuple.hpp>

#include "flexcond/system/scene.hpp"

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<0, float> rigid;
  auto scene = system::make_scene(boost::hana::make_tuple(rigid, rigid),
                                  boost::hana::make_tuple(joints::Revolute<joints::ground, 0, float>{},
                                                          joints::Revolute<0, 1>{}),
                                  boost::hana::make_tuple());
  return scene.num_bodies;
}
