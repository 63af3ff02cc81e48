// The seed's validation model: a ten-link flexible pendulum (20 beam elements per link, ECB
// modes), released from horizontal. Runs the conventional solve and the condensed solves
// (seed Eq. 1-2, dense and structured) side by side on the same state and step, writes the
// tip path of link 10 for each (results/ten_body_pendulum.csv) and prints the largest tip
// difference and the wall time of each.
//
//   ten_body_pendulum [--modes 0|2|4|8|16] [--t-end 2] [--step 2e-4] [--every 10]
//                     [--integrator rk4|dopri5|genalpha|realtime|realtime1] [--rtol 1e-8] [--rho r] [--angle 0]
// rk4: fixed step --step with constraint projection every step (refused with step_unstable
// beyond its stability limit). dopri5: adaptive, --step is the output interval and the first
// trial step, --rtol the relative tolerance (atol = rtol / 100). genalpha: implicit, fixed step
// --step (1e-3 is its design point) with projection, --rho the spectral radius rho_inf (0.8 unless
// given).
// realtime: generalized-alpha's fixed-cost scheme (GeneralizedAlpha::real_time(): two Newton
// iterations and one projection correction, the same work every step), --step and --rho as genalpha.
// realtime1: the same scheme with one Newton iteration (GeneralizedAlpha::real_time(1)), whose
// rho_inf is 0.7 unless --rho says otherwise.
// --angle: release angle in degrees from the horizontal (0, the seed's; -30: 30 deg below it).
//
// The link models are the bodies flexcond-reduce shipped at build time (flexcond::default_links,
// scenes::default_link); this file compiles only the run-time wing, as an embedded target would.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;

