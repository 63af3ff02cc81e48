// The three acceleration solvers -- conventional augmented LU, condensed dense (seed Eq. 1-2)
// and condensed structured (Schur complement along the topology) -- solve the same equations,
// so they must agree at any state: chains of 1, 2 and 10 bodies, a branched tree and a closed
// loop (spatial RSSR four-bar, whose closure joint is eliminated last).
#include <doctest/doctest.h>

#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/placement.hpp"
#include "support/random_state.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;
using solvers::Solver;

namespace {
constexpr int NM = 4;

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
