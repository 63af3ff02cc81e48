#pragma once
// "The caller's state is untouched": t, q and v compared bit for bit. A failed step that writes NaN
// (or -0.0 over +0.0) must not pass; NaN entries compare equal only if their bits are identical.
#include <doctest/doctest.h>

#include <cstring>

#include "flexcond/system/state.hpp"

namespace flexcond::test {

/// True if a and b hold the same bytes (the same object representation, padding-free scalars).
template <class T>
bool same_bits(const T& a, const T& b) noexcept {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// Bitwise equality of t, q, v (fixed-size Eigen vectors store their coefficients inline).
template <class SceneT>
bool untouched(const system::State<SceneT>& before, const system::State<SceneT>& after) noexcept {
  using Scalar = typename SceneT::Scalar;
  return same_bits(before.t, after.t) &&
         std::memcmp(before.q.data(), after.q.data(), sizeof(Scalar) * before.q.size()) == 0 &&
         std::memcmp(before.v.data(), after.v.data(), sizeof(Scalar) * before.v.size()) == 0;
}

/// CHECKs t, q and v separately so a failure names the part that changed.
template <class SceneT>
void check_untouched(const system::State<SceneT>& before, const system::State<SceneT>& after) {
  using Scalar = typename SceneT::Scalar;
  CHECK_MESSAGE(same_bits(before.t, after.t), "t changed: " << before.t << " -> " << after.t);
  CHECK_MESSAGE(std::memcmp(before.q.data(), after.q.data(), sizeof(Scalar) * before.q.size()) == 0,
                "q changed (bitwise)");
  CHECK_MESSAGE(std::memcmp(before.v.data(), after.v.data(), sizeof(Scalar) * before.v.size()) == 0,
                "v changed (bitwise)");
}

}  // namespace flexcond::test
