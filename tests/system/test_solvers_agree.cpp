// The three acceleration solvers -- conventional augmented LU, condensed dense (seed Eq. 1-2)
// and condensed structured (Schur complement along the topology) -- solve the same equations,
// so they must agree at any state: chains of 1, 2 and 10 bodies, a branched tree and a closed
// loop (spatial RSSR four-bar, whose closure joint is eliminated last). Joint frames, anchor
// frames and offsets at scene level: a re-expressed scene moves as the plain one, and tilted,
// offset hinges on flexible nodes hold and keep the energy.
#include <doctest/doctest.h>

#include <type_traits>
#include <utility>
#include <vector>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/runs.hpp"
#include "support/pendulum_tip.hpp"
#include "support/placement.hpp"
#include "support/random_state.hpp"
#include "support/four_bar.hpp"
#include "support/solver_agreement.hpp"

using namespace flexcond;
using solvers::Solver;

namespace {
constexpr int NM = 4;
// Joint frames and offsets at scene level (the last two test cases). Measured: re-expressed
// scene 7.5e-15 m (tip), 1.3e-15 rad (angle) over 0.3 s; tilted, offset hinges: energy drift
// 6.0e-12 of the peak kinetic energy (RK4 at 0.1 ms), joint violation 2.0e-14. Bounds: round-off
// grown by the swing, 130x (the re-expressed products differ in the last bits), and 10x / 100x.
constexpr double FRAMED_TOL = 1e-12, TILTED_ENERGY_TOL = 6e-11, TILTED_VIOLATION_TOL = 2e-12;

template <class SceneT>
void check_agreement(const SceneT& scene, int trials = 5) {
  system::SceneData<SceneT> data(scene);
  for (int t = 0; t < trials; ++t) {
    const system::State s = test::random_state(scene, 100 + t);
    Eigen::VectorXd vdot[3], lambda[3];
    const Solver solvers_list[3] = {Solver::conventional, Solver::condensed_dense, Solver::condensed_structured};
    for (int k = 0; k < 3; ++k) {
      REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
      REQUIRE(solvers::solve(scene, data, solvers_list[k]) == Status::ok);
      vdot[k] = data.v_dot;
      lambda[k] = data.lambda;
    }
    // All three are backward-stable factorisations of systems with condition ~1e6 here, so
    // they agree to ~1e-11 of the solution's size; 1e-10 leaves a margin.
    for (int k = 1; k < 3; ++k) {
      INFO("solver " << solvers::to_string(solvers_list[k]) << ", trial " << t);
      CHECK((vdot[k] - vdot[0]).norm() <= 1e-10 * vdot[0].norm());
      if (SceneT::nc > 0) CHECK((lambda[k] - lambda[0]).norm() <= 1e-10 * lambda[0].norm());
    }
  }
}

Matrix3d rot_z(double angle) { return Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix(); }
}  // namespace

TEST_CASE("solvers agree: chains of 1, 2 and 10 flexible links") {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  check_agreement(scenes::make_pendulum_chain<1, NM>(link));
  check_agreement(scenes::make_pendulum_chain<2, NM>(link));
  check_agreement(scenes::make_pendulum_chain<10, NM>(link));
}

TEST_CASE("solvers agree: branched tree and a rigid (NM = 0) chain on the same code path") {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const body::FlexibleBodyModel<0, double> rigid = scenes::make_link<0>({});
  namespace hana = boost::hana;
  using joints::ground;
  // Body 0 on the ground; bodies 1 and 2 both hang from body 0's tip; body 3 (rigid) from body 1.
  auto tree = system::make_scene(
      hana::make_tuple(link, link, link, rigid),
      hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}},
                       joints::Spherical<0, 2>{1, 0, {}}, joints::Revolute<1, 3>{1, 0, {}}),
      hana::make_tuple(effects::Gravity{}));
  check_agreement(tree);
  CHECK(solvers::BlockCholesky<decltype(tree)>::num_closure_joints() == 0);
  check_agreement(scenes::make_pendulum_chain<3, 0>(rigid));
}

