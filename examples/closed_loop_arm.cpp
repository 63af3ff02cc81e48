// A user's closed loop on a flexible arm (scenes/closed_loop_arm.hpp): a sampled PD torque on the
// shoulder, computed each frame from the joint's sensor and held over the frame, against an RK4
// reference at a small step under the same held inputs, each loop closed on its own state.
//
//   closed_loop_arm [--kp 2000] [--kd 60] [--filter 0.02] [--frame 1e-3] [--t-end 2]
//                   [--integrator genalpha|rk4] [--step H] [--rho 0.8] [--newton per_step|per_iteration]
//                   [--no-extrapolate] [--no-input-jumps] [--restart] [--halvings 4]
//                   [--reference-step 5e-5] [--csv FILE]
//
// genalpha: one step per frame (or steps of --step inside it); --no-input-jumps switches off
// Options::follow_input_jumps, --restart restarts the integrator at every frame instead. rk4: steps
// of --step (1e-4) inside each frame. Prints the worst payload distance from the reference, Newton
// iterations and substeps per frame, frame times (median, p99, worst) and the largest rates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/output/quantile.hpp"
#include "flexcond/scenes/closed_loop_arm.hpp"

using namespace flexcond;
using scenes::ClosedLoopArm;

int main(int argc, char** argv) {
  double kp = 2000, kd = 60, filter = 0.02, frame = 1e-3, t_end = 2.0, step = 0.0, rho = 0.8, h_ref = 5e-5;
  std::string integrator = "genalpha", newton = "per_step", csv;
  bool extrapolate = true, input_jumps = true, restart = false;
  int halvings = 4;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--no-extrapolate") extrapolate = false;
    else if (key == "--no-input-jumps") input_jumps = false;
    else if (key == "--restart") restart = true;
    if (key == "--no-extrapolate" || key == "--no-input-jumps" || key == "--restart") continue;
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", key.c_str());
      return 2;
    }
    const char* v = argv[++i];
    if (key == "--kp") kp = std::atof(v);
    else if (key == "--kd") kd = std::atof(v);
    else if (key == "--filter") filter = std::atof(v);
    else if (key == "--frame") frame = std::atof(v);
    else if (key == "--t-end") t_end = std::atof(v);
    else if (key == "--integrator") integrator = v;
    else if (key == "--step") step = std::atof(v);
    else if (key == "--rho") rho = std::atof(v);
    else if (key == "--newton") newton = v;
    else if (key == "--halvings") halvings = std::atoi(v);
    else if (key == "--reference-step") h_ref = std::atof(v);
    else if (key == "--csv") csv = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const ClosedLoopArm scene = scenes::make_closed_loop_arm();
  scenes::ArmController c;
  c.kp = kp;
  c.kd = kd;
  c.filter = filter;
  c.frame = frame;
  c.hold = scenes::arm_hold(scene);
  const int frames = static_cast<int>(std::lround(t_end / frame));

  const auto rk4_loop = [&](double h) {
    integrators::RK4<ClosedLoopArm> rk4(scene);
    const int n = std::max(1, static_cast<int>(std::lround(frame / h)));
    return scenes::run_closed_loop_arm(scene, c, frames, [&, n](auto& data, auto& s, int& it, int& sub) {
      for (int k = 0; k < n; ++k)
        if (const Status st = rk4.step(scene, data, s, frame / n).status; st != Status::ok) return st;
      it = 0;
      sub = n;
      return Status::ok;
    });
  };
  scenes::ArmRun run;
  if (integrator == "rk4") {
    run = rk4_loop(step > 0 ? step : 1e-4);
  } else {
    integrators::GeneralizedAlpha<ClosedLoopArm>::Options o;
    o.rho_inf = rho;
    o.newton_matrix = newton == "per_iteration" ? integrators::NewtonMatrix::per_iteration : integrators::NewtonMatrix::per_step;
    o.extrapolate = extrapolate;
    o.follow_input_jumps = input_jumps;
    o.max_halvings = halvings;
    integrators::GeneralizedAlpha<ClosedLoopArm> ga(scene, o);
    const int n = step > 0 ? std::max(1, static_cast<int>(std::lround(frame / step))) : 1;
    run = scenes::run_closed_loop_arm(scene, c, frames, [&, n](auto& data, auto& s, int& it, int& sub) {
      it = 0;
      sub = 0;
      if (restart) ga.reset();
      for (int k = 0; k < n; ++k) {
        const integrators::StepReport rep = ga.step(scene, data, s, frame / n);
        if (rep.status != Status::ok) return rep.status;
        it += rep.iterations;
        sub += rep.substeps > 1 ? rep.substeps : 0;
      }
      return Status::ok;
    });
  }
  const scenes::ArmRun ref = rk4_loop(h_ref);
  if (ref.status != Status::ok)
    std::printf("reference (RK4 %g s): %s at frame %d\n", h_ref, std::string(to_string(ref.status)).c_str(), ref.failed_frame);
  double amplitude = 0.0;
  for (const Vector3d& p : ref.payload) amplitude = std::max(amplitude, (p - ref.payload.front()).norm());
  long it_total = 0, frames_with_substeps = 0;
  int it_max = 0;
  for (std::size_t f = 0; f < run.iterations.size(); ++f) {
    it_total += run.iterations[f];
    it_max = std::max(it_max, run.iterations[f]);
    frames_with_substeps += integrator != "rk4" && run.substeps[f] > 0;
  }
  std::printf("closed_loop_arm: kp %g kd %g filter %g, %s", kp, kd, filter, integrator.c_str());
  if (integrator != "rk4")
    std::printf(" rho %g newton %s%s%s", rho, newton.c_str(), input_jumps ? "" : " no-input-jumps", restart ? " restart" : "");
  std::printf(": %s", std::string(to_string(run.status)).c_str());
  if (run.status != Status::ok) std::printf(" at frame %d (t = %.3f s)", run.failed_frame, run.failed_frame * frame);
  std::printf("\n  frames %zu, iterations mean %.2f max %d, frames with substeps %ld\n", run.iterations.size(),
              run.iterations.empty() ? 0.0 : double(it_total) / static_cast<double>(run.iterations.size()), it_max,
              frames_with_substeps);
  std::printf("  frame time median %.1f us, p99 %.1f us, worst %.1f us\n", output::quantile(run.frame_us, 0.5),
              output::quantile(run.frame_us, 0.99), output::quantile(run.frame_us, 1.0));
  std::printf("  payload against RK4 %g s: worst %.3e m over %zu frames (the payload moves up to %.3f m)\n", h_ref,
              scenes::worst_payload_gap(run, ref), std::min(run.payload.size(), ref.payload.size()), amplitude);
  std::printf("  largest body rates %.3g %.3g %.3g rad/s, modal rate %.3g (reference %.3g %.3g %.3g, %.3g)\n",
              run.max_body_rate[0], run.max_body_rate[1], run.max_body_rate[2], run.max_modal_rate, ref.max_body_rate[0],
              ref.max_body_rate[1], ref.max_body_rate[2], ref.max_modal_rate);
  if (!csv.empty()) {
    FILE* fp = std::fopen(csv.c_str(), "w");
    if (!fp) {
      std::fprintf(stderr, "cannot write %s\n", csv.c_str());
      return 1;
    }
    std::fprintf(fp, "t,x,y,z,ref_x,ref_y,ref_z,iterations\n");
    for (std::size_t f = 0; f < std::min(run.payload.size(), ref.payload.size()); ++f)
      std::fprintf(fp, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", static_cast<double>(f + 1) * frame, run.payload[f].x(),
                   run.payload[f].y(), run.payload[f].z(), ref.payload[f].x(), ref.payload[f].y(), ref.payload[f].z(),
                   run.iterations[f]);
    std::fclose(fp);
  }
  return run.status == Status::ok ? 0 : 1;
}
