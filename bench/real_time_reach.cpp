// How far a generalized-alpha configuration carries the ten-link pendulum (8 modes) released
// from an angle: it steps until the first step that does not return ok and prints where that
// was, with the Newton iterations and substeps it used. A measuring tool for docs/stability.md
// (the whip of the horizontal release), not a benchmark. Set-up wing (FE link).
//
//   real_time_reach [--iterations k] [--per-iteration] [--step 1e-3] [--angle 0] [--t-end 10]
//                   [--rho r] [--max-violation 1e-8] [--stiffening] [--beside-default]
// --iterations k: GeneralizedAlpha::real_time(k) (0, the default: Newton to its tolerance with
// substeps); --per-iteration: NewtonMatrix::per_iteration; --rho: rho_inf instead of the
// configuration's own; --max-violation: the projection's BasicProjectionOptions::max_violation
// (the position violation above which a step fails); --stiffening: geometric stiffening on every link (effects::
// GeometricStiffening, the links' K_G from scenes::make_link_geometric_stiffness);
// --beside-default: also steps the default configuration (Newton to its tolerance, rho_inf 0.8,
// substeps) from the same start and prints the largest distance of the two runs' last tips.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include "flexcond/effects/geometric_stiffening.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/link_derived.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"

using namespace flexcond;

namespace {
constexpr int kBodies = 10, kModes = 8;

struct Options {
  int iterations = 0;
  bool per_iteration = false, stiffening = false, beside_default = false;
  double step = 1e-3, angle_deg = 0.0, t_end = 10.0, rho = -1.0, max_violation = 1e-8;
};

template <class SceneT>
int reach(const SceneT& scene, const Options& opt) {
  using GA = integrators::GeneralizedAlpha<SceneT>;
  typename GA::Options o = opt.iterations > 0 ? GA::real_time(opt.iterations) : typename GA::Options{};
  if (opt.per_iteration) o.newton_matrix = integrators::NewtonMatrix::per_iteration;
  if (opt.rho >= 0.0) o.rho_inf = opt.rho;
  o.projection.max_violation = opt.max_violation;
  auto data = std::make_unique<system::SceneData<SceneT>>(scene);
  auto ga = std::make_unique<GA>(scene, o);
  system::State<SceneT> s = scenes::chain_initial_state(scene, 1.0, opt.angle_deg * M_PI / 180.0);
  // The default run beside it, only when asked for.
  auto data_default = opt.beside_default ? std::make_unique<system::SceneData<SceneT>>(scene) : nullptr;
  auto ga_default = opt.beside_default ? std::make_unique<GA>(scene) : nullptr;
  system::State<SceneT> s_default = s;
  double distance = 0.0;                      // of the last tips, with --beside-default
  bool default_running = opt.beside_default;  // until the default run stops
  const auto tip = [&](const system::State<SceneT>& st) {  // node 1 of the last link
    return system::read_node<SceneT::num_bodies - 1>(scene, st, 1).position;
  };
  const auto report_distance = [&] {
    if (opt.beside_default) std::printf("  tips at most %.3e m apart from the default run's\n", distance);
  };
  const long steps = static_cast<long>(opt.t_end / opt.step + 0.5);
  long iterations = 0, in_substeps = 0;
  int most = 0;
  for (long n = 0; n < steps; ++n) {
    const integrators::StepReport r = ga->step(scene, *data, s, opt.step);
    if (r.status != Status::ok) {
      std::printf("stops at t = %.4f s (%s); %.2f Newton iterations a step before, at most %d, %ld steps in substeps\n",
                  s.t, std::string(to_string(r.status)).c_str(), n ? double(iterations) / double(n) : 0.0, most, in_substeps);
      report_distance();
      return 0;
    }
    if (default_running) {
      if (const Status st = ga_default->step(scene, *data_default, s_default, opt.step).status; st != Status::ok) {
        std::printf("the default run stops at t = %.4f s (%s)\n", s_default.t, std::string(to_string(st)).c_str());
        default_running = false;
      } else {
        distance = std::max(distance, (tip(s) - tip(s_default)).norm());
      }
    }
    iterations += r.iterations;
    most = std::max(most, r.iterations);
    if (r.substeps > 1) ++in_substeps;
  }
  std::printf("reaches t = %.4f s; %.2f Newton iterations a step, at most %d, %ld steps in substeps\n", s.t,
              double(iterations) / double(steps), most, in_substeps);
  report_distance();
  return 0;
}

template <std::size_t... I>
auto stiffened_chain(const body::FlexibleBodyModel<kModes, double>& link,
                     const body::ModalGeometricStiffness<kModes, double>& kg, std::index_sequence<I...>) {
  return scenes::make_pendulum_chain<kBodies, kModes>(
      link, boost::hana::make_tuple(effects::Gravity{}, effects::make_geometric_stiffening<static_cast<int>(I)>(kg)...));
}
}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    const bool has_value = i + 1 < argc;
    if (key == "--per-iteration") opt.per_iteration = true;
    else if (key == "--stiffening") opt.stiffening = true;
    else if (key == "--beside-default") opt.beside_default = true;
    else if (key == "--iterations" && has_value) opt.iterations = std::atoi(argv[++i]);
    else if (key == "--step" && has_value) opt.step = std::atof(argv[++i]);
    else if (key == "--angle" && has_value) opt.angle_deg = std::atof(argv[++i]);
    else if (key == "--t-end" && has_value) opt.t_end = std::atof(argv[++i]);
    else if (key == "--rho" && has_value) opt.rho = std::atof(argv[++i]);
    else if (key == "--max-violation" && has_value) opt.max_violation = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "unknown or incomplete option %s\n", argv[i]);
      return 2;
    }
  }
  if (opt.iterations < 0 || !(opt.step > 0.0) || !(opt.t_end > 0.0) || !(opt.max_violation > 0.0) ||
      (opt.rho != -1.0 && !(opt.rho >= 0.0 && opt.rho <= 1.0))) {
    std::fprintf(stderr, "--iterations must be >= 0, --step, --t-end and --max-violation > 0, --rho in [0, 1]\n");
    return 2;
  }
  const scenes::LinkSpec spec{};
  const auto link = std::make_unique<const body::FlexibleBodyModel<kModes, double>>(scenes::make_link<kModes>(spec));
  if (opt.stiffening) {
    const auto kg = scenes::make_link_geometric_stiffness<kModes>(spec);
    using Stiffened = decltype(stiffened_chain(*link, kg, std::make_index_sequence<kBodies>{}));
    const auto scene = std::make_unique<const Stiffened>(stiffened_chain(*link, kg, std::make_index_sequence<kBodies>{}));
    return reach(*scene, opt);
  }
  const auto scene = std::make_unique<const scenes::PendulumChain<kBodies, kModes>>(
      scenes::make_pendulum_chain<kBodies, kModes>(*link));
  return reach(*scene, opt);
}
