// A spatial arm that is not the pendulum: three bodies of three kinds, three joint kinds with
// their own frames and axes, an actuator driven by a sampled PD loop, sensors, assembly from a
// rough pose, and the deformed meshes written for ParaView. docs/guide.md walks through it.
//
//   body 0, upper arm: aluminium beam, 0.8 m, 10 elements, 4 ECB modes, reduced in process;
//   body 1, forearm:   steel solid, 0.6 m x 0.03 m x 0.03 m, 12 x 2 x 2 twenty-node bricks meshed
//                      here, its matrices written by CalculiX, imported with interface points over
//                      its end faces, 4 ECB modes; it hangs from the arm's tip;
//   body 2, payload:   a rigid steel block, 0.1 m x 0.1 m x 0.1 m (a zero-mode body);
//   shoulder: revolute to the ground about global y, driven by a PD torque every 1 ms frame;
//   elbow: spherical; wrist: revolute about the forearm's axis. Gravity along -z, 1 % modal
//   damping. Generalized-alpha at the frame rate.
//
//   spatial_arm [--t-end 3] [--step 1e-3] [--rho-inf 0.6] [--kp 800] [--kd 60] [--filter 0.02]
//               [--work results/spatial_arm] [--ccx ccx] [--vtk] [--every 20] [--beam-forearm]
//
// The PD loop (with a gravity feed-forward) closes near 10 rad/s, far below the arm's first
// mode; its rate is low-passed (--filter, s) because the rate at a flexible link's root carries
// the link's modes. --beam-forearm: the forearm as a beam of the same section, for comparison.
//
// Writes WORK/arm.csv (t, shoulder angle, reference, torque, payload x, y, z) and with --vtk the
// series WORK/arm.pvd. Exit status 0 when every frame stepped.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <numbers>
#include <string>

#include "flexcond/effects/damping.hpp"
#include "flexcond/effects/gravity.hpp"
#include "flexcond/effects/loads.hpp"
#include "flexcond/import/calculix.hpp"
#include "flexcond/import/calculix_deck.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/output/csv.hpp"
#include "flexcond/output/vtk.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/reduction/modal_basis.hpp"
#include "flexcond/reduction/visual_export.hpp"
#include "flexcond/scenes/flexible_link.hpp"
#include "flexcond/system/assembly.hpp"
#include "flexcond/system/scene.hpp"
#include "flexcond/system/sensors.hpp"

using namespace flexcond;

namespace {
/// A joint frame whose z axis (a revolute joint's axis) is `axis`, one of the unit vectors.
Matrix3d frame_about(const Vector3d& axis) {
  Matrix3d f;
  f.col(2) = axis;
  f.col(0) = axis.unitOrthogonal();
  f.col(1) = f.col(2).cross(f.col(0));
  return f;
}
}  // namespace

