// The ten-link pendulum with links that come from an FE code: each link a 3D solid meshed with
// 20-node bricks, its matrices written by CalculiX, imported and reduced once by flexcond-reduce
// (interface points over the root and tip faces, 8 ECB modes), loaded here from its body file with
// its visual part. It runs next to the same chain of beam links of the same section (the default
// link, shipped as a generated header) and draws the solid chain as a VTK series for ParaView.
// Only run-time headers are included: this is what a target runs with a body made elsewhere.
// scripts/solid_link.sh makes the files and runs it.
//
//   solid_link_pendulum --body solid_link.fcbody [--visual solid_link.fcvis] [--t-end 2]
//                       [--step 1e-3] [--vtk DIR] [--every 20] [--csv FILE]
//
// Prints the tip of the last link of both chains every 0.25 s with their distance and the wall
// time per simulated second of each; with --vtk writes DIR/chain.pvd and a .vtu every --every
// steps; with --csv the tips and the middle of link 1 (the body's third node, a distributing
// point over its mid-section) every step.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "default_link_8.hpp"  // generated: flexcond-reduce --modes 8
#include "flexcond/body/body_file.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/output/csv.hpp"
#include "flexcond/output/progress.hpp"
#include "flexcond/output/visual_file.hpp"
#include "flexcond/output/vtk.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"

using namespace flexcond;

