// Must NOT compile: an effect with neither apply(body_terms) nor apply_scene(scene, data, inputs).
// The check is where the effects are applied (system::evaluate); tests/CMakeLists.txt runs the
// compiler on this file and expects that static_assert's message.
#include <boost/hana/tuple.hpp>

#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"

struct NotAnEffect {
  double strength = 1.0;
};

int main() {
  using namespace flexcond;
  body::FlexibleBodyModel<0, double> rigid;
  auto scene = system::make_scene(boost::hana::make_tuple(rigid), boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{}),
                                  boost::hana::make_tuple(NotAnEffect{}));
  system::SceneData<decltype(scene)> data(scene);
  const system::State<decltype(scene)> s = system::initial_state(scene);
  return system::evaluate(scene, data, s.q, s.v) == Status::ok ? 0 : 1;
}
