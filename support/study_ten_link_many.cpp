// The ten-link runs of the accuracy study with 16, 32 and all 120 modes (support/study_ten_link.cpp
// takes the others).
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study::detail {
RunResult run_ten_link_many_modes(const RunConfig& c, bool& found) {
  return run_chain_modes_in<10, 16, 32, full_modes>(c, found);
}
}  // namespace flexcond::study::detail
