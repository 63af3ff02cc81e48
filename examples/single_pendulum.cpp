// One flexible link (1 m steel, 20 elements, ECB modes) pinned at its root and released from
// horizontal: tip deflection relative to the rigid line through the pivot, versus time.
//
//   single_pendulum [--modes 2|4|8] [--t-end 1] [--step 1e-4]
//
// Writes results/single_pendulum.csv: t, angle of the frame [rad], tip deflection [m] (the tip's
// offset perpendicular to the frame's x axis, i.e. the elastic bending seen in the frame).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;

template <int NM>
int run(double t_end, double h) {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const auto scene = scenes::make_pendulum_chain<1, NM>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::RK4<SceneT> rk4(scene);
  std::filesystem::create_directories("results");
  std::ofstream csv("results/single_pendulum.csv");
  csv << "t,angle,tip_deflection\n";
  double max_defl = 0.0;
  const int steps = static_cast<int>(t_end / h + 0.5);
  for (int i = 0; i <= steps; ++i) {
    const Eigen::Matrix<double, NM, 1> a = s.q.template segment<NM>(7);
    const double deflection = (link.nodes[1].Phi * a).y();  // body-frame y of the tip
    const Matrix3d A = body::rotation_from_quaternion(s.q.template segment<4>(3));
    const double angle = std::atan2(A(1, 0), A(0, 0));
    max_defl = std::max(max_defl, std::abs(deflection));
    if (i % 10 == 0) csv << s.t << ',' << angle << ',' << deflection << '\n';
    if (i == steps) break;
    const integrators::StepReport rep = rk4.step(scene, data, s, h);
    if (rep.status != Status::ok) {
      std::fprintf(stderr, "step %d failed: %s\n", i, std::string(to_string(rep.status)).c_str());
      return 1;
    }
  }
  std::printf("single flexible pendulum, %d modes: max |tip deflection| = %.4e m over %g s; wrote "
              "results/single_pendulum.csv\n", NM, max_defl, t_end);
  return 0;
}

int main(int argc, char** argv) {
  int modes = 4;
  double t_end = 1.0, h = 1e-4;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--modes") modes = std::atoi(argv[i + 1]);
    else if (key == "--t-end") t_end = std::atof(argv[i + 1]);
    else if (key == "--step") h = std::atof(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  switch (modes) {
    case 2: return run<2>(t_end, h);
    case 4: return run<4>(t_end, h);
    case 8: return run<8>(t_end, h);
    default: std::fprintf(stderr, "--modes must be 2, 4 or 8\n"); return 2;
  }
}
