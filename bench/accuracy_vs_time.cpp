// The accuracy-versus-time study (docs/results.md): normal modes, CB and ECB x kept modes
// {1, 2, 4, 8, 16} x integrator (generalized-alpha, its fixed-cost real-time scheme, RK4 at
// fixed steps; Dormand-Prince by tolerance) on the single and the ten-link pendulum, each against a converged reference (ECB 32
// modes, RK4 at 10 us), checked against the unreduced FFR model (all 120 modes per link), a doubled
// step and a finer mesh. Writes
//   results/accuracy_vs_time.csv     one line per configuration (advisor.hpp's format)
//   results/accuracy_reference.csv   the reference checks: step, modes and mesh, and the distance
//                                    of the two references in time (where the chain turns sensitive)
//   results/accuracy_frequencies.csv the link's first eigenfrequencies per method and mode count
//
//   accuracy_vs_time [--scenes single,ten_link] [--quick] [--out results]
//
// --quick runs a small grid. Runs on a thread with a 1 GiB stack (big_stack.hpp): the all-mode
// ten-link model is 10 MB of fixed-size blocks built by value.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "big_stack.hpp"
#include "flexcond/study/advisor.hpp"

using namespace flexcond;
using namespace flexcond::study;
using reduction::Method;

namespace {

struct Options {
  bool single = true, ten_link = true, quick = false;
  std::string out = "results";
};

struct SceneSetup {
  std::string name;
  RunResult (*run)(const RunConfig&);
  int links;
  double horizon;      ///< of the sweep (s)
  double check_until;  ///< the two references are compared up to here (s)
  double h_full;       ///< GA step of the all-mode model
};

double chain_weight_scale(int links) {  // M g L of the chain: N m g N L, m = 7800 * 4e-4 kg, L = 1 m
  return links * 7800.0 * 4e-4 * 9.81 * links * 1.0;
}

RunConfig config(Method m, int modes, Integrator integ, double step, double horizon, int elements = 20) {
  RunConfig c = make_config(m, modes, integ, step, horizon);
  c.elements = elements;
  c.repeats = 1;
  return c;
}

RunResult truncated(RunResult r, double horizon) {
  const std::size_t n = static_cast<std::size_t>(horizon / sample_interval + 0.5) + 1;
  if (r.tip.size() > n) r.tip.resize(n);
  if (r.energy.size() > n) r.energy.resize(n);
  return r;
}

void require_ok(const RunResult& r, const char* what) {
  if (r.ok()) return;
  std::fprintf(stderr, "%s failed at t = %g s: %s\n", what, r.failed_at, std::string(flexcond::to_string(r.status)).c_str());
  std::exit(1);
}

void study_scene(const SceneSetup& sc, const Options& opt, std::ofstream& csv, std::ofstream& ref_csv,
                 std::ofstream& freq_csv) {
  // The reference: ECB with 32 modes, RK4 at 10 us (a third of its stability limit). Checked for
  // the step (RK4 at 20 us: RK4's error falls with h, so the distance of the two bounds the
  // reference's own step error, at a quarter of the cost of a halved step), for the modes (the unreduced model, all 120 modes, against the same
  // 32-mode model, both by GA at h_full: what the 88 dropped modes change) and for the mesh (40
  // elements). An explicit reference of the unreduced model itself is out of reach: its highest
  // mode (5e5 rad/s) limits RK4 to 5.6 us at 0.43 ms a step, 77 s per simulated second.
  std::printf("== %s pendulum: reference ECB 32 modes, RK4 h = 1e-5 s; checks to %g s\n", sc.name.c_str(),
              sc.check_until);
  std::fflush(stdout);
  const auto clock = [] { return std::chrono::steady_clock::now(); };
  const auto seconds = [](auto since) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count(); };
  const auto t_checks = clock();
  const Method ecb = Method::enhanced_craig_bampton;
  const RunResult ref_long = sc.run(config(ecb, 32, Integrator::rk4, 1e-5, sc.check_until));
  require_ok(ref_long, "reference");
  const RunResult check_long = sc.run(config(ecb, 32, Integrator::rk4, 2e-5, sc.check_until));
  require_ok(check_long, "reference check (RK4 20 us)");
  const RunResult full = sc.run(config(Method::normal_modes, full_modes, Integrator::generalized_alpha, sc.h_full, sc.horizon));
  require_ok(full, "all-mode model");
  const RunResult ecb_ga = sc.run(config(ecb, 32, Integrator::generalized_alpha, sc.h_full, sc.horizon));
  require_ok(ecb_ga, "32-mode model by GA");
  const RunResult mesh40 = sc.run(config(ecb, 32, Integrator::rk4, 1e-5, sc.horizon, 40));
  require_ok(mesh40, "40-element reference");
  const RunResult ref = truncated(ref_long, sc.horizon), check = truncated(check_long, sc.horizon);
  for (std::size_t i = 0; i < ref_long.tip.size(); ++i)
    ref_csv << sc.name << ",step," << i * sample_interval << ',' << (ref_long.tip[i] - check_long.tip[i]).norm() << '\n';
  const double d_step = max_tip_distance(ref, check), d_step_long = max_tip_distance(ref_long, check_long);
  const double d_modes = max_tip_distance(full, ecb_ga), d_mesh = max_tip_distance(ref, mesh40);
  std::printf("   step check (RK4 10 us against 20 us): %.3e m over %g s, %.3e m over %g s\n", d_step, sc.horizon,
              d_step_long, sc.check_until);
  std::printf("   mode check (all 120 modes against ECB 32, GA %g s): %.3e m over %g s\n", sc.h_full, d_modes, sc.horizon);
  std::printf("   mesh check (20 against 40 elements, ECB 32, RK4 10 us): %.3e m\n", d_mesh);
  std::printf("   reference and checks: %.0f s of wall time\n", seconds(t_checks));
  const auto t_sweep = clock();
  ref_csv << sc.name << ",step_max," << sc.horizon << ',' << d_step << '\n';
  ref_csv << sc.name << ",step_max," << sc.check_until << ',' << d_step_long << '\n';
  ref_csv << sc.name << ",modes_120_vs_32," << sc.horizon << ',' << d_modes << '\n';
  ref_csv << sc.name << ",mesh_20_vs_40," << sc.horizon << ',' << d_mesh << '\n';
  ref_csv.flush();
  for (std::size_t k = 0; k < 6; ++k) freq_csv << sc.name << ",full," << full_modes << ',' << full.frequencies_hz[k] << '\n';

