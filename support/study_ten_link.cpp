// The accuracy study's runs of the ten-link pendulum (flexcond/study/pendulum_study.hpp),
// compiled once for the study program (bench/accuracy_vs_time.cpp).
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study {
RunResult run_ten_link_pendulum(const RunConfig& c) { return detail::run_chain_modes<10>(c); }
}  // namespace flexcond::study
