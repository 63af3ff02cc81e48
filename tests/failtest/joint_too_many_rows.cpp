// Must NOT compile: a user joint with 7 rows (the solvers' joint blocks are at most 6).
// tests/CMakeLists.txt runs the compiler on this file and expects the scene's static_assert message.
#include <boost/hana/tuple.hpp>

#include "flexcond/system/scene.hpp"

struct SevenRows {
  static constexpr int rows = 7, body_i = flexcond::joints::ground, body_j = 0;
  using Scalar = double;
  int node_i = 0, node_j = 0;
  flexcond::joints::GroundAnchor<double> anchor{};
};

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<0, double> rigid;
  auto scene = system::make_scene(boost::hana::make_tuple(rigid), boost::hana::make_tuple(SevenRows{}),
                                  boost::hana::make_tuple());
  return scene.num_bodies;
}
