// The closed-loop arm's integrators (flexcond/scenes/closed_loop_arm.hpp), compiled once for the
// example (examples/closed_loop_arm.cpp), the test (tests/integrators/test_closed_loop.cpp) and the
// latency bench (bench/step_latency.cpp).
#include "flexcond/scenes/closed_loop_arm.hpp"

FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::ClosedLoopArm)
