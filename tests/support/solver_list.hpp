#pragma once
// Runs f(std::type_identity<Solver>{}) for each of the three solver policies of a scene, so one
// test body checks conventional, condensed dense and condensed structured alike (the condensed
// ones in the form F).
#include <type_traits>

#include "flexcond/solvers/condensed.hpp"

namespace flexcond::test {

template <class SceneT, solvers::CondensationForm F = solvers::CondensationForm::automatic, class Fn>
void for_each_solver(Fn&& f) {
  f(std::type_identity<solvers::Conventional<SceneT>>{});
  f(std::type_identity<solvers::CondensedDense<SceneT, F>>{});
  f(std::type_identity<solvers::CondensedStructured<SceneT, F>>{});
}

}  // namespace flexcond::test
