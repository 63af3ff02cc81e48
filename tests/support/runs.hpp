#pragma once
// The run loops the integrator tests share: a fixed-step run with the energy E - E0 sampled along
// it (energy_drift), and Dormand-Prince stepped to a time with its own step control (dopri_run_to).
// Both are generic in the scene and the integrator: the fixed step is a callable, the adaptive one
// any integrator with DormandPrince45's step(scene, data, state, h) -> Report {status, h_next, rejected}.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

#include "flexcond/core/status.hpp"
#include "support/energy.hpp"

namespace flexcond::test {

/// E - E0 along a run (J), from samples every `every` steps.
struct EnergyDrift {
  double e0 = 0.0;            ///< energy of the initial state
  double max_gain = 0.0;      ///< max (E - E0) over the samples, >= 0
  double t_gain = 0.0;        ///< time of that sample (s)
  double max_loss = 0.0;      ///< max (E0 - E), >= 0
  double drift_first = 0.0;   ///< max |E - E0| over the samples in the first half of the steps
  double drift_second = 0.0;  ///< ... in the second half
  double end_error = 0.0;     ///< E - E0 at the last sample
  double mean_second = 0.0;   ///< mean of E - E0 over the samples of the second half
  double kin_max = 0.0;       ///< peak kinetic energy over the samples
  long steps = 0;
  long samples = 0;
  double drift() const noexcept { return std::max(drift_first, drift_second); }
};

namespace detail {
template <class R>
Status status_of(const R& r) noexcept {
  if constexpr (std::is_same_v<R, Status>)
    return r;
  else
    return r.status;
}
struct NoHook {
  template <class... A>
  void operator()(const A&...) const noexcept {}
};
}  // namespace detail

/// Takes `steps` steps of step(s) (a callable on the state returning a Status or a report with
/// .status; each must succeed) and samples E - E0 after every `every`-th step, evaluating the
/// energy on its own SceneData (the integrator's scratch is left alone). on_sample(dE, T, s), if
/// given, sees every sample.
template <class SceneT, class Step, class OnSample = detail::NoHook>
EnergyDrift energy_drift(const SceneT& scene, system::State<SceneT>& s, long steps, long every, Step&& step,
                         OnSample&& on_sample = {}) {
  REQUIRE(every >= 1);
  system::SceneData<SceneT> data(scene);
  EnergyDrift r;
  r.e0 = total_energy(scene, data, s);
  r.steps = steps;
  long n_second = 0;
  for (long i = 0; i < steps; ++i) {
    REQUIRE(detail::status_of(step(s)) == Status::ok);
    if (i % every != every - 1) continue;
    double kin = 0.0;
    const double de = total_energy(scene, data, s, &kin) - r.e0;
    ++r.samples;
    r.kin_max = std::max(r.kin_max, kin);
    if (de > r.max_gain) {
      r.max_gain = de;
      r.t_gain = static_cast<double>(s.t);
    }
    r.max_loss = std::max(r.max_loss, -de);
    double& half = i < steps / 2 ? r.drift_first : r.drift_second;
    half = std::max(half, std::abs(de));
    if (i >= steps / 2) {
      r.mean_second += de;
      ++n_second;
    }
    r.end_error = de;
    on_sample(de, kin, static_cast<const system::State<SceneT>&>(s));
  }
  if (n_second > 0) r.mean_second /= static_cast<double>(n_second);
  return r;
}

/// An adaptive run's outcome: the first failing status (ok if t_end was reached), accepted steps
/// and rejected trials.
struct AdaptiveRun {
  Status status = Status::ok;
  long steps = 0, rejected = 0;
};

/// Steps dp from s.t to t_end, each trial step the controller's last h_next (h in: the first
/// trial; out: the next one, so sampled runs continue with it), the last one cut to land on
/// t_end. Stops at t_end - slack (default: 8 ulps of t_end, so rounding in s.t + h does not force
/// a step of a few ulps below h_min) or at the first failing step, whose status it returns with s
/// as before that step. on_step(report, s) sees every accepted step.
template <class SceneT, class Integrator, class OnStep = detail::NoHook>
AdaptiveRun dopri_run_to(const SceneT& scene, system::SceneData<SceneT>& data, Integrator& dp, system::State<SceneT>& s,
                         typename SceneT::Scalar t_end, typename SceneT::Scalar& h, OnStep&& on_step = {},
                         typename SceneT::Scalar slack = typename SceneT::Scalar(-1)) {
  using S = typename SceneT::Scalar;
  if (slack < S(0)) slack = S(8) * std::numeric_limits<S>::epsilon() * std::max(S(1), std::abs(t_end));
  AdaptiveRun out;
  while (s.t < t_end - slack) {
    const auto rep = dp.step(scene, data, s, std::min(h, t_end - s.t));
    out.rejected += rep.rejected;
    if (rep.status != Status::ok) {
      out.status = rep.status;
      return out;
    }
    ++out.steps;
    h = rep.h_next;
    on_step(rep, static_cast<const system::State<SceneT>&>(s));
  }
  return out;
}

}  // namespace flexcond::test
