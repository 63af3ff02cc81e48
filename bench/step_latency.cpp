// Per-step latency of generalized-alpha at 1 ms, as a real-time loop sees it: every step timed on
// its own (steady_clock), then the median, p99, p99.9 and the worst. Scenes: the ten-link pendulum
// (8 modes) released 30 degrees below the horizontal, and horizontally, whose whip from t = 4.35 s
// makes Newton slow and then diverge; the closed-loop arm (scenes/closed_loop_arm.hpp, kp 2000).
// Four configurations: the default (substeps when Newton does not converge); the capped one
// (accept_iteration_limit, max_halvings = 0, max_iterations = --cap), whose work per step is
// bounded; and the real-time scheme with two iterations (GeneralizedAlpha::real_time(), one
// projection correction) and with one (real_time(1), rho_inf 0.7), whose work is the same in
// every step. A run stops at a failed step
// (printed).
//
//   step_latency [--steps 100000] [--default-steps 10000] [--cap 8]
//
// --default-steps: the default configuration on the pendulum is slow past the whip (substeps in
// most steps), so it runs fewer steps. Pin it to one core (taskset -c 1) on a quiet machine.
// The rows "one step repeated" are the machine's own spread: the real-time schemes' step at
// t = 1 s of the -30 degree release, repeated from the same integrator, data and state (restored
// before each step, untimed), so every timed step does the same work on the same data.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/output/quantile.hpp"
#include "flexcond/scenes/closed_loop_arm.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;

namespace {
struct Stats {
  std::vector<double> us;
  long capped = 0, with_substeps = 0, iterations = 0;
  int most_iterations = 0, most_evaluations = 0;  ///< in one step (substeps included)
  Status status = Status::ok;
};

void print(const char* scene, const char* config, const Stats& s) {
  if (s.us.empty()) {  // stopped in its first step: no times to quote
    std::printf("%-36s %-10s       0 steps  stopped: %s\n", scene, config, std::string(to_string(s.status)).c_str());
    return;
  }
  std::printf("%-36s %-10s %7zu steps  median %7.1f  p99 %7.1f  p99.9 %7.1f  worst %8.1f us  iterations %.2f "
              "(most %d, evaluations most %d)  capped %ld  substeps %ld%s%s\n",
              scene, config, s.us.size(), output::quantile(s.us, 0.5), output::quantile(s.us, 0.99),
              output::quantile(s.us, 0.999), output::quantile(s.us, 1.0), s.us.empty() ? 0.0 : double(s.iterations) / static_cast<double>(s.us.size()),
              s.most_iterations, s.most_evaluations, s.capped, s.with_substeps, s.status == Status::ok ? "" : "  stopped: ",
              s.status == Status::ok ? "" : std::string(to_string(s.status)).c_str());
}

enum class Config { standard, capped, scheme, scheme_one };
const char* name(Config c) {
  switch (c) {
    case Config::standard: return "default";
    case Config::capped: return "capped";
    case Config::scheme: return "real-time";
    case Config::scheme_one: return "real-time1";
  }
  return "?";
}
constexpr Config configs[] = {Config::standard, Config::capped, Config::scheme, Config::scheme_one};

template <class SceneT>
typename integrators::GeneralizedAlpha<SceneT>::Options options(Config c, int cap) {
  using GA = integrators::GeneralizedAlpha<SceneT>;
  if (c == Config::scheme) return GA::real_time();
  if (c == Config::scheme_one) return GA::real_time(1);
  typename GA::Options o;
  if (c == Config::capped) {
    o.accept_iteration_limit = true;
    o.max_halvings = 0;
    o.max_iterations = cap;
  }
  return o;
}

/// One timed step: the report's counters go into s; false when the loop must stop.
template <class Integrator, class SceneT, class StateT>
bool timed_step(Integrator& ga, const SceneT& scene, system::SceneData<SceneT>& data, StateT& state, Stats& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const integrators::StepReport rep = ga.step(scene, data, state, 1e-3);
  const auto t1 = std::chrono::steady_clock::now();
  if (rep.status != Status::ok && rep.status != Status::iteration_limit) {
    s.status = rep.status;
    std::fprintf(stderr, "step at t = %.3f s: %s after %d iterations (correction %.3g, constraint violation %.3g)\n",
                 static_cast<double>(state.t), std::string(to_string(rep.status)).c_str(), rep.iterations,
                 static_cast<double>(rep.correction), static_cast<double>(rep.constraint_violation));
    return false;
  }
  s.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  s.capped += rep.status == Status::iteration_limit;
  s.with_substeps += rep.substeps > 1;
  s.iterations += rep.iterations;
  s.most_iterations = std::max(s.most_iterations, rep.iterations);
  s.most_evaluations = std::max(s.most_evaluations, rep.evaluations);
  return true;
}
/// The step at t = 1 s repeated `steps` times from one saved integrator, data and state.
template <class SceneT>
Stats repeated_step(const SceneT& scene, const typename integrators::GeneralizedAlpha<SceneT>::Options& opt,
                    system::State<SceneT> s, long steps) {
  using GA = integrators::GeneralizedAlpha<SceneT>;
  GA ga(scene, opt);
  system::SceneData<SceneT> data(scene);
  Stats st;
  for (int k = 0; k < 1000; ++k)
    if (ga.step(scene, data, s, 1e-3).status != Status::ok) return st;
  const GA ga0 = ga;
  const system::SceneData<SceneT> data0 = data;
  const system::State<SceneT> s0 = s;
  st.us.reserve(static_cast<std::size_t>(steps));
  for (long k = 0; k < steps; ++k) {
    ga = ga0;
    data = data0;
    s = s0;
    if (!timed_step(ga, scene, data, s, st)) break;
  }
  return st;
}
}  // namespace

