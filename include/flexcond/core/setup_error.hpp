#pragma once
// Errors of set-up code (constructing scenes and integrators, never the step): an exception with
// a clear message where exceptions are enabled; in a -fno-exceptions build (embedded targets)
// the message goes to stderr and the program aborts, as a failed precondition would.
#include <cstdio>
#include <cstdlib>
#if defined(__cpp_exceptions)
#include <stdexcept>
#include <string>
#endif

namespace flexcond {

[[noreturn]] inline void setup_error(const char* message) {
#if defined(__cpp_exceptions)
  throw std::invalid_argument(message);
#else
  std::fputs(message, stderr);
  std::fputc('\n', stderr);
  std::abort();
#endif
}

}  // namespace flexcond
