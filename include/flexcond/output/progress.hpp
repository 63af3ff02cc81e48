#pragma once
// Progress of a long run on one line (simulated time, wall time, time left), redrawn at most
// five times a second, shown only when the stream is a terminal and the run has taken more than
// two seconds: nothing reaches a CI log or a file.
#include <chrono>
#include <cstdio>
#if __has_include(<unistd.h>)
#include <unistd.h>
#endif

namespace flexcond::output {

class Progress {
 public:
  explicit Progress(double t_end, std::FILE* out = stdout) : t_end_(t_end), out_(out), start_(clock::now()) {
#if __has_include(<unistd.h>)
    terminal_ = out_ && isatty(fileno(out_));
#endif
  }
  ~Progress() { finish(); }

  /// The run has reached simulated time t.
  void update(double t) {
    if (!terminal_) return;
    const clock::time_point now = clock::now();
    const double wall = seconds(now - start_);
    if (wall < 2.0 || seconds(now - last_) < 0.2) return;
    last_ = now;
    const double left = t > 0 ? wall * (t_end_ - t) / t : 0.0;
    std::fprintf(out_, "\r  t = %.3f / %.3f s   wall %.1f s   left %.1f s   ", t, t_end_, wall, left);
    std::fflush(out_);
    shown_ = true;
  }
  /// Ends the line (once), so the next output starts on a line of its own.
  void finish() {
    if (shown_) std::fprintf(out_, "\n");
    shown_ = false;
  }

 private:
  using clock = std::chrono::steady_clock;
  static double seconds(clock::duration d) { return std::chrono::duration<double>(d).count(); }
  double t_end_;
  std::FILE* out_;
  clock::time_point start_, last_{};
  bool terminal_ = false, shown_ = false;
};

}  // namespace flexcond::output
