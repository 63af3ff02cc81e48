#pragma once
// A user's closed loop on a flexible arm, the suite's hard case for sampled control: an aluminium
// arm (0.8 m, 0.04 x 0.03 m, 10 beam elements, 4 ECB modes) on a revolute joint to the ground
// about global y, a steel link (0.6 m, 0.03 x 0.03 m, 8 elements, 4 modes) on a spherical joint at
// the arm's tip, a rigid 0.1 m steel cube on a revolute joint about the link's axis; gravity along
// -z, 1 % modal damping. Each frame a PD torque on the shoulder is computed from
// system::revolute_motion (the rate low-pass filtered) and held over the frame, tracking
// 0.3 sin(pi t) with a gravity feed-forward. examples/closed_loop_arm and
// tests/integrators/test_closed_loop.cpp run it. Set-up wing (it builds the links).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "flexcond/effects/damping.hpp"
#include "flexcond/effects/gravity.hpp"
#include "flexcond/effects/loads.hpp"
#include "flexcond/integrators/instantiate.hpp"
#include "flexcond/scenes/flexible_link.hpp"
#include "flexcond/system/assembly.hpp"
#include "flexcond/system/scene.hpp"
#include "flexcond/system/sensors.hpp"

namespace flexcond::scenes {

namespace detail {
/// A joint frame whose z axis (a revolute joint's axis) is `axis`.
inline Matrix3d frame_about(const Vector3d& axis) {
  Matrix3d f;
  f.col(2) = axis;
  f.col(0) = axis.unitOrthogonal();
  f.col(1) = f.col(2).cross(f.col(0));
  return f;
}
}  // namespace detail

inline auto make_closed_loop_arm() {
  LinkSpec arm;
  arm.length = 0.8;
  arm.elements = 10;
  arm.material = fem::Material::from_poisson(7.0e10, 0.33, 2700.0);
  arm.section = fem::Section::rectangle(0.04, 0.03);
  LinkSpec link;  // steel (the default material)
  link.length = 0.6;
  link.elements = 8;
  link.section = fem::Section::rectangle(0.03, 0.03);
  LinkSpec cube;
  cube.length = 0.1;
  cube.elements = 1;
  cube.section = fem::Section::rectangle(0.1, 0.1);
  joints::Revolute<joints::ground, 0> shoulder;
  shoulder.node_j = 0;
  shoulder.frame_i = detail::frame_about(Vector3d::UnitY());
  shoulder.frame_j = detail::frame_about(Vector3d::UnitY());
  joints::Spherical<0, 1> elbow;
  elbow.node_i = 1;
  elbow.node_j = 0;
  joints::Revolute<1, 2> wrist;
  wrist.node_i = 1;
  wrist.node_j = 0;
  wrist.frame_i = detail::frame_about(Vector3d::UnitX());
  wrist.frame_j = detail::frame_about(Vector3d::UnitX());
  return system::make_scene(
      boost::hana::make_tuple(make_link<4>(arm), make_link<4>(link), make_link<0>(cube)),
      boost::hana::make_tuple(shoulder, elbow, wrist),
      boost::hana::make_tuple(effects::Gravity{Vector3d(0, 0, -9.81)}, effects::JointActuator<0>{},
                              effects::ModalDamping<>{0.0, 0.0, 0.01}));
}
using ClosedLoopArm = decltype(make_closed_loop_arm());

/// The arm level along x at rest, the link hanging from its tip, the cube below; assembled.
inline system::State<ClosedLoopArm> closed_loop_arm_start(const ClosedLoopArm& scene) {
  system::State<ClosedLoopArm> s = system::initial_state(scene);
  const Quaternion<double> down(AngleAxis<double>(std::numbers::pi / 2, Vector3d::UnitY()));
  s.position(1) = Vector3d(0.8, 0.0, 0.0);
  s.set_rotation(1, down);
  s.position(2) = Vector3d(0.8, 0.0, -0.6);
  s.set_rotation(2, down);
  system::AssemblyOptions opt;
  system::fix_pose<ClosedLoopArm>(opt, 0);
  if (system::assemble(scene, s, opt).status != Status::ok)
    throw std::runtime_error("flexcond: the closed-loop arm's start pose does not assemble");
  return s;
}

/// The sampled PD law with its first-order rate filter (state: the filtered rate).
struct ArmController {
  double kp = 2000.0, kd = 60.0, filter = 0.02, frame = 1e-3;
  double hold = 0.0;  ///< gravity feed-forward (N m at the level pose), arm_hold()
  double rate_filtered = 0.0;
  double amplitude = 0.3;  ///< of the reference amplitude sin(pi t) (rad); 0 holds the arm level
  double reference(double t) const noexcept { return amplitude * std::sin(std::numbers::pi * t); }
  double torque(const ClosedLoopArm& scene, const system::State<ClosedLoopArm>& s) noexcept {
    const system::JointMotion<double> q0 = system::revolute_motion<0>(scene, s);
    rate_filtered += frame / (filter + frame) * (q0.rate - rate_filtered);
    const double ref_rate = amplitude * std::numbers::pi * std::cos(std::numbers::pi * s.t);
    return kp * (reference(s.t) - q0.angle) + kd * (ref_rate - rate_filtered) - hold * std::cos(q0.angle);
  }
};

/// The static shoulder torque of the level arm with the link and cube hanging at its tip.
inline double arm_hold(const ClosedLoopArm& scene) {
  namespace hana = boost::hana;
  return 9.81 * (body::model_of(hana::at_c<0>(scene.bodies)).first_moment.x() +
                 (body::model_of(hana::at_c<1>(scene.bodies)).mass + body::model_of(hana::at_c<2>(scene.bodies)).mass) * 0.8);
}

/// One run of `frames` frames: per frame the controller's torque is set and held while
/// step(data, state, iterations, substeps) advances one frame.
struct ArmRun {
  std::vector<Vector3d> payload;        ///< the cube's root point after each frame
  std::vector<double> frame_us;         ///< wall time of each frame's step
  std::vector<int> iterations, substeps;
  Status status = Status::ok;
  int failed_frame = -1;
  double max_body_rate[3] = {0, 0, 0};  ///< largest angular rate of each body (rad/s)
  double max_modal_rate = 0.0;          ///< largest modal rate of the arm and the link
};

template <class Step>
ArmRun run_closed_loop_arm(const ClosedLoopArm& scene, ArmController c, int frames, Step&& step) {
  ArmRun r;
  system::SceneData<ClosedLoopArm> data(scene);
  system::State<ClosedLoopArm> s = closed_loop_arm_start(scene);
  for (int f = 0; f < frames; ++f) {
    data.input_of<effects::JointActuator<0>>()[0] = c.torque(scene, s);
    int it = 0, sub = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const Status st = step(data, s, it, sub);
    const auto t1 = std::chrono::steady_clock::now();
    if (st != Status::ok) {
      r.status = st;
      r.failed_frame = f;
      return r;
    }
    r.frame_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    r.iterations.push_back(it);
    r.substeps.push_back(sub);
    r.payload.push_back(system::read_node<2>(scene, s, 0).position);
    for (int b = 0; b < 3; ++b) r.max_body_rate[b] = std::max(r.max_body_rate[b], s.angular_velocity(b).norm());
    r.max_modal_rate =
        std::max({r.max_modal_rate, s.v.segment<4>(ClosedLoopArm::v_offset(0) + 6).cwiseAbs().maxCoeff(),
                  s.v.segment<4>(ClosedLoopArm::v_offset(1) + 6).cwiseAbs().maxCoeff()});
  }
  return r;
}

/// The largest payload distance between two runs over their common frames.
inline double worst_payload_gap(const ArmRun& a, const ArmRun& b) {
  double worst = 0.0;
  for (std::size_t f = 0; f < std::min(a.payload.size(), b.payload.size()); ++f)
    worst = std::max(worst, (a.payload[f] - b.payload[f]).norm());
  return worst;
}

}  // namespace flexcond::scenes

// Targets that link support/closed_loop_arm_steps.cpp (the example, the test, the latency bench)
// define FLEXCOND_CLOSED_LOOP_ARM_PRECOMPILED and take the arm's integrators from there; everyone
// else instantiates them where used, so the header stays self-contained.
#ifdef FLEXCOND_CLOSED_LOOP_ARM_PRECOMPILED
FLEXCOND_EXTERN_INTEGRATORS(flexcond::scenes::ClosedLoopArm)
#endif
