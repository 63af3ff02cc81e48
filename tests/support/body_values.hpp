#pragma once
// Two body models (FlexibleBodyModel<NM> or ReducedBody, in any combination) compared value for
// value, bit for bit, in the order of body::for_each_body_field.
#include <cstring>
#include <vector>

#include "flexcond/body/body_values.hpp"

namespace flexcond::test {

template <class A, class B>
bool same_body_values(const A& a, const B& b) {
  if (static_cast<int>(a.nm) != static_cast<int>(b.nm) || a.nodes.size() != b.nodes.size()) return false;
  std::vector<double> va, vb;
  body::for_each_body_field(a, [&](const char*, const double* p, int n) { va.insert(va.end(), p, p + n); });
  body::for_each_body_field(b, [&](const char*, const double* p, int n) { vb.insert(vb.end(), p, p + n); });
  return va.size() == vb.size() && std::memcmp(va.data(), vb.data(), sizeof(double) * va.size()) == 0;
}

}  // namespace flexcond::test
