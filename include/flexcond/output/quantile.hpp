#pragma once
// A quantile of measured times (frame or step wall times): the nearest-rank value of the sorted
// sample at p in [0, 1] (0.5 the median, 1 the worst). For reports after a run, not for the step.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace flexcond::output {

inline double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace flexcond::output
