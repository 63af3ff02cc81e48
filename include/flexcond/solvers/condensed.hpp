#pragma once
// The three acceleration solvers, and a run-time choice among them for set-up code and tests:
//   Conventional<SceneT>        full augmented LU (the seed's baseline),
//   CondensedDense<SceneT>      seed Eq. 1 by dense LU, then Eq. 2,
//   CondensedStructured<SceneT> Eq. 1 by block Cholesky of the Schur complement on the topology.
// The step path uses the policy types directly (integrators take one as a template argument).
#include "flexcond/solvers/condensed_dense.hpp"
#include "flexcond/solvers/condensed_structured.hpp"
#include "flexcond/solvers/conventional.hpp"

namespace flexcond::solvers {

enum class Solver { conventional, condensed_dense, condensed_structured };

inline const char* to_string(Solver s) noexcept {
  switch (s) {
    case Solver::conventional: return "conventional";
    case Solver::condensed_dense: return "condensed_dense";
    case Solver::condensed_structured: return "condensed_structured";
  }
  return "?";
}

/// Calls f(solver_type_tag) with the policy class of s: f(std::type_identity<Conventional<SceneT>>{}).
template <class SceneT, class F>
decltype(auto) with_solver(Solver s, F&& f) {
  switch (s) {
    case Solver::conventional: return f(std::type_identity<Conventional<SceneT>>{});
    case Solver::condensed_dense: return f(std::type_identity<CondensedDense<SceneT>>{});
    default: return f(std::type_identity<CondensedStructured<SceneT>>{});
  }
}

/// Accelerations and multipliers for the state last passed to system::evaluate(), with a solver
/// chosen at run time. Builds the solver's workspace on every call (it allocates): for tests and
/// set-up code; the step keeps one solver object instead.
template <class SceneT>
Status solve(const SceneT& scene, system::SceneData<SceneT>& data, Solver s) {
  return with_solver<SceneT>(s, [&](auto tag) {
    typename decltype(tag)::type solver(scene);
    return solver.solve(scene, data);
  });
}

}  // namespace flexcond::solvers
