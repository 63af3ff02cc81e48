#pragma once
// Runs f(std::type_identity<Solver>{}) for each of the three solver policies of a scene, so one
// test body checks conventional, condensed dense and condensed structured alike.
#include <type_traits>

#include "flexcond/solvers/condensed.hpp"

namespace flexcond::test {

template <class SceneT, class F>
void for_each_solver(F&& f) {
  f(std::type_identity<solvers::Conventional<SceneT>>{});
  f(std::type_identity<solvers::CondensedDense<SceneT>>{});
  f(std::type_identity<solvers::CondensedStructured<SceneT>>{});
}

}  // namespace flexcond::test
