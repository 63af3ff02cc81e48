// A hardware-in-the-loop style control loop on the ten-link flexible pendulum: every 1 ms frame
// reads sensors (joint 0 angle and rate, the tip of link 10, the reaction at the pivot), computes
// a PD torque for joint 0 tracking a reference swing, writes it to the scene's input block, and
// takes one generalized-alpha step. Only run-time headers are included and no set-up library is
// linked, as on an embedded target: the link model is the default link reduced once at build time
// by flexcond-reduce and compiled in as data (default_link_8.hpp, flexcond_add_body in CMake).
//
//   hil_loop [--t-end 5] [--step 1e-3] [--kp 2000] [--kd 60] [--filter 0.02] [--realtime k]
//
// --realtime k (k >= 1) steps with generalized-alpha's fixed-cost scheme of k Newton iterations
// (GeneralizedAlpha::real_time(k): the same work in every frame) instead of Newton to its
// tolerance; 0 (the default) is Newton to its tolerance. The default gains keep the loop within what a
// 1 ms frame carries: Newton takes 2.17 iterations a frame and the scheme tracks as well (rms 2.9e-2 rad
// either way). Stiffer gains track closer and cost the frame budget: at --kp 5000 --kd 100 the rms
// error halves (1.3e-2 rad), but Newton takes 19 iterations a frame on average, 817 of 5000 frames need
// substeps (frames past 1 ms), and the scheme's fixed iterations (2 to 4 measured) diverge within 32
// frames. The frame loop prints its iteration counts to check a loop for this. One iteration
// (--realtime 1, which also sets rho_inf 0.7) does not carry even the default gains: measured, the
// step of frame 46 fails (not_converged).
//
// The derivative acts on the joint rate low-passed with time constant --filter (s): the rate
// sensor at a flexible link's root sees the link's stiff modes, which a sampled (zero-order
// hold) rate feedback at 1 ms would destabilise; every real drive filters it the same way.
//
// Prints the worst, 99th-percentile and median wall time per frame (sensors + controller +
// step) and the tracking error; writes results/hil_loop.csv: t, angle, reference, torque,
// tip x, tip y, pivot reaction x, pivot reaction y.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "flexcond/effects/damping.hpp"
#include "flexcond/effects/loads.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"
#include "default_link_8.hpp"  // generated: flexcond-reduce --modes 8

using namespace flexcond;

