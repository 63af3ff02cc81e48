#pragma once
// Explicit instantiation of the three integrators for one scene type (and solver), for a program
// that steps the same scene from several translation units. Compiling a step instantiates the
// whole per-scene tree below it (evaluation, condensation, solver, projection: with g++ -O2, about
// 17 s for the ten-link chain's first integrator in a unit, a few seconds for the other two); with
// these, one unit pays for it and the others compile only the declarations:
//
//   // my_scene.hpp, included by every unit
//   using MyScene = decltype(make_my_scene(...));
//   FLEXCOND_EXTERN_INTEGRATORS(MyScene)
//   // my_scene_instances.cpp, one unit of the program
//   FLEXCOND_INSTANTIATE_INTEGRATORS(MyScene)
//
// A second argument names the solver (default: solvers::CondensedStructured). Use both macros at
// global scope, with the same compile flags in every unit (NDEBUG included).
#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"

#define FLEXCOND_INTEGRATORS_INSTANTIATION_(keyword, ...)                  \
  keyword template class ::flexcond::integrators::RK4<__VA_ARGS__>;             \
  keyword template class ::flexcond::integrators::DormandPrince45<__VA_ARGS__>; \
  keyword template class ::flexcond::integrators::GeneralizedAlpha<__VA_ARGS__>;

/// Declares RK4, DormandPrince45 and GeneralizedAlpha for (SceneT [, Solver]) as instantiated elsewhere.
#define FLEXCOND_EXTERN_INTEGRATORS(...) FLEXCOND_INTEGRATORS_INSTANTIATION_(extern, __VA_ARGS__)
/// Instantiates them here (one unit of the program).
#define FLEXCOND_INSTANTIATE_INTEGRATORS(...) FLEXCOND_INTEGRATORS_INSTANTIATION_(, __VA_ARGS__)
