// The spin-up beam (theory brief section 9): a 10 m flexible cantilever driven about its root
// from rest to Omega_s over T_s, then spun at Omega_s. Writes results/spin_up_beam.csv (t,
// in-plane tip deflection in the rotating frame, axial tip displacement; metres) and, when
// gnuplot is installed, results/spin_up_beam.png with both curves.
//
//   spin_up_beam [--omega 6] [--ts 15] [--t-end 20] [--step 1e-3] [--stiffening on|off] [--kg-matrix on|off]
//                [--modes 4|8|16|32 (16)] [--elements 20] [--out results/spin_up_beam]
//
// Without geometric stiffening the linear FFR model diverges once Omega passes the first
// bending frequency (3.80 rad/s); with it the deflection stays bounded.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "flexcond/scenes/spin_up_beam.hpp"

using namespace flexcond;

int main(int argc, char** argv) {
  scenes::SpinUpOptions o;
  int modes = 16;  // 8 hold no axial mode: the axial column would be zero
  std::string out = "results/spin_up_beam";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--omega") o.omega_s = std::atof(value.c_str());
    else if (key == "--ts") o.T = std::atof(value.c_str());
    else if (key == "--t-end") o.t_end = std::atof(value.c_str());
    else if (key == "--step") o.h = std::atof(value.c_str());
    else if (key == "--stiffening") o.stiffening = value != "off";
    else if (key == "--kg-matrix") o.stiffness_in_matrix = value != "off";
    else if (key == "--modes") modes = std::atoi(value.c_str());
    else if (key == "--elements") o.elements = std::atoi(value.c_str());
    else if (key == "--out") out = value;
    else {
      std::fprintf(stderr,
                   "unknown option %s (options: --omega, --ts, --t-end, --step, --stiffening on|off, --kg-matrix on|off, --modes, "
                   "--elements, --out)\n",
                   argv[i]);
      return 2;
    }
  }
  if (!(o.omega_s >= 0) || !(o.T > 0) || !(o.t_end > 0) || !(o.h > 0) || o.elements < 2) {
    std::fprintf(stderr, "--omega >= 0, --ts, --t-end, --step > 0 and --elements >= 2 are required\n");
    return 2;
  }
  o.sample_every = std::max(1, static_cast<int>(std::lround(0.01 / o.h)));
  const auto start = std::chrono::steady_clock::now();
  scenes::SpinUpRun run;
  switch (modes) {
    case 4: run = scenes::run_spin_up<4>(o); break;
    case 8: run = scenes::run_spin_up<8>(o); break;
    case 16: run = scenes::run_spin_up<16>(o); break;
    case 32: run = scenes::run_spin_up<32>(o); break;
    default: std::fprintf(stderr, "--modes must be 4, 8, 16 or 32\n"); return 2;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::create_directories(std::filesystem::path(out).parent_path());
  {
    std::ofstream csv(out + ".csv");
    csv << "t,tip_deflection,tip_axial\n";
    for (const scenes::SpinUpSample& s : run.samples) csv << s.t << ',' << s.deflection << ',' << s.axial << '\n';
  }
  std::printf("spin-up beam: Omega_s %g rad/s, T_s %g s, %g s simulated, h %g s, %d modes, %d elements, stiffening %s\n",
              o.omega_s, o.T, o.t_end, o.h, modes, o.elements, o.stiffening ? "on" : "off");
  if (run.status != Status::ok)
    std::printf("run stopped at t = %g s: %s\n", run.samples.back().t, std::string(to_string(run.status)).c_str());
  std::printf("minimum in-plane tip deflection %.4f m at t = %.3f s; largest |deflection| %.4g m\n",
              run.min_deflection, run.t_min, run.max_abs_deflection);
  std::printf("tip at the end: deflection %.4g m, axial %.4g m; root rate %.4f rad/s; wall time %.2f s\n",
              run.samples.back().deflection, run.samples.back().axial, run.final_rate, wall);
  std::printf("generalized-alpha: %.2f Newton iterations a step (at most %d), at most %d substeps a step\n",
              run.steps ? static_cast<double>(run.iterations) / run.steps : 0.0, run.max_iterations, run.max_substeps);
  std::printf("wrote %s.csv\n", out.c_str());
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    const std::string cmd =
        "gnuplot -e \"set terminal pngcairo size 900,500; set output '" + out + ".png'; set datafile separator ','; "
        "set grid; set xlabel 't [s]'; set ylabel 'tip displacement, rotating frame [m]'; "
        "set title 'Spin-up beam, Omega_s = " + std::to_string(o.omega_s) + " rad/s, stiffening " +
        (o.stiffening ? "on" : "off") + "'; plot '" + out + ".csv' using 1:2 with lines lw 2 title 'in-plane deflection', "
        "'' using 1:3 with lines lw 2 title 'axial displacement'\"";
    if (std::system(cmd.c_str()) == 0) std::printf("wrote %s.png\n", out.c_str());
  }
  return run.status == Status::ok ? 0 : 1;
}
