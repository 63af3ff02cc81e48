// The accuracy study's runs of the single flexible pendulum (flexcond/study/pendulum_study.hpp),
// compiled once for the study program (bench/accuracy_vs_time.cpp) and the test programs, which
// also take the single pendulum's integrators from here (tests/support/shared_scenes.hpp).
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study {
RunResult run_single_pendulum(const RunConfig& c) { return detail::run_chain_modes<1>(c); }

template <int NM>
using SinglePendulum = decltype(scenes::make_pendulum_chain<1, NM>(std::declval<const body::FlexibleBodyModel<NM, double>&>()));
}  // namespace flexcond::study

FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::study::SinglePendulum<1>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::study::SinglePendulum<2>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::study::SinglePendulum<4>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::study::SinglePendulum<8>)
FLEXCOND_INSTANTIATE_INTEGRATORS(flexcond::study::SinglePendulum<16>)
