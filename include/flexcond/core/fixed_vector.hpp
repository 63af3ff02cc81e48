#pragma once
// A vector of at most N elements stored in place: what a run-time structure uses where its element
// count is known only at set-up but bounded, so the structure never touches the heap and copies
// without allocating (a body model's attachment nodes).
#include <array>
#include <cassert>
#include <cstddef>

namespace flexcond {

template <class T, int N>
class FixedVector {
  static_assert(N > 0, "flexcond: FixedVector needs a capacity of at least one element");

 public:
  static constexpr int capacity = N;

  /// Appends v; false (and nothing changed) when the capacity is used up.
  bool push_back(const T& v) noexcept {
    if (size_ == N) return false;
    items_[size_++] = v;
    return true;
  }
  std::size_t size() const noexcept { return size_; }
  bool empty() const noexcept { return size_ == 0; }
  T& operator[](std::size_t i) noexcept {
    assert(i < size_ && "flexcond: FixedVector index out of range");
    return items_[i];
  }
  const T& operator[](std::size_t i) const noexcept {
    assert(i < size_ && "flexcond: FixedVector index out of range");
    return items_[i];
  }
  T* begin() noexcept { return items_.data(); }
  T* end() noexcept { return items_.data() + size_; }
  const T* begin() const noexcept { return items_.data(); }
  const T* end() const noexcept { return items_.data() + size_; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace flexcond
