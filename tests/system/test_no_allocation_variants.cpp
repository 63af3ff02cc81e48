// The malloc-level allocation check (test_no_allocation_ndebug.cpp, support/malloc_counting.hpp) on
// the step variants added since: a float scene, and the Gram form of the body condensation. Its own
// executable so the two heavy units compile in parallel.
#include "support/malloc_counting.hpp"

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
  static_assert(solvers::uses_gram<SceneT, 0, solvers::CondensationForm::automatic>);
  const auto s0 = moving_chain(scene);
  // RK4 and Dormand-Prince below the explicit limit of the 16-mode link (about 3e-5 s).
  check_all_integrators<solvers::CondensedStructured<SceneT>>(scene, s0, 1e-5);
}
