// The joint layer is open: a joint type defined here, outside include/, from the public
// constraint primitives, runs through all three solvers. A universal (Cardan) joint: the two
// points coincide and side i's z axis stays perpendicular to side j's y axis (4 rows). On a
// flexible chain swinging in 3D the solvers must agree on the accelerations at random states
// and on the trajectory over time, the joint rows must stay satisfied, and the undamped chain
// must keep its energy (an ideal joint does no work).
#include <doctest/doctest.h>

#include <string>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/random_state.hpp"
#include "support/solver_agreement.hpp"
#include "support/solver_list.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

constexpr double USER_VIOLATION_TOL = 5e-5;  // ten times the drift measured without projection (5.1e-6)

template <int BI, int BJ>
struct Universal {
  static constexpr int rows = 4, body_i = BI, body_j = BJ;
  using Scalar = double;
  int node_i = 0, node_j = 0;
  joints::GroundAnchor<double> anchor{};

  template <class SI, class SJ, class B>
  void evaluate(const SI& si, const SJ& sj, B& out) const noexcept {
    joints::put_point(out, 0, si.point(), sj.point());
    joints::put_perpendicular(out, 3, si.direction(Vector3d::UnitZ()), sj.direction(Vector3d::UnitY()));
  }
};
static_assert(joints::JointType<Universal<0, 1>>);

auto universal_chain() {
  const body::FlexibleBodyModel<4, double> link = scenes::make_link<4>({});
  // Gravity out of the plane of the straight chain, so the Cardan joints work in 3D.
  return system::make_scene(hana::make_tuple(link, link, link),
                            hana::make_tuple(joints::Spherical<joints::ground, 0>{0, 0, {}}, Universal<0, 1>{1, 0, {}},
                                             Universal<1, 2>{1, 0, {}}),
                            hana::make_tuple(effects::Gravity{Vector3d(0.0, -9.81, -4.0)}));
}
using Chain = decltype(universal_chain());

template <class SceneT>
system::State<SceneT> straight(const SceneT& scene) {
  system::State<SceneT> s = system::initial_state(scene);
  for (int b = 0; b < SceneT::num_bodies; ++b) s.position(b) = Vector3d(b, 0.0, 0.0);
  return s;
}

}  // namespace

TEST_CASE("user joint: the three solvers agree at random states") {
  const Chain scene = universal_chain();
  static_assert(Chain::nc == 3 + 4 + 4);
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) worst = std::max(worst, test::solver_disagreement(scene, test::random_state(scene, seed)));
  MESSAGE("user joint chain: largest relative solver disagreement " << worst);
  CHECK(worst <= 1e-10);  // as test_solvers_agree for the built-in joints
}

TEST_CASE("user joint: trajectories of the three solvers agree, and the joint holds") {
  const Chain scene = universal_chain();
  Eigen::VectorXd q_end[3];
  int k = 0;
  test::for_each_solver<Chain>([&](auto solver_type) {
    using Solver = typename decltype(solver_type)::type;
    system::SceneData<Chain> data(scene);
    system::State<Chain> s = straight(scene);
    // Projection off, so the joint rows are held only through their Jacobian and gamma at
    // acceleration level: a wrong row would drift at once; what is left is the integrator's error.
    typename integrators::GeneralizedAlpha<Chain, Solver>::Options opt;
    opt.project = false;
    integrators::GeneralizedAlpha<Chain, Solver> ga(scene, opt);
    double violation = 0.0;
    for (int i = 0; i < 500; ++i) {
      const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
      REQUIRE(r.status == Status::ok);
      REQUIRE(system::evaluate_kinematics(scene, data, s.q, s.v) == Status::ok);
      violation = std::max(violation, data.value.cwiseAbs().maxCoeff());
    }
    MESSAGE(std::string(Solver::name) << ", no projection: largest joint violation over 0.5 s " << violation);
    CHECK(violation <= USER_VIOLATION_TOL);
    q_end[k++] = s.q;
  });
  // The chain has swung out of its plane: the Cardan joints did carry 3D motion.
  CHECK(std::abs(q_end[0][Chain::q_offset(2) + 2]) > 0.1);
  const double d = std::max((q_end[1] - q_end[0]).norm(), (q_end[2] - q_end[0]).norm());
  MESSAGE("user joint chain, 0.5 s: largest difference of the final q between solvers " << d);
  CHECK(d <= 1e-8);  // the trajectory agreement, as for the built-in joints
}

TEST_CASE("user joint: an ideal joint does no work, the undamped chain keeps its energy") {
  const Chain scene = universal_chain();
  system::SceneData<Chain> data(scene);
  system::State<Chain> s = straight(scene);
  typename integrators::RK4<Chain>::Options opt;
  opt.project = false;  // the projection is not energy-neutral
  integrators::RK4<Chain> rk(scene, opt);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  const double e0 = system::energy(scene, data, s.q, s.v).total();
  double kinetic_max = 0.0, drift = 0.0;
  for (int i = 0; i < 3000; ++i) {  // 0.3 s at 0.1 ms
    REQUIRE(rk.step(scene, data, s, 1e-4).status == Status::ok);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    const system::Energy e = system::energy(scene, data, s.q, s.v);
    kinetic_max = std::max(kinetic_max, e.kinetic);
    drift = std::max(drift, std::abs(e.total() - e0));
  }
  MESSAGE("user joint chain: energy drift / peak kinetic energy " << drift / kinetic_max);
  CHECK(drift <= 1e-6 * kinetic_max);  // as test_conservation's chain
}
