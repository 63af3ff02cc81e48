// The joint layer is open: a joint type defined here, outside include/, from the public
// constraint primitives, runs through all three solvers. A universal (Cardan) joint: the two
// points coincide and side i's z axis stays perpendicular to side j's y axis (4 rows). On a
// flexible chain swinging in 3D the solvers must agree on the accelerations at random states
// and on the trajectory over time, the joint rows must stay satisfied, and the undamped chain
// must keep its energy (an ideal joint does no work). With 16 modes per link the condensed
// solvers take the Gram form, and must still match the conventional solve.
#include <doctest/doctest.h>

#include <string>
#include <utility>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/random_state.hpp"
#include "support/runs.hpp"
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

template <int NM = 4>
auto universal_chain() {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  // Gravity out of the plane of the straight chain, so the Cardan joints work in 3D.
  return system::make_scene(hana::make_tuple(link, link, link),
                            hana::make_tuple(joints::Spherical<joints::ground, 0>{0, 0, {}}, Universal<0, 1>{1, 0, {}},
                                             Universal<1, 2>{1, 0, {}}),
                            hana::make_tuple(effects::Gravity{Vector3d(0.0, -9.81, -4.0)}));
}
using Chain = decltype(universal_chain());
// 16 modes per link, the condensed solvers in the Gram form on every body.
using Chain16 = decltype(universal_chain<16>());
constexpr solvers::CondensationForm gram = solvers::CondensationForm::gram;
static_assert(solvers::uses_gram<Chain16, 0, gram> && solvers::uses_gram<Chain16, 1, gram> &&
              solvers::uses_gram<Chain16, 2, gram>);
static_assert(!solvers::uses_gram<Chain, 1, solvers::CondensationForm::automatic>);

template <class SceneT>
system::State<SceneT> straight(const SceneT& scene) {
  system::State<SceneT> s = system::initial_state(scene);
  for (int b = 0; b < SceneT::num_bodies; ++b) s.position(b) = Vector3d(b, 0.0, 0.0);
  return s;
}

/// GA at 1 ms without projection for `steps` steps with each of the three solvers: the joint is
/// held through the solves alone (a wrong row would drift at once), so its largest violation must
/// stay below USER_VIOLATION_TOL; returns the largest difference of the final q between solvers
/// and the first solver's final q.
template <solvers::CondensationForm F = solvers::CondensationForm::automatic, class SceneT>
std::pair<double, Eigen::VectorXd> ga_runs_agree(const SceneT& scene, int steps, const std::string& label) {
  Eigen::VectorXd q_end[3];
  int k = 0;
  test::for_each_solver<SceneT, F>([&](auto solver_type) {
    using Solver = typename decltype(solver_type)::type;
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = straight(scene);
    typename integrators::GeneralizedAlpha<SceneT, Solver>::Options opt;
    opt.project = false;
    integrators::GeneralizedAlpha<SceneT, Solver> ga(scene, opt);
    double violation = 0.0;
    for (int i = 0; i < steps; ++i) {
      REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      REQUIRE(system::evaluate_kinematics(scene, data, s.q, s.v) == Status::ok);
      violation = std::max(violation, data.value.cwiseAbs().maxCoeff());
    }
    MESSAGE(std::string(Solver::name) << ", " << label << ", no projection: largest joint violation over " << steps
                                      << " ms " << violation);
    CHECK(violation <= USER_VIOLATION_TOL);
    q_end[k++] = s.q;
  });
  const double d = std::max((q_end[1] - q_end[0]).norm(), (q_end[2] - q_end[0]).norm());
  MESSAGE("user joint chain, " << label << ": largest difference of the final q between solvers " << d);
  return {d, q_end[0]};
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
  const auto [d, q_end] = ga_runs_agree(scene, 500, "4 modes");
  // The chain has swung out of its plane: the Cardan joints did carry 3D motion.
  CHECK(std::abs(q_end[Chain::q_offset(2) + 2]) > 0.1);
  CHECK(d <= 1e-8);  // the trajectory agreement of the built-in joints (test_solvers_agree)
}

TEST_CASE("user joint: an ideal joint does no work, the undamped chain keeps its energy") {
  const Chain scene = universal_chain();
  system::SceneData<Chain> data(scene);
  system::State<Chain> s = straight(scene);
  typename integrators::RK4<Chain>::Options opt;
  opt.project = false;  // the projection is not energy-neutral
  integrators::RK4<Chain> rk(scene, opt);
  // 0.3 s at 0.1 ms, E - E0 after every step.
  const test::EnergyDrift r =
      test::energy_drift(scene, s, 3000, 1, [&](system::State<Chain>& st) { return rk.step(scene, data, st, 1e-4); });
  const double drift = r.drift(), kinetic_max = r.kin_max;
  MESSAGE("user joint chain: energy drift / peak kinetic energy " << drift / kinetic_max);
  // Measured 2.2e-10: RK4's truncation at h = 1e-4 (h omega_max ~ 0.1 for the stiffest mode);
  // tenfold margin. A joint doing work (a wrong Jacobian row) drifts by orders of magnitude more.
  CHECK(drift <= 2e-9 * kinetic_max);
}

TEST_CASE("user joint through the Gram form: 16 modes per link, against the conventional solve") {
  // The Gram form factors the joint rows through the nodes' mode rows (Ca [Phi_k; Psi_k]); a user
  // joint's rows reach it through the same JointBlocks, so both condensed solvers in that form
  // must match the conventional solve at random states and along a generalized-alpha run (whose
  // modal shift the Gram blocks carry).
  const Chain16 scene = universal_chain<16>();
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed)
    worst = std::max(worst, test::solver_disagreement<gram>(scene, test::random_state(scene, seed)));
  MESSAGE("user joint chain, 16 modes (Gram form): largest relative solver disagreement " << worst);
  CHECK(worst <= 1e-10);  // as the 4-mode chain above and test_solvers_agree
  const double d = ga_runs_agree<gram>(scene, 200, "16 modes").first;
  CHECK(d <= 1e-8);  // the trajectory agreement of the 4-mode chain
}
