// Bodies that share one model (body/shared_model.hpp), the links of scenes::make_pendulum_chain:
// the scene holds one copy of the invariants, and it steps bit for bit as the same scene of copied
// models (the same arithmetic on the same numbers: only where the model is read from differs).
#include <doctest/doctest.h>

#include <stdexcept>
#include <type_traits>
#include <utility>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {
constexpr int NM = 4, N = 2;  // the three scene types below: copies (also `own`), shared (also `referred`), mixed

/// Steps both scenes from the same release with `Integrator` and requires equal states, bit for
/// bit, after every step.
template <template <class...> class Integrator, class SceneA, class SceneB>
void check_same_steps(const SceneA& a, const SceneB& b, int steps, double h) {
  static_assert(SceneA::nq == SceneB::nq && SceneA::nv == SceneB::nv);
  system::SceneData<SceneA> data_a(a);
  system::SceneData<SceneB> data_b(b);
  Integrator<SceneA> int_a(a);
  Integrator<SceneB> int_b(b);
  system::State<SceneA> sa = scenes::chain_initial_state(a, 1.0, -0.5);
  system::State<SceneB> sb = scenes::chain_initial_state(b, 1.0, -0.5);
  int differing = 0;
  for (int k = 0; k < steps; ++k) {
    REQUIRE(int_a.step(a, data_a, sa, h).status == Status::ok);
    REQUIRE(int_b.step(b, data_b, sb, h).status == Status::ok);
    if (!(sa.q.array() == sb.q.array()).all() || !(sa.v.array() == sb.v.array()).all()) ++differing;
  }
  CHECK(differing == 0);
  CHECK(sa.t == sb.t);
  // The run moved: the links swung and bent.
  CHECK(sa.q.template segment<NM>(SceneA::q_offset(N - 1) + 7).cwiseAbs().maxCoeff() > 1e-6);
}
}  // namespace

TEST_CASE("shared model: the chain's links share one model and step bit for bit as copies") {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const auto shared = scenes::make_pendulum_chain<N, NM>(link);
  const auto copies = scenes::make_pendulum_chain_of<N>(link, hana::make_tuple(effects::Gravity{}));
  using Shared = std::decay_t<decltype(shared)>;
  static_assert(std::is_same_v<std::decay_t<decltype(hana::at_c<0>(shared.bodies))>, body::SharedModel<NM, double>>);
  static_assert(std::is_same_v<std::decay_t<decltype(hana::at_c<0>(copies.bodies))>, body::FlexibleBodyModel<NM, double>>);
  // One model for all links: N handles, and a scene smaller than one model.
  CHECK(hana::at_c<0>(shared.bodies).use_count() == N);
  CHECK(&body::model_of(hana::at_c<0>(shared.bodies)) == &body::model_of(hana::at_c<N - 1>(shared.bodies)));
  CHECK(sizeof(Shared) < sizeof(link));
  {
    const Shared copy = shared;  // copying a scene shares the model, it does not copy it
    CHECK(hana::at_c<1>(copy.bodies).use_count() == 2 * N);
  }
  CHECK(hana::at_c<1>(shared.bodies).use_count() == N);

  check_same_steps<integrators::GeneralizedAlpha>(shared, copies, 400, 1e-3);
  check_same_steps<integrators::RK4>(shared, copies, 200, 2e-4);
}

namespace {
/// Whether referring_to accepts an rvalue (it must not: the handle would dangle at once).
template <class Handle, class Model>
concept refers_to_temporaries = requires { Handle::referring_to(std::declval<Model&&>()); };
static_assert(!refers_to_temporaries<body::SharedModel<NM, double>, body::FlexibleBodyModel<NM, double>>);
static_assert(!body::SceneBody<int>);
static_assert(body::SceneBody<body::SharedModel<NM, float>> && body::SceneBody<body::FlexibleBodyModel<0, double>>);
}  // namespace

TEST_CASE("shared model: a scene mixes shared and own models; a model the caller keeps is referred to") {
  static const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  const auto joints = hana::make_tuple(joints::Revolute<joints::ground, 0, double>{0, 0, {}},
                                       joints::Revolute<0, 1, double>{1, 0, {}});
  const auto own = system::make_scene(hana::make_tuple(link, link), joints, hana::make_tuple(effects::Gravity{}));
  const auto mixed = system::make_scene(hana::make_tuple(link, body::share(link)), joints, hana::make_tuple(effects::Gravity{}));
  // referring_to: nothing allocated or owned; the caller's static model is read in place.
  const auto referred = scenes::make_pendulum_chain_of<2>(body::SharedModel<NM, double>::referring_to(link),
                                                          hana::make_tuple(effects::Gravity{}));
  CHECK(hana::at_c<0>(referred.bodies).use_count() == 0);
  CHECK(&body::model_of(hana::at_c<1>(referred.bodies)) == &link);
  check_same_steps<integrators::GeneralizedAlpha>(own, mixed, 300, 1e-3);
  check_same_steps<integrators::GeneralizedAlpha>(own, referred, 300, 1e-3);
}

TEST_CASE("shared model: the float chain shares one cast model; a null model is refused") {
  const auto chain = scenes::make_pendulum_chain<2, NM, float>(scenes::make_link<NM>({}));
  static_assert(std::is_same_v<std::decay_t<decltype(hana::at_c<1>(chain.bodies))>, body::SharedModel<NM, float>>);
  CHECK(hana::at_c<0>(chain.bodies).use_count() == 2);
  CHECK(body::model_of(hana::at_c<1>(chain.bodies)).mass > 0.0f);
  using Handle = body::SharedModel<NM, double>;
  CHECK_THROWS_WITH_AS(Handle(nullptr), doctest::Contains("SharedModel needs a model"), std::invalid_argument);
}
