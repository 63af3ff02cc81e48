#pragma once
// Compile-time loop over 0..N-1: f receives std::integral_constant<int, I>, so I can index
// heterogeneous tuples (hana::at_c<I>) and fixed-size blocks.
#include <type_traits>
#include <utility>

namespace flexcond {

template <int N, class F>
constexpr void static_for(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }(
      std::make_integer_sequence<int, N>{});
}

}  // namespace flexcond
