#pragma once
// The three solvers on one evaluated state: their largest relative disagreement in v_dot.
#include <doctest/doctest.h>

#include <memory>

#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"
#include "support/solver_list.hpp"

namespace flexcond::test {

/// F: the condensed solvers' form.
template <solvers::CondensationForm F = solvers::CondensationForm::automatic, class SceneT>
double solver_disagreement(const SceneT& scene, const system::State<SceneT>& s) {
  system::SceneData<SceneT> data(scene);
  Eigen::VectorXd acc[3];
  int k = 0;
  for_each_solver<SceneT, F>([&](auto tag) {
    const auto solver = std::make_unique<typename decltype(tag)::type>(scene);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    REQUIRE(solver->solve(scene, data) == Status::ok);
    acc[k++] = data.v_dot;
  });
  return std::max((acc[1] - acc[0]).norm(), (acc[2] - acc[0]).norm()) / acc[0].norm();
}

}  // namespace flexcond::test