TEST_CASE("solvers agree: closed loop (flexible RSSR four-bar)") {
  auto loop = test::rssr_four_bar(scenes::make_link<NM>({}));
  system::SceneData<decltype(loop)> data(loop);
  CHECK(solvers::BlockCholesky<decltype(loop)>::num_closure_joints() == 1);
  CHECK(solvers::BlockCholesky<decltype(loop)>::elimination_order()[3] == 3);  // the closure is eliminated last
  check_agreement(loop);
  // And at an assembled square configuration (links up, across, down).
  const system::State s = test::four_bar_square(loop);
  REQUIRE(system::evaluate(loop, data, s.q, s.v) == Status::ok);
  CHECK(data.value.cwiseAbs().maxCoeff() < 1e-12);
  Eigen::VectorXd ref;
  for (Solver sv : {Solver::conventional, Solver::condensed_dense, Solver::condensed_structured}) {
    REQUIRE(system::evaluate(loop, data, s.q, s.v) == Status::ok);
    REQUIRE(solvers::solve(loop, data, sv) == Status::ok);
    if (ref.size() == 0) ref = data.v_dot;
    CHECK((data.v_dot - ref).norm() <= 1e-10 * ref.norm());
  }
}

TEST_CASE("dependent constraints are reported, not solved into garbage") {
  // A planar revolute four-bar is overconstrained in 3D (three out-of-plane rows are redundant):
  // every solver must say singular_matrix.
  const body::FlexibleBodyModel<0, double> rigid = scenes::make_link<0>({});
  namespace hana = boost::hana;
  using joints::ground;
  joints::GroundAnchor<double> far_pivot;
  far_pivot.point = Vector3d(1.0, 0.0, 0.0);
  auto planar = system::make_scene(
      hana::make_tuple(rigid, rigid, rigid),
      hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}},
                       joints::Revolute<1, 2>{1, 0, {}}, joints::Revolute<2, ground>{1, 0, far_pivot}),
      hana::make_tuple(effects::Gravity{}));
  system::SceneData<decltype(planar)> data(planar);
  // A parallelogram at a generic crank angle, tilted out of the xy plane, so round-off leaves
  // tiny nonzero pivots instead of exact zeros. The tilted ground anchors move with it.
  const double th = 0.737;
  const Matrix3d Q = Eigen::AngleAxisd(0.41, Vector3d(0.3, -0.8, 0.5).normalized()).toRotationMatrix();
  hana::at_c<3>(planar.joints).anchor = joints::GroundAnchor<double>{Q * Vector3d(1.0, 0.0, 0.0), Q};
  hana::at_c<0>(planar.joints).anchor = joints::GroundAnchor<double>{Vector3d::Zero(), Q};
  system::State s = system::initial_state(planar);
  const Matrix3d R[3] = {Q * rot_z(th), Q, Q * rot_z(th + M_PI)};
  const Vector3d origin[3] = {Vector3d::Zero(), Q * Vector3d(std::cos(th), std::sin(th), 0),
                              Q * Vector3d(1 + std::cos(th), std::sin(th), 0)};
  test::place_bodies<decltype(planar)>(s, R, origin);
  REQUIRE(system::evaluate(planar, data, s.q, s.v) == Status::ok);
  CHECK(data.value.cwiseAbs().maxCoeff() < 1e-12);  // assembled
  for (Solver sv : {Solver::conventional, Solver::condensed_dense, Solver::condensed_structured}) {
    REQUIRE(system::evaluate(planar, data, s.q, s.v) == Status::ok);
    CHECK(solvers::solve(planar, data, sv) == Status::singular_matrix);
  }
}

