#pragma once
// A process-unique number per object, drawn again on copy: caches formed from an object's
// contents (the Gram blocks of the condensation) key on it instead of the object's address,
// which a new object can reuse once the old one is gone.
#include <atomic>
#include <cstdint>

namespace flexcond {

class InstanceId {
 public:
  InstanceId() noexcept : value_(next()) {}
  InstanceId(const InstanceId&) noexcept : value_(next()) {}
  InstanceId& operator=(const InstanceId&) noexcept {
    value_ = next();
    return *this;
  }
  std::uint64_t value() const noexcept { return value_; }

 private:
  static std::uint64_t next() noexcept {
    static std::atomic<std::uint64_t> counter{0};
    return counter.fetch_add(1, std::memory_order_relaxed) + 1;
  }
  std::uint64_t value_;
};

}  // namespace flexcond
