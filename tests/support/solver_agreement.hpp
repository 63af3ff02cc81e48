#pragma once
// The three solvers on one evaluated state: their largest relative disagreement in v_dot.
#include <doctest/doctest.h>

#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::test {

template <class SceneT>
double solver_disagreement(const SceneT& scene, const system::State<SceneT>& s) {
  system::SceneData<SceneT> data(scene);
  Eigen::VectorXd acc[3];
  int k = 0;
  for (solvers::Solver sv : {solvers::Solver::conventional, solvers::Solver::condensed_dense,
                             solvers::Solver::condensed_structured}) {  // run-time choice: set-up path
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    REQUIRE(solvers::solve(scene, data, sv) == Status::ok);
    acc[k++] = data.v_dot;
  }
  return std::max((acc[1] - acc[0]).norm(), (acc[2] - acc[0]).norm()) / acc[0].norm();
}

}  // namespace flexcond::test