namespace {
/// Link 1's tip trajectory (sampled every 10 steps) and joint 0's angle, RK4 at 0.1 ms from s.
template <class SceneT>
std::pair<std::vector<Vector3d>, std::vector<double>> swing(const SceneT& scene, system::State<SceneT> s, int steps) {
  system::SceneData<SceneT> data(scene);
  integrators::RK4<SceneT> rk(scene);
  std::pair<std::vector<Vector3d>, std::vector<double>> out;
  for (int i = 0; i <= steps; ++i) {
    if (i > 0) REQUIRE(rk.step(scene, data, s, 1e-4).status == Status::ok);
    if (i % 10 == 0) {
      out.first.push_back(test::tip_position(scene, s));
      out.second.push_back(system::revolute_motion<0>(scene, s).angle);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("joint frames, offsets and anchor frames: the same motion as the plain scene they re-express") {
  // A rigid link on the ground pivot and a flexible link (4 modes, ringing) pinned at its tip,
  // gravity in the plane: once with identity frames and node-to-node joints, once re-expressed:
  // - the ground anchor's frame is a generic rotation Q, the joint frame in it Q^T Rz(0.3)
  //   (hinge still world z, the zero angle turned by 0.3 in both sides' frames);
  // - the rigid link's body frame is turned by P = Rx(pi/2) about its own axis (its inertia is
  //   symmetric under P: square section), its joint frames are P^T (Rz(0.3) on the ground joint);
  // - the second joint sits at the rigid link's root node moved by offset_i = (L, 0, 0) (node
  //   frame), not at its tip node.
  // Same mechanics, so the same tip trajectory and joint angle: a frame or offset taken in the
  // wrong frame (world instead of node, or dropped) breaks the assembly or the hinge axis at once.
  namespace hana = boost::hana;
  using joints::ground;
  const body::FlexibleBodyModel<0, double> rigid = scenes::make_link<0>({});
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const effects::Gravity gravity{};
  const auto plain = system::make_scene(hana::make_tuple(rigid, link),
                                        hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}}),
                                        hana::make_tuple(gravity));
  const Matrix3d Q = Eigen::AngleAxisd(0.83, Vector3d(0.2, -0.7, 0.4).normalized()).toRotationMatrix();
  const Matrix3d P = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  joints::Revolute<ground, 0> pivot{0, 0, {Vector3d::Zero(), Q}};
  pivot.frame_i = Q.transpose() * rot_z(0.3);
  pivot.frame_j = P.transpose() * rot_z(0.3);
  joints::Revolute<0, 1> elbow{0, 0, {}};
  elbow.offset_i = Vector3d(1.0, 0.0, 0.0);
  elbow.frame_i = P.transpose() * rot_z(-0.4);
  elbow.frame_j = rot_z(-0.4);
  const auto framed = system::make_scene(hana::make_tuple(rigid, link), hana::make_tuple(pivot, elbow),
                                         hana::make_tuple(gravity));
  using Plain = std::decay_t<decltype(plain)>;
  using Framed = std::decay_t<decltype(framed)>;
  system::State<Plain> s_plain = scenes::chain_initial_state(plain);
  s_plain.modes<1>() << 2e-3, -1e-3, 5e-4, 2e-4;  // link 1's root node does not move with its modes
  system::State<Framed> s_framed = system::initial_state(framed);
  s_framed.q = s_plain.q;
  s_framed.v = s_plain.v;
  s_framed.set_rotation(0, Eigen::Quaterniond(P));
  {  // both assembled at the start
    system::SceneData<Framed> d(framed);
    REQUIRE(system::evaluate(framed, d, s_framed.q, s_framed.v) == Status::ok);
    CHECK(d.value.cwiseAbs().maxCoeff() < 1e-14);  // round-off of Q Q^T and P P^T
  }
  const auto [tip_plain, angle_plain] = swing(plain, s_plain, 3000);
  const auto [tip_framed, angle_framed] = swing(framed, s_framed, 3000);
  double tip_diff = 0.0, angle_diff = 0.0;
  for (std::size_t i = 0; i < tip_plain.size(); ++i) {
    tip_diff = std::max(tip_diff, (tip_plain[i] - tip_framed[i]).norm());
    angle_diff = std::max(angle_diff, std::abs(angle_plain[i] - angle_framed[i]));
  }
  MESSAGE("re-expressed scene over 0.3 s: largest tip difference " << tip_diff << " m, joint 0 angle difference "
                                                                   << angle_diff << " rad (swung to "
                                                                   << angle_plain.back() << " rad)");
  CHECK(angle_plain.back() < -0.3);  // it has swung
  // Round-off of the re-expressed products (1e-16 relative) grown by the double pendulum over
  // 3000 steps: bound FRAMED_TOL (measured 7.5e-15 m, 1.3e-15 rad).
  CHECK(tip_diff <= FRAMED_TOL);
  CHECK(angle_diff <= FRAMED_TOL);
  CHECK(test::solver_disagreement(framed, test::random_state(framed, 5)) <= 1e-10);
}

TEST_CASE("tilted hinges with offsets on flexible nodes: assembled, solvers agree, joints hold, energy kept") {
  // Two flexible links, both hinges tilted (joint frames R in both node frames, so the straight
  // start is assembled), the joint points moved off the nodes by offsets on both sides (the
  // offset turns with the node's small rotation Psi a). No projection, RK4: the joint rows drift
  // only by RK4's error if their Jacobians and gamma carry the offset and frame terms right, and
  // the energy is kept if the joints do no work.
  namespace hana = boost::hana;
  using joints::ground;
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const Matrix3d R = Eigen::AngleAxisd(0.5, Vector3d(1.0, 0.4, 0.0).normalized()).toRotationMatrix();
  const Vector3d off_root(0.0, 0.05, 0.0), off_tip(0.02, 0.03, -0.04), off_next(-0.05, 0.01, 0.02);
  joints::Revolute<ground, 0> pivot{0, 0, {off_root, Matrix3d::Identity()}};
  pivot.frame_i = R;
  pivot.frame_j = R;
  pivot.offset_j = off_root;
  joints::Revolute<0, 1> elbow{1, 0, {}};
  elbow.frame_i = R;
  elbow.frame_j = R;
  elbow.offset_i = off_tip;
  elbow.offset_j = off_next;
  const auto scene = system::make_scene(hana::make_tuple(link, link), hana::make_tuple(pivot, elbow),
                                        hana::make_tuple(effects::Gravity{}));
  using SceneT = std::decay_t<decltype(scene)>;
  system::State<SceneT> s = system::initial_state(scene);
  s.position(1) = Vector3d(1.0, 0.0, 0.0) + off_tip - off_next;
  system::SceneData<SceneT> data(scene);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  CHECK(data.value.cwiseAbs().maxCoeff() < 1e-14);  // assembled to round-off
  double disagreement = 0.0;
  for (unsigned seed = 1; seed <= 3; ++seed)
    disagreement = std::max(disagreement, test::solver_disagreement(scene, test::random_state(scene, seed)));
  CHECK(disagreement <= 1e-10);  // as check_agreement above
  typename integrators::RK4<SceneT>::Options opt;
  opt.project = false;
  integrators::RK4<SceneT> rk(scene, opt);
  double violation = 0.0;
  const test::EnergyDrift r = test::energy_drift(
      scene, s, 3000, 1, [&](system::State<SceneT>& st) { return rk.step(scene, data, st, 1e-4); },  // 0.3 s at 0.1 ms
      [&](double, double, const system::State<SceneT>& st) {
        REQUIRE(system::evaluate_kinematics(scene, data, st.q, st.v) == Status::ok);
        violation = std::max(violation, data.value.cwiseAbs().maxCoeff());
      });
  const double drift = r.drift(), kinetic_max = r.kin_max;
  MESSAGE("tilted, offset hinges: energy drift / peak kinetic energy " << drift / kinetic_max
                                                                     << ", largest joint violation " << violation);
  CHECK(kinetic_max > 1.0);  // it swings (the tilted hinges let it fall)
  CHECK(drift <= TILTED_ENERGY_TOL * kinetic_max);
  CHECK(violation <= TILTED_VIOLATION_TOL);
}
