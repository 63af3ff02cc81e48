// The malloc-level allocation check (test_no_allocation_ndebug.cpp, support/malloc_counting.hpp) on
// the step variants added since: a float scene, the Gram form of the body condensation, and a scene with every
// effect plus one with a driven joint. Its own executable so the heavy units compile in parallel.
#include "support/malloc_counting.hpp"

#include <cmath>

#include "flexcond/effects/damping.hpp"
#include "flexcond/effects/loads.hpp"
#include "flexcond/system/dependent_rows.hpp"
#include "flexcond/system/minimum_norm_reactions.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;

TEST_CASE("no allocation, malloc level, NDEBUG: float scene, ten links, 4 modes, every integrator") {
  constexpr int NM = 4;
  const auto scene = scenes::make_pendulum_chain<10, NM, float>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(std::is_same_v<typename SceneT::Scalar, float>);
  const auto s0 = moving_chain(scene);
  check_all_integrators<solvers::CondensedStructured<SceneT>>(scene, s0, 1e-4);
}

TEST_CASE("no allocation, malloc level, NDEBUG: Gram form of the condensation (16 modes), every integrator") {
  constexpr int NM = 16;
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const auto s0 = moving_chain(scene);
  // RK4 and Dormand-Prince below the explicit limit of the 16-mode link (about 3e-5 s).
  check_all_integrators<solvers::CondensedStructured<SceneT, solvers::CondensationForm::gram>>(scene, s0, 1e-5);
}

namespace {
struct Sweep {  // driven joint schedule: a slow sweep
  joints::Drive<double> operator()(double t) const noexcept { return {0.5 * t * t, t, 1.0}; }
};
}  // namespace

TEST_CASE("no allocation, malloc level, NDEBUG: every effect and a driven joint, every integrator") {
  constexpr int NM = 4;
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  effects::SpringDamper<0, 5> spring;
  spring.node_i = 1;
  spring.node_j = 1;
  spring.stiffness = 50.0;
  spring.damping = 1.0;
  const auto drag = effects::make_time_load<9>(1, [](double t, const effects::NodeMotion<double>& k) noexcept {
    Vector6d w = Vector6d::Zero();
    w.head<3>() = -0.5 * k.velocity + Vector3d(0.0, std::sin(t), 0.0);
    return w;
  });
  const auto scene = scenes::make_pendulum_chain<10, NM>(
      link, boost::hana::make_tuple(effects::Gravity{}, effects::NodeLoad<9>{1}, effects::JointActuator<1>{}, spring,
                                    effects::ModalDamping<>{0.1, 1e-5, 0.01}, drag));
  using SceneT = std::decay_t<decltype(scene)>;
  static_assert(SceneT::num_inputs == 7);
  check_all_integrators<solvers::CondensedStructured<SceneT>>(scene, moving_chain(scene), 1e-4);

  // A driven pivot (rheonomic: c_t in the projection and Baumgarte) under a three-link chain.
  namespace hana = boost::hana;
  const auto driven = system::make_scene(
      hana::make_tuple(link, link, link),
      hana::make_tuple(joints::make_driven<joints::JointKind::revolute, joints::ground, 0>(Sweep{}, 0, 0),
                       joints::Revolute<0, 1>{1, 0, {}}, joints::Revolute<1, 2>{1, 0, {}}),
      hana::make_tuple(effects::Gravity{}));
  using DrivenT = std::decay_t<decltype(driven)>;
  static_assert(DrivenT::rheonomic);
  check_all_integrators<solvers::CondensedStructured<DrivenT>>(driven, moving_chain(driven), 1e-4);
}

TEST_CASE("no allocation, malloc level, NDEBUG: least-norm reactions of the redundant planar four-bar, per frame") {
  auto scene = test::planar_four_bar(scenes::make_link<0>({}), Vector3d(0.0, -9.81, -4.0));
  using SceneT = std::decay_t<decltype(scene)>;
  system::State<SceneT> s = test::four_bar_square(scene, 0.5);
  REQUIRE(system::assemble(scene, s).status == Status::ok);
  REQUIRE(system::remove_dependent_rows(scene, system::dependent_rows(scene, s)) == 3);
  integrators::RK4<SceneT, solvers::CondensedStructured<SceneT>> rk4(scene);
  system::SceneData<SceneT> data(scene);
  system::MinimumNormReactions<SceneT> reactions(scene);
  REQUIRE(rk4.step(scene, data, s, 2.5e-4).status == Status::ok);  // warm-up, outside the window
  REQUIRE(reactions.update(s, data.lambda) == Status::ok);
  Status status = Status::ok;
  double z = 0.0;
  const Window steps;
  for (int i = 0; i < 10 && status == Status::ok; ++i) status = rk4.step(scene, data, s, 2.5e-4).status;
  const long in_steps = steps.total();
  const Window updates;
  for (int i = 0; i < 10 && status == Status::ok; ++i) {
    status = reactions.update(s, data.lambda);
    z += reactions.reaction<0>().force.z();
  }
  const long in_updates = updates.total();
  escape(&z);
  CHECK(status == Status::ok);
  CHECK(in_steps == 0);    // the step with removed rows (unit pivots in the structured solver)
  CHECK(in_updates == 0);  // the per-frame reactions
}