int main(int argc, char** argv) {
  double t_end = 3.0, h = 1e-3, rho_inf = 0.6, kp = 800.0, kd = 60.0, filter = 0.02;
  std::string work = "results/spatial_arm", ccx = "ccx";
  bool write_vtk = false, beam_forearm = false;
  int every = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--vtk") {
      write_vtk = true;
      continue;
    }
    if (key == "--beam-forearm") {  // the forearm as a beam of the same section instead
      beam_forearm = true;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n", key.c_str());
      return 2;
    }
    const char* v = argv[++i];
    if (key == "--t-end") t_end = std::atof(v);
    else if (key == "--step") h = std::atof(v);
    else if (key == "--rho-inf") rho_inf = std::atof(v);
    else if (key == "--kp") kp = std::atof(v);
    else if (key == "--kd") kd = std::atof(v);
    else if (key == "--filter") filter = std::atof(v);
    else if (key == "--work") work = v;
    else if (key == "--ccx") ccx = v;
    else if (key == "--every") every = std::atoi(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(work);

  // The bodies (set-up wing: runs once, before the loop).
  scenes::LinkSpec arm_spec;
  arm_spec.length = 0.8;
  arm_spec.elements = 10;
  arm_spec.material = fem::Material::from_poisson(7.0e10, 0.33, 2700.0);
  arm_spec.section = fem::Section::rectangle(0.04, 0.03);
  const body::FlexibleBodyModel<4, double> arm = scenes::make_link<4>(arm_spec);
  const fem::FEModel arm_fe = scenes::detail::link_fe(arm_spec);
  const output::VisualMesh arm_mesh = reduction::visual_mesh(scenes::detail::link_mesh(arm_spec), arm_fe,
                                                             scenes::detail::link_basis(arm_spec, arm_fe, 4), 4);

  body::FlexibleBodyModel<4, double> forearm;
  output::VisualMesh forearm_mesh;
  try {
    // [import] A solid from CalculiX: mesh, matrix run, import, interface points, reduction.
    import::write_brick_link_mesh(work + "/forearm_mesh.inp", {0.6, 0.03, 0.03, 12, 2, 2, 2.0e11, 0.3, 7800.0});
    import::write_matrix_run(work + "/forearm.inp", "forearm_mesh.inp");
    import::run_calculix(ccx, work, "forearm");
    const import::FEPart part = import::read_calculix(work + "/forearm");
    const std::vector<fem::InterfacePoint> points = {part.point("ROOT"), part.point("TIP")};
    reduction::ReductionSpec spec;  // ECB
    spec.reference_node = 0;        // points[0]: clamped to the body frame
    spec.boundary_nodes = {1};      // points[1]: the Craig-Bampton interface
    spec.kept_modes = 4;
    const reduction::ModalBasis basis = reduction::reduce(part.fe, points, spec);
    forearm = reduction::make_body_model<4>(
        part.fe, basis, {reduction::AttachmentSpec::at_point(0), reduction::AttachmentSpec::at_point(1)});
    forearm_mesh = reduction::visual_mesh(part.fe, basis, 4, part.cell_types, part.cell_nodes);
    // [import end]
  } catch (const std::exception& e) {
    std::fprintf(stderr, "spatial_arm: %s\n", e.what());
    return 1;
  }
  if (beam_forearm) {
    scenes::LinkSpec fs;
    fs.length = 0.6;
    fs.elements = 12;
    fs.section = fem::Section::rectangle(0.03, 0.03);
    forearm = scenes::make_link<4>(fs);
    const fem::FEModel fe = scenes::detail::link_fe(fs);
    forearm_mesh = reduction::visual_mesh(scenes::detail::link_mesh(fs), fe, scenes::detail::link_basis(fs, fe, 4), 4);
  }

  scenes::LinkSpec block;
  block.length = 0.1;
  block.elements = 1;
  block.section = fem::Section::rectangle(0.1, 0.1);
  const body::FlexibleBodyModel<0, double> payload = scenes::make_link<0>(block);
  const fem::FEModel block_fe = scenes::detail::link_fe(block);
  const output::VisualMesh payload_mesh =
      reduction::visual_mesh(scenes::detail::link_mesh(block), block_fe, reduction::ModalBasis{}, 0);

  // [scene] Joints with their frames: a revolute joint turns about its frame_i's z axis.
  joints::Revolute<joints::ground, 0> shoulder;
  shoulder.node_j = 0;                                   // the arm's root
  shoulder.frame_i = frame_about(Vector3d::UnitY());     // in the ground anchor's frame
  shoulder.frame_j = frame_about(Vector3d::UnitY());     // in the arm's root node frame
  joints::Spherical<0, 1> elbow;
  elbow.node_i = 1;                                      // the arm's tip
  elbow.node_j = 0;                                      // the forearm's root point
  joints::Revolute<1, 2> wrist;
  wrist.node_i = 1;                                      // the forearm's tip point
  wrist.node_j = 0;                                      // the payload's root
  wrist.frame_i = frame_about(Vector3d::UnitX());        // about the forearm's axis
  wrist.frame_j = frame_about(Vector3d::UnitX());
  const auto scene = system::make_scene(
      boost::hana::make_tuple(arm, forearm, payload), boost::hana::make_tuple(shoulder, elbow, wrist),
      boost::hana::make_tuple(effects::Gravity{Vector3d(0, 0, -9.81)}, effects::JointActuator<0>{},
                              effects::ModalDamping<>{0.0, 0.0, 0.01}));
  using SceneT = std::decay_t<decltype(scene)>;
  // [scene end]

  // [assembly] A rough pose: the arm level, the forearm hanging from the elbow (its x axis down),
  // 2 cm off and tilted; the payload off the wrist.
  system::State<SceneT> state = system::initial_state(scene);
  const Quaternion<double> down(AngleAxis<double>(std::numbers::pi / 2, Vector3d::UnitY()));
  state.position(1) = Vector3d(0.82, -0.01, 0.015);
  state.set_rotation(1, Quaternion<double>(AngleAxis<double>(0.05, Vector3d::UnitX())) * down);
  state.position(2) = Vector3d(0.81, 0.02, -0.62);
  state.set_rotation(2, down);
  system::SceneData<SceneT> data(scene);
  integrators::GeneralizedAlpha<SceneT>::Options ga_options;
  ga_options.rho_inf = rho_inf;  // numerical damping of the modes the 1 ms frame cannot resolve
  integrators::GeneralizedAlpha<SceneT> integrator(scene, ga_options);
  system::State<SceneT> trial = state;
  const integrators::StepReport refused = integrator.step(scene, data, trial, h);
  std::printf("rough pose: step %s (constraint violation %.3g)\n", std::string(to_string(refused.status)).c_str(),
              refused.constraint_violation);
  system::AssemblyOptions assembly;
  system::fix_pose<SceneT>(assembly, 0);  // the arm stays where it is
  const system::AssemblyReport assembled = system::assemble(scene, state, assembly);
  std::printf("assembled: %s in %d corrections, residual %.1e, moved %.3g, Jacobian rank %d of %d rows\n",
              std::string(to_string(assembled.status)).c_str(), assembled.iterations, assembled.position_residual,
              assembled.correction, assembled.rank, SceneT::nc);
  if (assembled.status != Status::ok) return 1;
  // [assembly end]

  output::VtkSeries<SceneT> vtk(work, "arm", {&arm_mesh, &forearm_mesh, &payload_mesh});
  if (write_vtk && !vtk.write(state, 0.0)) {
    std::fprintf(stderr, "vtk: %s\n", vtk.message().c_str());
    return 1;
  }
  output::CsvWriter csv(work + "/arm.csv", {"t", "shoulder", "reference", "torque", "payload_x", "payload_y", "payload_z"});
  if (!csv.ok()) {
    std::fprintf(stderr, "csv: %s\n", csv.message().c_str());
    return 1;
  }

  // [loop] One frame: sensors, controller, input, step.
  const auto reference = [](double t) {  // lower the arm by 0.3 rad at 0.5 Hz, eased in over 1 s
    const double ease = t < 1.0 ? t * t * (3.0 - 2.0 * t) : 1.0;
    return 0.3 * ease * std::sin(std::numbers::pi * t);
  };
  const int frames = static_cast<int>(std::lround(t_end / h));
  // Gravity feed-forward: the static shoulder torque of the arm and the weight hanging at its tip.
  const double hold = 9.81 * (arm.first_moment.x() + (forearm.mass + payload.mass) * arm_spec.length);
  double rate_filtered = 0.0, worst_error = 0.0;
  for (int f = 1; f <= frames; ++f) {
    const system::JointMotion<double> q0 = system::revolute_motion<0>(scene, state);
    rate_filtered += h / (filter + h) * (q0.rate - rate_filtered);
    const double ref = reference(state.t), ref_rate = (reference(state.t + 1e-6) - reference(state.t - 1e-6)) / 2e-6;
    const double torque = kp * (ref - q0.angle) + kd * (ref_rate - rate_filtered) - hold * std::cos(q0.angle);
    data.input_of<effects::JointActuator<0>>()[0] = torque;
    const integrators::StepReport rep = integrator.step(scene, data, state, h);
    if (rep.status != Status::ok) {
      std::fprintf(stderr, "frame %d (t = %.3f s): %s\n", f, state.t, std::string(to_string(rep.status)).c_str());
      return 1;
    }
    const Vector3d p = system::read_node<2>(scene, state, integrator.accelerations_at_end(), 0).position;
    csv.row({state.t, q0.angle, ref, torque, p.x(), p.y(), p.z()});

    if (state.t > 1.0) worst_error = std::max(worst_error, std::abs(ref - q0.angle));
    if (write_vtk && f % every == 0 && !vtk.write(state, state.t)) {
      std::fprintf(stderr, "vtk: %s\n", vtk.message().c_str());
      return 1;
    }
  }
  // [loop end]
  const system::Wrench<double> elbow_load = system::joint_reaction<1>(scene, data, integrator.multipliers_at_end());
  const Vector3d p = system::read_node<2>(scene, state, integrator.accelerations_at_end(), 0).position;
  std::printf("spatial arm: %d frames of %g s, rho_inf %g, shoulder tracking error after 1 s: worst %.3e rad\n", frames,
              h, rho_inf, worst_error);
  std::printf("at t = %.3f s: payload at (%.4f, %.4f, %.4f) m, elbow force %.2f N, wrist angle %.4f rad\n", state.t,
              p.x(), p.y(), p.z(), elbow_load.force.norm(), system::revolute_motion<2>(scene, state).angle);
  std::printf("wrote %s/arm.csv%s%s\n", work.c_str(), write_vtk ? ", " : "", write_vtk ? vtk.pvd_path().c_str() : "");
  return 0;
}
