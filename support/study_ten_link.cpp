// The accuracy study's runs of the ten-link pendulum (flexcond/study/pendulum_study.hpp),
// compiled once for the study program (bench/accuracy_vs_time.cpp): 1 to 8 modes here, 16 modes
// and more in support/study_ten_link_many.cpp (in one unit it took over 3 GB to compile).
#include "flexcond/study/pendulum_runs.hpp"

namespace flexcond::study {
namespace detail {
RunResult run_ten_link_many_modes(const RunConfig& c, bool& found);  // study_ten_link_many.cpp
}  // namespace detail

RunResult run_ten_link_pendulum(const RunConfig& c) {
  bool found = false;
  RunResult out = detail::run_chain_modes_in<10, 1, 2, 4, 8>(c, found);
  if (!found) out = detail::run_ten_link_many_modes(c, found);
  if (!found) detail::modes_not_compiled(c);
  return out;
}
}  // namespace flexcond::study