int main(int argc, char** argv) {
  double t_end = 5.0, h = 1e-3, kp = 2000.0, kd = 60.0, filter = 0.02;
  int real_time = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const double value = std::atof(argv[i + 1]);
    if (key == "--t-end") t_end = value;
    else if (key == "--step") h = value;
    else if (key == "--kp") kp = value;
    else if (key == "--kd") kd = value;
    else if (key == "--filter") filter = value;
    else if (key == "--realtime") real_time = static_cast<int>(value);
    else {
      std::fprintf(stderr, "unknown option %s (options: --t-end, --step, --kp, --kd, --filter, --realtime)\n", argv[i]);
      return 2;
    }
  }
  if (!(t_end > 0) || !(h > 0) || !(filter >= 0) || real_time < 0) {
    std::fprintf(stderr, "--t-end and --step must be positive, --filter and --realtime not negative\n");
    return 2;
  }
  // Scene: gravity (effect 0), an actuator on joint 0, the pivot (effect 1, one input), and 1 %
  // structural damping on every mode (effect 2).
  const auto scene = scenes::make_pendulum_chain<10, 8>(
      flexcond_bodies::default_link_8(), boost::hana::make_tuple(effects::Gravity{}, effects::JointActuator<0>{},
                                                         effects::ModalDamping<>{0.0, 0.0, 0.01}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> state = scenes::chain_initial_state(scene, 1.0, -std::numbers::pi / 2);  // hanging
  using Integrator = integrators::GeneralizedAlpha<SceneT>;
  Integrator integrator(scene, real_time > 0 ? Integrator::real_time(real_time) : typename Integrator::Options{});

  // Reference: swing link 1 by 0.4 rad at 0.5 Hz about the hanging position, eased in over 1 s.
  const auto reference = [](double t) {
    const double ease = t < 1.0 ? t * t * (3.0 - 2.0 * t) : 1.0;
    return -std::numbers::pi / 2 + 0.4 * ease * std::sin(std::numbers::pi * t);
  };
  const auto reference_rate = [&](double t) { return (reference(t + 1e-6) - reference(t - 1e-6)) / 2e-6; };
  const int frames = static_cast<int>(std::lround(t_end / h));
  std::vector<double> frame_us(static_cast<std::size_t>(frames));
  std::filesystem::create_directories("results");
  std::ofstream csv("results/hil_loop.csv");
  csv << "t,angle,reference,torque,tip_x,tip_y,reaction_x,reaction_y\n";
  double worst_error = 0.0, sum_sq = 0.0, rate_filtered = 0.0;
  long iterations = 0, substepped = 0;
  int most_iterations = 0;
  for (int f = 0; f < frames; ++f) {
    const auto start = std::chrono::steady_clock::now();
    // Sensors: the state the last step committed, with that step's accelerations and multipliers.
    const system::JointMotion<double> pivot = system::revolute_motion<0>(scene, state);
    const system::NodeReading<double> tip =
        system::read_node<9>(scene, state, integrator.accelerations_at_end(), 1);
    const system::Wrench<double> reaction =
        f > 0 ? system::joint_reaction<0>(scene, data, integrator.multipliers_at_end()) : system::Wrench<double>{};
    // Controller: PD on the pivot angle, the rate low-passed (first order, time constant `filter`).
    rate_filtered += h / (filter + h) * (pivot.rate - rate_filtered);
    const double error = reference(state.t) - pivot.angle;
    const double torque = kp * error + kd * (reference_rate(state.t) - rate_filtered);
    data.input<1>()[0] = torque;
    const integrators::StepReport rep = integrator.step(scene, data, state, h);
    const auto stop = std::chrono::steady_clock::now();
    if (rep.status != Status::ok) {
      std::fprintf(stderr, "frame %d (t = %.3f s): %s\n", f, state.t, std::string(to_string(rep.status)).c_str());
      return 1;
    }
    frame_us[static_cast<std::size_t>(f)] = std::chrono::duration<double, std::micro>(stop - start).count();
    iterations += rep.iterations;
    most_iterations = std::max(most_iterations, rep.iterations);
    substepped += rep.substeps > 1;
    if (state.t > 1.0) {
      worst_error = std::max(worst_error, std::abs(error));
      sum_sq += error * error;
    }
    if (f % 10 == 0)
      csv << state.t << ',' << pivot.angle << ',' << reference(state.t) << ',' << torque << ',' << tip.position.x()
          << ',' << tip.position.y() << ',' << reaction.force.x() << ',' << reaction.force.y() << '\n';
  }
  std::vector<double> sorted = frame_us;
  std::sort(sorted.begin(), sorted.end());
  const auto at = [&](double p) { return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))]; };
  const int tracked = std::max(1, frames - static_cast<int>(std::lround(1.0 / h)));
  std::printf("hil loop: ten links x 8 modes, generalized-alpha%s h = %g s, %d frames, PD kp %g kd %g\n",
              real_time > 0 ? (" (fixed-cost real-time scheme, " + std::to_string(real_time) + " iterations)").c_str() : "",
              h, frames, kp, kd);
  std::printf("frame time (sensors + controller + step): median %.1f us, 99th percentile %.1f us, worst %.1f us\n",
              at(0.5), at(0.99), sorted.back());
  std::printf("Newton iterations a frame: %.2f on average, %d at most; %ld frames in substeps\n",
              static_cast<double>(iterations) / frames, most_iterations, substepped);
  std::printf("pivot tracking error after the first second: rms %.3e rad, worst %.3e rad\n",
              std::sqrt(sum_sq / tracked), worst_error);
  std::printf("wrote results/hil_loop.csv\n");
  return 0;
}
