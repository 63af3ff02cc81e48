#pragma once
// Exact large-amplitude pendulum period: the complete elliptic integral of the first kind.
#include <cmath>

namespace flexcond::test {

/// K(k) by the arithmetic-geometric mean.
inline double elliptic_k(double k) {
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 40; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return M_PI / (2.0 * a);
}

}  // namespace flexcond::test
