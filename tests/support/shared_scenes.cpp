// The integrators of the ten-link chains and the rigid single pendulum, once for every test
// program (tests/support/shared_scenes.hpp).
#include "support/shared_scenes.hpp"

FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<10, 4>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<10, 8>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 0>)
