#pragma once
// The pendulum chains many test programs step. Their integrators (RK4, Dormand-Prince,
// generalized-alpha with the structured solver) are compiled once for the whole suite, in
// support/shared_scenes.cpp and, for the single pendulum of the accuracy study, in
// support/study_single.cpp; every test group not labelled quick includes this header first
// (tests/CMakeLists.txt), so it compiles none of these scenes' steps itself (test_shared_steps).
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

// support/shared_scenes.cpp
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<10, 4>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<10, 8>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 0>)
// support/study_single.cpp
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 1>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 2>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 4>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 8>)
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::PendulumChain<1, 16>)
