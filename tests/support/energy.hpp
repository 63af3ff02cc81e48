#pragma once
// Total mechanical energy of a scene at a state (evaluates the scene first).
#include <doctest/doctest.h>

#include "flexcond/system/energy.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::test {

/// E = T + V_strain + V_effects at s; the kinetic part goes to *kinetic if given.
template <class SceneT>
double total_energy(const SceneT& scene, system::SceneData<SceneT>& data, const system::State<SceneT>& s,
                    double* kinetic = nullptr) {
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  const system::Energy e = system::energy(scene, data, s.q, s.v);
  if (kinetic) *kinetic = e.kinetic;
  return e.total();
}

}  // namespace flexcond::test
