#pragma once
// A scene that must fail to condense: a copy of `scene` whose body b has its mass made negative
// (M_rr = -m I). The links of a chain share one model, so body b gets a model of its own.
#include <boost/hana/at.hpp>

#include "flexcond/body/shared_model.hpp"

namespace flexcond::test {

template <int b, class SceneT>
SceneT with_negative_mass(const SceneT& scene) {
  SceneT bad = scene;
  auto negative = body::model_of(boost::hana::at_c<b>(bad.bodies));
  negative.mass = -negative.mass;
  boost::hana::at_c<b>(bad.bodies) = body::share(negative);
  return bad;
}

}  // namespace flexcond::test