int main(int argc, char** argv) {
  long steps = 100000, default_steps = 10000;
  int cap = 8;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--steps") steps = std::atol(argv[i + 1]);
    else if (key == "--default-steps") default_steps = std::atol(argv[i + 1]);
    else if (key == "--cap") cap = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::printf("generalized-alpha at 1 ms, rho_inf 0.8, one thread; times per step in microseconds; capped: cap %d "
              "iterations, no substeps; real-time: GeneralizedAlpha::real_time(); real-time1: real_time(1), rho_inf 0.7\n",
              cap);

  const auto chain = scenes::make_pendulum_chain<10, 8>(scenes::default_link<8>());
  using Chain = std::decay_t<decltype(chain)>;
  // Released 30 degrees below the horizontal (no whip: --steps steps), and horizontally (the whip
  // from t = 4.35 s: --default-steps steps).
  for (const double angle : {-std::numbers::pi / 6, 0.0}) {
    for (const Config config : configs) {
      integrators::GeneralizedAlpha<Chain> ga(chain, options<Chain>(config, cap));
      system::SceneData<Chain> data(chain);
      system::State<Chain> s = scenes::chain_initial_state(chain, 1.0, angle);
      Stats st;
      st.us.reserve(static_cast<std::size_t>(steps));
      const long n = angle < 0 || config != Config::standard ? steps : std::min(steps, default_steps);
      for (long k = 0; k < n && timed_step(ga, chain, data, s, st); ++k) {
      }
      print(angle < 0 ? "pendulum -30 deg" : "pendulum horizontal", name(config), st);
    }
  }

  for (const Config config : {Config::scheme, Config::scheme_one})
    print("pendulum -30 deg, one step repeated", name(config),
          repeated_step(chain, options<Chain>(config, cap), scenes::chain_initial_state(chain, 1.0, -std::numbers::pi / 6), steps));

  const scenes::ClosedLoopArm arm = scenes::make_closed_loop_arm();
  scenes::ArmController c;
  c.hold = scenes::arm_hold(arm);
  for (const Config config : configs) {
    integrators::GeneralizedAlpha<scenes::ClosedLoopArm> ga(arm, options<scenes::ClosedLoopArm>(config, cap));
    Stats st;
    st.us.reserve(static_cast<std::size_t>(steps));
    scenes::run_closed_loop_arm(arm, c, static_cast<int>(steps), [&](auto& data, auto& s, int&, int&) {
      return timed_step(ga, arm, data, s, st) ? Status::ok : st.status;
    });
    print("closed-loop arm kp 2000", name(config), st);
  }
  return 0;
}
