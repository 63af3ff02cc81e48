#pragma once
// Runs a program's work on a thread with a large stack: the scenes hold fixed-size blocks by value,
// and the 200-link chain, the 64-mode links and the all-mode (120) model outgrow the default 8 MiB.
#include <pthread.h>

#include <cstddef>
#include <cstdio>

namespace flexcond::bench {

/// Calls fn() on a thread with `bytes` of stack and waits for it; false if the thread could not start.
template <class F>
bool run_with_stack(std::size_t bytes, F& fn) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, bytes);
  pthread_t th;
  auto body = [](void* p) -> void* {
    (*static_cast<F*>(p))();
    return nullptr;
  };
  const bool started = pthread_create(&th, &attr, body, &fn) == 0;
  pthread_attr_destroy(&attr);
  if (!started) {
    std::fprintf(stderr, "flexcond: cannot start a thread with a %zu-byte stack\n", bytes);
    return false;
  }
  pthread_join(th, nullptr);
  return true;
}

}  // namespace flexcond::bench