int main(int argc, char** argv) {
  std::string body_path, visual_path, vtk_dir, csv_path;
  double t_end = 2.0, h = 1e-3;
  int every = 20;
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", key.c_str());
      return 2;
    }
    const char* v = argv[i + 1];
    if (key == "--body") body_path = v;
    else if (key == "--visual") visual_path = v;
    else if (key == "--vtk") vtk_dir = v;
    else if (key == "--csv") csv_path = v;
    else if (key == "--t-end") t_end = std::atof(v);
    else if (key == "--step") h = std::atof(v);
    else if (key == "--every") every = std::atoi(v);
    else {
      std::fprintf(stderr, "unknown option %s (options: --body, --visual, --t-end, --step, --vtk, --every, --csv)\n", key.c_str());
      return 2;
    }
  }
  if (body_path.empty() || !(t_end > 0) || !(h > 0) || every < 1) {
    std::fprintf(stderr, "usage: solid_link_pendulum --body FILE [--visual FILE] [--t-end s] [--step s] [--vtk DIR] "
                         "[--every n] [--csv FILE]\n");
    return 2;
  }
  if (!vtk_dir.empty() && visual_path.empty()) {
    std::fprintf(stderr, "--vtk needs the body's visual part (--visual FILE)\n");
    return 2;
  }
  body::FlexibleBodyModel<8, double> solid;
  const body::BodyFileStatus loaded = body::load_body_file(body_path.c_str(), solid);
  if (!loaded.ok) {
    std::fprintf(stderr, "%s\n", loaded.message);
    return 1;
  }
  if (solid.nodes.size() < 2) {
    std::fprintf(stderr, "%s: the link needs a root (node 0) and a tip (node 1)\n", body_path.c_str());
    return 1;
  }
  output::VisualMesh visual;
  if (!visual_path.empty()) {
    const body::BodyFileStatus st = output::load_visual_file(visual_path.c_str(), visual);
    if (!st.ok) {
      std::fprintf(stderr, "%s\n", st.message);
      return 1;
    }
  }
  const body::FlexibleBodyModel<8, double> beam = flexcond_bodies::default_link_8();
  std::printf("solid link: %s, mass %.6f kg, first clamped frequency %.3f rad/s, %zu nodes", body_path.c_str(),
              solid.mass, std::sqrt(solid.omega2[0]), solid.nodes.size());
  if (!visual_path.empty()) std::printf(", %d mesh nodes", visual.num_nodes());
  std::printf("\n");
  std::printf("beam link:  default link, mass %.6f kg, first clamped frequency %.3f rad/s\n", beam.mass,
              std::sqrt(beam.omega2[0]));

  const auto solid_scene = scenes::make_pendulum_chain<10, 8>(solid);
  const auto beam_scene = scenes::make_pendulum_chain<10, 8>(beam);
  using SceneT = std::decay_t<decltype(solid_scene)>;
  system::SceneData<SceneT> solid_data(solid_scene), beam_data(beam_scene);
  system::State<SceneT> s = scenes::chain_initial_state(solid_scene), b = scenes::chain_initial_state(beam_scene);
  integrators::GeneralizedAlpha<SceneT> solid_ga(solid_scene), beam_ga(beam_scene);

  output::VtkSeries<SceneT>::Meshes meshes{};
  meshes.fill(&visual);
  output::VtkSeries<SceneT> vtk(vtk_dir, "chain", meshes);
  if (!vtk_dir.empty() && !vtk.write(s, 0.0)) {
    std::fprintf(stderr, "vtk: %s\n", vtk.message().c_str());
    return 1;
  }
  output::CsvWriter* csv = nullptr;
  output::CsvWriter csv_file(csv_path.empty() ? "/dev/null" : csv_path,
                             {"t", "solid_tip_x", "solid_tip_y", "beam_tip_x", "beam_tip_y", "solid_mid1_x", "solid_mid1_y"});
  if (!csv_path.empty()) {
    if (!csv_file.ok()) {
      std::fprintf(stderr, "csv: %s\n", csv_file.message().c_str());
      return 1;
    }
    csv = &csv_file;
  }
  const bool has_mid = solid.nodes.size() >= 3;
  if (csv && !has_mid) std::fprintf(stderr, "note: the body has no third node; the mid-link columns repeat the tip\n");

  std::printf("%8s  %24s  %24s  %10s\n", "t [s]", "solid tip (x, y) [m]", "beam tip (x, y) [m]", "|d| [m]");
  const int steps = static_cast<int>(std::lround(t_end / h));
  const int report = std::max(1, static_cast<int>(std::lround(0.25 / h)));
  double solid_wall = 0.0, beam_wall = 0.0;
  output::Progress progress(t_end);
  for (int i = 1; i <= steps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const integrators::StepReport rs = solid_ga.step(solid_scene, solid_data, s, h);
    const auto t1 = std::chrono::steady_clock::now();
    const integrators::StepReport rb = beam_ga.step(beam_scene, beam_data, b, h);
    const auto t2 = std::chrono::steady_clock::now();
    solid_wall += std::chrono::duration<double>(t1 - t0).count();
    beam_wall += std::chrono::duration<double>(t2 - t1).count();
    if (rs.status != Status::ok || rb.status != Status::ok) {
      progress.finish();
      std::fprintf(stderr, "step %d (t = %.4f s): solid %s, beam %s\n", i, s.t, std::string(to_string(rs.status)).c_str(),
                   std::string(to_string(rb.status)).c_str());
      return 1;
    }
    const Vector3d ts = system::read_node<9>(solid_scene, s, solid_ga.accelerations_at_end(), 1).position;
    const Vector3d tb = system::read_node<9>(beam_scene, b, beam_ga.accelerations_at_end(), 1).position;
    if (csv) {
      const Vector3d mid = system::read_node<0>(solid_scene, s, solid_ga.accelerations_at_end(), has_mid ? 2 : 1).position;
      csv->row({s.t, ts.x(), ts.y(), tb.x(), tb.y(), mid.x(), mid.y()});
    }
    if (!vtk_dir.empty() && i % every == 0 && !vtk.write(s, s.t)) {
      progress.finish();
      std::fprintf(stderr, "vtk: %s\n", vtk.message().c_str());
      return 1;
    }
    if (i % report == 0 || i == steps) {
      progress.finish();
      std::printf("%8.3f  (%10.6f, %10.6f)  (%10.6f, %10.6f)  %10.3e\n", s.t, ts.x(), ts.y(), tb.x(), tb.y(), (ts - tb).norm());
    }
    progress.update(s.t);
  }
  progress.finish();
  std::printf("wall time per simulated second: solid links %.3f s, beam links %.3f s (generalized-alpha, h = %g s)\n",
              solid_wall / t_end, beam_wall / t_end, h);
  if (!vtk_dir.empty()) std::printf("wrote %s (%d frames)\n", vtk.pvd_path().c_str(), vtk.frames());
  if (csv) std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