namespace {
constexpr int kBodies = 10;

struct Options {
  int modes = 8;
  double t_end = 2.0, step = 2e-4;
  int every = 10;
  enum class Integrator { rk4, dopri5, genalpha, realtime, realtime1 } integrator = Integrator::rk4;
  double rtol = 1e-8, angle_deg = 0.0;
  double rho = -1.0;  ///< < 0: the scheme's own (0.8; realtime1 0.7)
};

const char* describe(const Options& o) {
  switch (o.integrator) {
    case Options::Integrator::rk4: return "RK4 + projection";
    case Options::Integrator::dopri5: return "adaptive Dormand-Prince 5(4)";
    case Options::Integrator::genalpha: return "generalized-alpha + projection";
    case Options::Integrator::realtime: return "generalized-alpha, fixed-cost real-time scheme";
    case Options::Integrator::realtime1: return "generalized-alpha, fixed-cost real-time scheme, one iteration";
  }
  return "?";
}

struct Run {
  std::vector<Vector3d> tip;
  double seconds = 0.0;
  Status status = Status::ok;
  double max_violation = 0.0;
  long iterations = 0, evaluations = 0, kinematic_evaluations = 0, factorizations = 0, steps = 0;
};

template <class SceneT, int NM, class QVector>
Vector3d tip_position(const SceneT& scene, const QVector& q) {
  constexpr int b = kBodies - 1;
  const body::FlexibleBodyModel<NM, double>& link = body::model_of(boost::hana::at_c<b>(scene.bodies));
  const int o = SceneT::q_offset(b);
  const Eigen::Matrix<double, NM, 1> a = q.template segment<NM>(o + 7);
  const Matrix3d A = body::rotation_from_quaternion(q.template segment<4>(o + 3));
  return q.template segment<3>(o) + A * (link.nodes[1].s + link.nodes[1].Phi * a);
}

/// One run of the chosen integrator with the solver policy Solver (a solver of SceneT).
template <class Solver, class SceneT, int NM>
Run simulate(const SceneT& scene, const Options& opt) {
  Run run;
  const int steps = static_cast<int>(opt.t_end / opt.step + 0.5);
  system::SceneData<SceneT> data(scene);
  auto state = scenes::chain_initial_state(scene, 1.0, opt.angle_deg * M_PI / 180.0);
  typename integrators::DormandPrince45<SceneT, Solver>::Options po;
  po.rtol = opt.rtol;
  po.atol = opt.rtol / 100;
  using GA = integrators::GeneralizedAlpha<SceneT, Solver>;
  typename GA::Options go = opt.integrator == Options::Integrator::realtime    ? GA::real_time()
                            : opt.integrator == Options::Integrator::realtime1 ? GA::real_time(1)
                                                                               : typename GA::Options{};
  if (opt.rho >= 0.0) go.rho_inf = opt.rho;
  // Integrators hold their solver's workspace: build only the one that runs.
  std::optional<integrators::RK4<SceneT, Solver>> rk4;
  std::optional<integrators::DormandPrince45<SceneT, Solver>> dp;
  std::optional<integrators::GeneralizedAlpha<SceneT, Solver>> ga;
  if (opt.integrator == Options::Integrator::rk4) rk4.emplace(scene);
  else if (opt.integrator == Options::Integrator::dopri5) dp.emplace(scene, po);
  else ga.emplace(scene, go);
  double h_trial = opt.step;
  run.tip.push_back(tip_position<SceneT, NM>(scene, state.q));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 1; i <= steps; ++i) {
    integrators::StepReport rep;
    if (rk4) {
      rep = rk4->step(scene, data, state, opt.step);
    } else if (ga) {
      rep = ga->step(scene, data, state, opt.step);
    } else {  // adaptive steps up to the next output time i * step
      const double t_out = i * opt.step;
      while (rep.status == Status::ok && state.t < t_out - 1e-15) {
        const auto r = dp->step(scene, data, state, std::min(h_trial, t_out - state.t));
        rep.status = r.status;
        h_trial = r.h_next;
      }
    }
    if (rep.status != Status::ok) {
      run.status = rep.status;
      std::fprintf(stderr, "%s: step %d failed: %s\n", Solver::name, i, std::string(to_string(rep.status)).c_str());
      break;
    }
    run.iterations += rep.iterations;
    run.evaluations += rep.evaluations;
    run.kinematic_evaluations += rep.kinematic_evaluations;
    run.factorizations += rep.factorizations;
    ++run.steps;
    if (rep.constraint_violation == rep.constraint_violation)  // NaN: not projected
      run.max_violation = std::max(run.max_violation, rep.constraint_violation);
    if (i % opt.every == 0) run.tip.push_back(tip_position<SceneT, NM>(scene, state.q));
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

template <int NM>
int run(const Options& opt) {
  const auto scene = scenes::make_pendulum_chain<kBodies, NM>(scenes::default_link<NM>());
  using SceneT = std::decay_t<decltype(scene)>;
  const char* names[3] = {"conventional", "condensed_dense", "condensed_structured"};
  Run runs[3] = {simulate<solvers::Conventional<SceneT>, SceneT, NM>(scene, opt),
                 simulate<solvers::CondensedDense<SceneT>, SceneT, NM>(scene, opt),
                 simulate<solvers::CondensedStructured<SceneT>, SceneT, NM>(scene, opt)};
  std::filesystem::create_directories("results");
  std::ofstream csv("results/ten_body_pendulum.csv");
  csv << "t,tip_x_conventional,tip_y_conventional,tip_z_conventional,tip_x_condensed_dense,tip_y_condensed_dense,"
         "tip_z_condensed_dense,tip_x_condensed,tip_y_condensed,tip_z_condensed\n";
  csv.precision(17);
  double max_diff[3] = {0, 0, 0}, max_diff_1s[3] = {0, 0, 0};
  const std::size_t n = std::min({runs[0].tip.size(), runs[1].tip.size(), runs[2].tip.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * opt.every * opt.step;
    csv << t;
    for (int m = 0; m < 3; ++m) {
      csv << ',' << runs[m].tip[i].x() << ',' << runs[m].tip[i].y() << ',' << runs[m].tip[i].z();
      const double d = (runs[m].tip[i] - runs[0].tip[i]).norm();
      max_diff[m] = std::max(max_diff[m], d);
      if (t <= 1.0 + 1e-12) max_diff_1s[m] = std::max(max_diff_1s[m], d);
    }
    csv << '\n';
  }
  const bool adaptive = opt.integrator == Options::Integrator::dopri5;
  std::printf("ten-body flexible pendulum: %d modes per link, %s, %s = %g s, %g s simulated\n", NM, describe(opt),
              adaptive ? "output every" : "h", opt.step, opt.t_end);
  if (opt.angle_deg != 0.0) std::printf("  released at rest %g deg from the horizontal\n", opt.angle_deg);
  if (opt.integrator != Options::Integrator::rk4 && !adaptive) {
    using GA = integrators::GeneralizedAlpha<SceneT>;
    const double rho = opt.rho >= 0.0                                     ? opt.rho
                       : opt.integrator == Options::Integrator::realtime1 ? GA::real_time(1).rho_inf
                                                                          : typename GA::Options{}.rho_inf;
    std::printf("  rho_inf %g\n", rho);
  }
  std::printf("  final tip of link 10: (%.6f, %.6f, %.6f) m\n", runs[2].tip.back().x(), runs[2].tip.back().y(),
              runs[2].tip.back().z());
  std::printf("  %-22s %10s %14s %16s %16s\n", "method", "wall [s]", "speedup", "max |dtip| [m]", "dtip <= 1 s [m]");
  for (int m = 0; m < 3; ++m)
    std::printf("  %-22s %10.3f %13.1fx %16.3e %16.3e\n", names[m], runs[m].seconds,
                runs[0].seconds / runs[m].seconds, max_diff[m], max_diff_1s[m]);
  std::printf("  wall time per simulated second: conventional %.3f s, condensed %.3f s\n",
              runs[0].seconds / opt.t_end, runs[2].seconds / opt.t_end);
  std::printf("  max constraint violation after projection: %.2e\n", runs[2].max_violation);
  if (runs[2].iterations > 0)
    std::printf("  condensed: %.2f Newton iterations, %.2f full evaluations, %.2f kinematic evaluations, %.2f "
                "factorisations per step\n",
                double(runs[2].iterations) / double(runs[2].steps), double(runs[2].evaluations) / double(runs[2].steps),
                double(runs[2].kinematic_evaluations) / double(runs[2].steps),
                double(runs[2].factorizations) / double(runs[2].steps));
  std::printf("  wrote results/ten_body_pendulum.csv\n");
  for (const Run& r : runs)
    if (r.status != Status::ok) return 1;
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--modes") opt.modes = std::atoi(argv[i + 1]);
    else if (key == "--t-end") opt.t_end = std::atof(argv[i + 1]);
    else if (key == "--step") opt.step = std::atof(argv[i + 1]);
    else if (key == "--every") opt.every = std::max(1, std::atoi(argv[i + 1]));
    else if (key == "--integrator") {
      const std::string name = argv[i + 1];
      if (name == "rk4") opt.integrator = Options::Integrator::rk4;
      else if (name == "dopri5") opt.integrator = Options::Integrator::dopri5;
      else if (name == "genalpha") opt.integrator = Options::Integrator::genalpha;
      else if (name == "realtime") opt.integrator = Options::Integrator::realtime;
      else if (name == "realtime1") opt.integrator = Options::Integrator::realtime1;
      else {
        std::fprintf(stderr, "--integrator must be rk4, dopri5, genalpha, realtime or realtime1 (got %s)\n", argv[i + 1]);
        return 2;
      }
    }
    else if (key == "--rtol") opt.rtol = std::atof(argv[i + 1]);
    else if (key == "--rho") {
      opt.rho = std::atof(argv[i + 1]);
      if (!(opt.rho >= 0.0 && opt.rho <= 1.0)) {
        std::fprintf(stderr, "--rho must lie in [0, 1]\n");
        return 2;
      }
    }
    else if (key == "--angle") opt.angle_deg = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (!(opt.step > 0.0) || !(opt.t_end > 0.0)) {
    std::fprintf(stderr, "--step and --t-end must be > 0\n");
    return 2;
  }
  // The mode count is a template parameter: each supported value is compiled in once.
  switch (opt.modes) {
    case 0: return run<0>(opt);
    case 2: return run<2>(opt);
    case 4: return run<4>(opt);
    case 8: return run<8>(opt);
    case 16: return run<16>(opt);
    default:
      std::fprintf(stderr, "--modes must be one of 0, 2, 4, 8, 16 (got %d)\n", opt.modes);
      return 2;
  }
}
