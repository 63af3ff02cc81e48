#pragma once
// The study's runs (pendulum_study.hpp) as templates over the chain length and the mode count,
// instantiated once per chain length in support/study_*.cpp. Set-up wing: each run builds its
// link (FE + reduction), then steps the run-time scene.
#include <algorithm>
#include <chrono>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/study/pendulum_study.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/sensors.hpp"

namespace flexcond::study {

namespace detail {

/// Tip of the last link: the position of its attachment node 1.
template <class SceneT>
Vector3d chain_tip(const SceneT& scene, const system::State<SceneT>& s) {
  return system::read_node<SceneT::num_bodies - 1>(scene, s, VectorN<double, SceneT::nv>::Zero(), 1).position;
}

/// Steps the chain from its release over the horizon with the configured integrator, keeping the state at every
/// sample. Returns the first failure (status, time) or ok. Explicit = false compiles GA (and GA-RT) only. `wall` is the time
/// spent stepping (s): the integrator's and the workspace's construction are left out.
template <bool Explicit, class SceneT>
Status step_horizon(const SceneT& scene, const RunConfig& c, std::vector<system::State<SceneT>>& samples,
                    double& failed_at, double& steps, double& wall) {
  using State = system::State<SceneT>;
  auto data = std::make_unique<system::SceneData<SceneT>>(scene);
  State s = scenes::chain_initial_state(scene);
  const int n_samples = static_cast<int>(c.horizon / sample_interval + 0.5);
  samples.clear();
  samples.push_back(s);
  steps = 0.0;
  std::chrono::steady_clock::time_point t0;
  auto start_clock = [&] { t0 = std::chrono::steady_clock::now(); };
  auto stop_clock = [&](Status st) {
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (st != Status::ok) failed_at = s.t;
    return st;
  };
  if constexpr (Explicit) {
    if (c.integrator == Integrator::dopri5) {
      typename integrators::DormandPrince45<SceneT>::Options o;
      o.rtol = c.step;
      o.atol = 1e-2 * c.step;
      auto dp = std::make_unique<integrators::DormandPrince45<SceneT>>(scene, o);
      double h = 1e-4;
      start_clock();
      for (int k = 1; k <= n_samples; ++k) {
        const double t_k = k * sample_interval;
        while (s.t < t_k - 1e-12) {
          const double trial = std::min(h, t_k - s.t);
          const auto r = dp->step(scene, *data, s, trial);
          if (r.status != Status::ok) return stop_clock(r.status);
          // A step cut short to land on a sample, and accepted as tried, says nothing against the
          // trial step h: keep it. Rejected, the controller's h_next is the one to follow.
          h = (trial < h && r.rejected == 0) ? std::max(h, r.h_next) : r.h_next;
          ++steps;
        }
        samples.push_back(s);
      }
      return stop_clock(Status::ok);
    }
  }
  const int per_sample = static_cast<int>(sample_interval / c.step + 0.5);
  auto run_fixed = [&](auto& integrator) {
    start_clock();
    for (int k = 1; k <= n_samples; ++k) {
      for (int i = 0; i < per_sample; ++i) {
        const integrators::StepReport r = integrator.step(scene, *data, s, c.step);
        if (r.status != Status::ok) return stop_clock(r.status);
        ++steps;
      }
      samples.push_back(s);
    }
    return stop_clock(Status::ok);
  };
  if constexpr (Explicit) {
    if (c.integrator == Integrator::rk4) {
      auto rk = std::make_unique<integrators::RK4<SceneT>>(scene);
      return run_fixed(*rk);
    }
  }
  using GA = integrators::GeneralizedAlpha<SceneT>;
  auto ga = std::make_unique<GA>(scene, c.integrator == Integrator::real_time       ? GA::real_time()
                                        : c.integrator == Integrator::real_time_one ? GA::real_time(1)
                                                                                    : typename GA::Options{});
  return run_fixed(*ga);
}

inline void check_config(const RunConfig& c) {
  if (!(c.horizon > 0.0) || std::abs(c.horizon / sample_interval - std::round(c.horizon / sample_interval)) > 1e-9)
    throw std::invalid_argument("flexcond::study: the horizon must be a positive multiple of 10 ms");
  if (!(c.step > 0.0)) throw std::invalid_argument("flexcond::study: the step (or tolerance) must be positive");
  if (c.integrator != Integrator::dopri5) {
    const double n = sample_interval / c.step;
    if (std::abs(n - std::round(n)) > 1e-9 * n)
      throw std::invalid_argument("flexcond::study: the step " + std::to_string(c.step) +
                                  " s does not divide the 10 ms sample interval");
  }
}

/// One configuration on the chain of N links with NM modes each.
template <int N, int NM>
RunResult run_chain(const RunConfig& c) {
  check_config(c);
  if (NM == full_modes && (c.integrator != Integrator::generalized_alpha || c.elements != 20))
    throw std::invalid_argument("flexcond::study: the full model (120 modes) runs with GA on 20 elements only");
  scenes::LinkSpec spec;
  spec.method = c.method;
  spec.elements = c.elements;
  const auto link = std::make_unique<const body::FlexibleBodyModel<NM, double>>(scenes::make_link<NM>(spec));
  using SceneT = scenes::PendulumChain<N, NM>;
  const auto scene = std::make_unique<const SceneT>(scenes::make_pendulum_chain<N, NM>(*link));

  RunResult out;
  for (int i = 0; i < NM; ++i) out.frequencies_hz.push_back(std::sqrt(link->omega2[i]) / (2.0 * std::numbers::pi));
  std::sort(out.frequencies_hz.begin(), out.frequencies_hz.end());

  std::vector<system::State<SceneT>> samples;
  samples.reserve(static_cast<std::size_t>(c.horizon / sample_interval + 1.5));
  std::vector<double> walls;
  for (int rep = 0; rep < std::max(1, c.repeats); ++rep) {
    double wall = 0.0;
    out.status = step_horizon<NM != full_modes>(*scene, c, samples, out.failed_at, out.steps, wall);
    walls.push_back(wall);
    if (out.status != Status::ok || wall > 0.2) break;
  }
  std::sort(walls.begin(), walls.end());
  const std::size_t mid = walls.size() / 2;  // the median; of an even count, the mean of the middle two
  out.wall = walls.size() % 2 ? walls[mid] : 0.5 * (walls[mid - 1] + walls[mid]);

  // Outside the timed loop: tip and energy at each sample.
  auto data = std::make_unique<system::SceneData<SceneT>>(*scene);
  for (const system::State<SceneT>& s : samples) {
    out.tip.push_back(chain_tip(*scene, s));
    system::evaluate(*scene, *data, s.q, s.v);
    out.energy.push_back(system::energy(*scene, *data, s.q, s.v).total());
  }
  return out;
}

/// run_chain<N, M> for c.modes == M among Modes; `found` says whether it was one of them (so a
/// chain's mode counts can be compiled in several units, each taking its share).
template <int N, int... Modes>
RunResult run_chain_modes_in(const RunConfig& c, bool& found) {
  RunResult out;
  found = ((c.modes == Modes ? (out = run_chain<N, Modes>(c), true) : false) || ...);
  return out;
}

[[noreturn]] inline void modes_not_compiled(const RunConfig& c) {
  std::string compiled;
  for (int m : study_modes) compiled += (compiled.empty() ? "" : ", ") + std::to_string(m);
  throw std::invalid_argument("flexcond::study: " + std::to_string(c.modes) + " modes are not compiled (" + compiled + ")");
}

/// Dispatch on the run-time mode count to the compiled ones (study_modes).
template <int N>
RunResult run_chain_modes(const RunConfig& c) {
  bool found = false;
  RunResult out = run_chain_modes_in<N, 1, 2, 4, 8, 16, 32, full_modes>(c, found);
  if (!found) modes_not_compiled(c);
  return out;
}

}  // namespace detail
}  // namespace flexcond::study
