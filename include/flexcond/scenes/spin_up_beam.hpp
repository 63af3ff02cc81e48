#pragma once
// The spin-up beam (theory brief section 9; Kane, Ryan & Banerjee 1987): a 10 m cantilever in the
// x-y plane whose root is driven about z from rest to Omega_s over T_s and then spun at Omega_s.
// Past Omega = omega_1 = 3.80 rad/s the linear FFR model without geometric stiffening diverges in
// the plane of rotation; with it the tip deflection stays of order of the spin-up's inertia load.
// Set-up wing (it builds the link); the run itself uses only run-time code.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "flexcond/effects/geometric_stiffening.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/link_derived.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::scenes {

/// theta(t) = (W/T) [t^2/2 + (T/2 pi)^2 (cos(2 pi t/T) - 1)] for t < T, W t - W T/2 after.
struct SpinUpSchedule {
  double omega_s = 6.0, T = 15.0;
  joints::Drive<double> operator()(double t) const noexcept {
    if (t >= T) return {omega_s * t - 0.5 * omega_s * T, omega_s, 0.0};
    const double k = 2.0 * std::numbers::pi / T, c = omega_s / T;
    return {c * (0.5 * t * t + (std::cos(k * t) - 1.0) / (k * k)), c * (t - std::sin(k * t) / k),
            c * (1.0 - std::cos(k * t))};
  }
};

/// EA = 2.8e7 N, EI = 1.4e4 N m^2 in the plane of rotation, rho A = 1.2 kg/m, L = 10 m:
/// E = 7e10 Pa, rho = 3000 kg/m^3, A = 4e-4 m^2, I = 2e-7 m^4 (both planes), Euler-Bernoulli
/// without rotary inertia, as in the references.
inline LinkSpec spin_up_link_spec(int elements = 20) {
  LinkSpec s;
  s.length = 10.0;
  s.elements = elements;
  s.material = fem::Material::from_poisson(7.0e10, 0.3, 3000.0);
  s.section = fem::Section::make(4e-4, 2e-7, 2e-7, 4e-7);
  s.beam.rotary_inertia = false;
  return s;
}

struct SpinUpOptions {
  double omega_s = 6.0, T = 15.0, t_end = 20.0, h = 1e-3;
  bool stiffening = true;
  bool stiffness_in_matrix = true;  ///< K_G in generalized-alpha's iteration matrix (Options::stiffness_in_matrix)
  int elements = 20;
  int sample_every = 10;  ///< steps between samples
};

struct SpinUpSample {
  double t, deflection, axial;  ///< in-plane and axial tip displacement in the rotating frame (m)
};

struct SpinUpRun {
  std::vector<SpinUpSample> samples;
  Status status = Status::ok;  ///< of the first failed step, or ok
  double min_deflection = 0.0, t_min = 0.0;
  double max_abs_deflection = 0.0;
  double final_rate = 0.0;  ///< root rate at the end (rad/s), from the body's angular velocity
  long iterations = 0;      ///< Newton iterations over the run
  int max_iterations = 0;   ///< of one step
  int max_substeps = 0;     ///< of one step (1: the step was taken whole)
  int steps = 0;            ///< steps taken
};

namespace detail {
template <int NM, bool Stiffening>
SpinUpRun run_spin_up(const SpinUpOptions& o) {
  const LinkSpec spec = spin_up_link_spec(o.elements);
  const auto link = make_link<NM>(spec);
  const auto joint = joints::make_driven<joints::JointKind::revolute, joints::ground, 0>(
      SpinUpSchedule{o.omega_s, o.T}, 0, 0, joints::GroundAnchor<double>{});
  const auto effects_tuple = [&] {
    if constexpr (Stiffening)
      return boost::hana::make_tuple(effects::make_geometric_stiffening<0>(make_link_geometric_stiffness<NM>(spec)));
    else
      return boost::hana::make_tuple(effects::Gravity{Vector3d::Zero()});  // no load: the horizontal plane
  }();
  const auto scene = system::make_scene(boost::hana::make_tuple(link), boost::hana::make_tuple(joint), effects_tuple);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> state = system::initial_state(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options ga;
  ga.stiffness_in_matrix = o.stiffness_in_matrix;
  integrators::GeneralizedAlpha<SceneT> integrator(scene, ga);
  const auto& tip = link.nodes[1];
  SpinUpRun run;
  const int steps = static_cast<int>(std::lround(o.t_end / o.h));
  run.samples.push_back({0.0, 0.0, 0.0});
  for (int n = 1; n <= steps; ++n) {
    const integrators::StepReport rep = integrator.step(scene, data, state, o.h);
    if (rep.status != Status::ok) {
      run.status = rep.status;
      break;
    }
    ++run.steps;
    run.iterations += rep.iterations;
    run.max_iterations = std::max(run.max_iterations, rep.iterations);
    run.max_substeps = std::max(run.max_substeps, rep.substeps);
    const Vector3d u = tip.Phi * state.template modes<0>();
    if (u.y() < run.min_deflection) {
      run.min_deflection = u.y();
      run.t_min = state.t;
    }
    run.max_abs_deflection = std::max(run.max_abs_deflection, std::abs(u.y()));
    if (n % o.sample_every == 0) run.samples.push_back({state.t, u.y(), u.x()});
  }
  run.final_rate = state.angular_velocity(0).z();
  return run;
}
}  // namespace detail

/// Runs the spin-up with NM modes (generalized-alpha, default options).
template <int NM>
SpinUpRun run_spin_up(const SpinUpOptions& o) {
  return o.stiffening ? detail::run_spin_up<NM, true>(o) : detail::run_spin_up<NM, false>(o);
}

// Targets that link support/spin_up_runs.cpp (the example and the test, each run being a set-up and
// a run-time instantiation) define FLEXCOND_SPIN_UP_RUNS_PRECOMPILED and take these from there;
// everyone else instantiates where used, so the header stays self-contained.
#ifdef FLEXCOND_SPIN_UP_RUNS_PRECOMPILED
extern template SpinUpRun run_spin_up<4>(const SpinUpOptions&);
extern template SpinUpRun run_spin_up<8>(const SpinUpOptions&);
extern template SpinUpRun run_spin_up<16>(const SpinUpOptions&);
extern template SpinUpRun run_spin_up<32>(const SpinUpOptions&);
#endif

}  // namespace flexcond::scenes