  const std::vector<Method> methods = {Method::normal_modes, Method::craig_bampton, Method::enhanced_craig_bampton};
  const std::vector<int> modes = opt.quick ? std::vector<int>{2, 8} : std::vector<int>{1, 2, 4, 8, 16};
  const std::vector<double> ga_steps = opt.quick ? std::vector<double>{5e-3, 1e-3}
                                                 : std::vector<double>{1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4};
  const std::vector<double> rk4_steps = opt.quick ? std::vector<double>{1e-4}
                                                  : std::vector<double>{1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5};
  const std::vector<double> dp_tols = opt.quick ? std::vector<double>{1e-5} : std::vector<double>{1e-3, 1e-5, 1e-7};
  std::vector<StudyPoint> pts;
  for (Method m : methods)
    for (int nm : modes) {
      bool freq_written = false;
      auto one = [&](Integrator integ, double step) {
        const RunResult r = sc.run(make_config(m, nm, integ, step, sc.horizon));
        if (!freq_written) {
          for (std::size_t k = 0; k < r.frequencies_hz.size() && k < 6; ++k)
            freq_csv << sc.name << ',' << reduction::to_string(m) << ',' << nm << ',' << r.frequencies_hz[k] << '\n';
          freq_written = true;
        }
        StudyPoint p;
        p.scene = sc.name;
        p.method = m;
        p.modes = nm;
        p.integrator = integ;
        p.step = step;
        p.status = std::string(flexcond::to_string(r.status));
        p.tip_error = max_tip_distance(r, ref);
        p.frequency_error = frequency_error(r, full);
        p.energy_error = energy_drift(r) / chain_weight_scale(sc.links);
        p.cost = r.ok() ? r.wall / sc.horizon : 0.0;
        p.steps = r.steps / sc.horizon;
        pts.push_back(p);
        std::printf("   %-6s %2d modes %-6s %-7g %-15s tip %.3e m  freq %.2e  energy %.2e  %.4f s/s\n",
                    reduction::to_string(m), nm, to_string(integ), step, p.status.c_str(), p.tip_error,
                    p.frequency_error, p.energy_error, p.cost);
        std::fflush(stdout);
      };
      for (double h : ga_steps) one(Integrator::generalized_alpha, h);
      for (double h : ga_steps) one(Integrator::real_time, h);
      for (double h : ga_steps) one(Integrator::real_time_one, h);
      for (double h : rk4_steps) one(Integrator::rk4, h);
      for (double tol : dp_tols) one(Integrator::dopri5, tol);
    }
  mark_pareto(pts);
  for (const StudyPoint& p : pts) write_point(csv, p);
  csv.flush();
  std::printf("   sweep: %zu configurations, %.0f s of wall time\n", pts.size(), seconds(t_sweep));
}

void* study_main(void* arg) {
  const Options& opt = *static_cast<const Options*>(arg);
  std::filesystem::create_directories(opt.out);
  std::ofstream csv(opt.out + "/accuracy_vs_time.csv"), ref_csv(opt.out + "/accuracy_reference.csv"),
      freq_csv(opt.out + "/accuracy_frequencies.csv");
  csv << study_header << '\n';
  ref_csv << "scene,check,t,tip_distance_m\n";
  freq_csv << "scene,method,modes,frequency_hz\n";
  // Single: 2 s (almost a full swing). Ten-link: the sweep over 1 s, the two references compared
  // to 2 s to show where they part (the chain's sensitivity after the whip).
  if (opt.single) study_scene({"single", run_single_pendulum, 1, 2.0, 2.0, 2.5e-5}, opt, csv, ref_csv, freq_csv);
  if (opt.ten_link) study_scene({"ten_link", run_ten_link_pendulum, 10, 1.0, 2.0, 5e-5}, opt, csv, ref_csv, freq_csv);
  std::printf("wrote %s/accuracy_vs_time.csv, accuracy_reference.csv, accuracy_frequencies.csv\n", opt.out.c_str());
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") {
      opt.quick = true;
    } else if (a == "--scenes" && i + 1 < argc) {
      const std::string s = argv[++i];
      opt.single = s.find("single") != std::string::npos;
      opt.ten_link = s.find("ten_link") != std::string::npos;
    } else if (a == "--out" && i + 1 < argc) {
      opt.out = argv[++i];
    } else {
      std::fprintf(stderr, "usage: accuracy_vs_time [--scenes single,ten_link] [--quick] [--out DIR]\n");
      return 2;
    }
  }
  auto run = [&] { study_main(&opt); };
  return flexcond::bench::run_with_stack(std::size_t(1) << 30, run) ? 0 : 1;
}
