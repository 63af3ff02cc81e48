// The accuracy study's runs of the single flexible pendulum (flexcond/study/pendulum_study.hpp),
// compiled once for the study program (bench/accuracy_vs_time.cpp) and the advisor's test.
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study {
RunResult run_single_pendulum(const RunConfig& c) { return detail::run_chain_modes<1>(c); }
}  // namespace flexcond::study
