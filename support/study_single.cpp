// The accuracy study's runs of the single flexible pendulum (flexcond/study/pendulum_study.hpp),
// compiled once for the study program (bench/accuracy_vs_time.cpp) and the test programs, which
// also take the single pendulum's integrators from here (tests/support/shared_scenes.hpp).
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study {
RunResult run_single_pendulum(const RunConfig& c) { return detail::run_chain_modes<1>(c); }
}  // namespace flexcond::study

FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 1>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 2>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 4>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 8>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::scenes::PendulumChain<1, 16>)
