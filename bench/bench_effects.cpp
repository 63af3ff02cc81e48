// What the cheaper inertia models save (effects/inertia_coupling.hpp): one evaluation, and one
// evaluation + structured solve, of the ten-link pendulum at each coupling level, with and without
// the elastic quadratic velocity terms. Their error is in examples/inertia_coupling.cpp
// (docs/effects.md). Part of bench_step (bench/CMakeLists.txt).
#include "bench_common.hpp"
#include "flexcond/effects/damping.hpp"
#include "flexcond/effects/geometric_stiffening.hpp"
#include "flexcond/effects/inertia_coupling.hpp"
#include "flexcond/effects/loads.hpp"
#include "flexcond/scenes/link_derived.hpp"

using namespace flexcond;
using body::InertiaCoupling;

namespace {
template <int NM, InertiaCoupling L, bool QV>
auto inertia_chain() {
  return scenes::make_pendulum_chain<10, NM>(scenes::default_link<NM>(),
                                             boost::hana::make_tuple(effects::Gravity{}, effects::InertiaModel<L, QV>{}));
}
}  // namespace

template <int NM, InertiaCoupling L, bool QV>
static void BM_evaluate_inertia(benchmark::State& bs) {
  const auto scene = inertia_chain<NM, L, QV>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s = bench::moving_state(scene);
  for (auto _ : bs) benchmark::DoNotOptimize(system::evaluate(scene, data, s.q, s.v));
}

template <int NM, InertiaCoupling L, bool QV>
static void BM_evaluate_solve_inertia(benchmark::State& bs) {
  const auto scene = inertia_chain<NM, L, QV>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> solver(scene);
  const system::State s = bench::moving_state(scene);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(solver.solve(scene, data));
  }
}

#define FC_INERTIA(NM)                                                                  \
  BENCHMARK(BM_evaluate_inertia<NM, InertiaCoupling::full, true>);                      \
  BENCHMARK(BM_evaluate_inertia<NM, InertiaCoupling::first_order, true>);               \
  BENCHMARK(BM_evaluate_inertia<NM, InertiaCoupling::constant, true>);                  \
  BENCHMARK(BM_evaluate_inertia<NM, InertiaCoupling::constant, false>);                 \
  BENCHMARK(BM_evaluate_solve_inertia<NM, InertiaCoupling::full, true>);                \
  BENCHMARK(BM_evaluate_solve_inertia<NM, InertiaCoupling::first_order, true>);         \
  BENCHMARK(BM_evaluate_solve_inertia<NM, InertiaCoupling::constant, true>);            \
  BENCHMARK(BM_evaluate_solve_inertia<NM, InertiaCoupling::constant, false>);
FC_INERTIA(8)
FC_INERTIA(16)

// Each effect's cost: one evaluation, and the generalized-alpha step at 1 ms, of the ten-link
// chain at 8 modes with gravity and one more effect, against gravity alone built and timed the
// same way in this unit (*_effect_none; BM_genalpha_step<10, 8> of bench_integrators.cpp is the
// same step, but its code and data sit elsewhere and measured up to 15 % apart): modal damping
// (2 %), a spring-damper between the tips of links 0 and 9 (10 N/m, 0.5 N s/m, unstretched at
// 9 m), a velocity-dependent tip load (drag, 0.5 N s/m),
// geometric stiffening on every link, the cheaper inertia models. The step's cost also moves with
// its Newton iterations (counter iterations), which an effect changes through the motion.
namespace {
template <class... E>
auto effect_chain(E... e) {
  return scenes::make_pendulum_chain<10, 8>(scenes::default_link<8>(), boost::hana::make_tuple(effects::Gravity{}, e...));
}
template <std::size_t... B>
auto stiffening_chain(const body::ModalGeometricStiffness<8, double>& kg, std::index_sequence<B...>) {
  return effect_chain(effects::make_geometric_stiffening<static_cast<int>(B)>(kg)...);
}
struct TipDrag {  // F = -c v at the tip of link 9
  Vector6d operator()(double, const effects::NodeMotion<double>& m) const noexcept {
    Vector6d w = Vector6d::Zero();
    w.head<3>() = -0.5 * m.velocity;
    return w;
  }
};
}  // namespace

template <class SceneT>
void evaluate_scene(benchmark::State& bs, const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  const system::State s = bench::moving_state(scene);
  for (auto _ : bs) benchmark::DoNotOptimize(system::evaluate(scene, data, s.q, s.v));
}
static void BM_evaluate_effect_none(benchmark::State& bs) { evaluate_scene(bs, effect_chain()); }
static void BM_evaluate_effect_damping(benchmark::State& bs) {
  evaluate_scene(bs, effect_chain(effects::ModalDamping<>{0.0, 0.0, 0.02}));
}
static void BM_evaluate_effect_spring_damper(benchmark::State& bs) {
  evaluate_scene(bs, effect_chain(effects::SpringDamper<0, 9>{1, 1, 10.0, 0.5, 9.0, {}}));
}
static void BM_evaluate_effect_tip_load(benchmark::State& bs) {
  evaluate_scene(bs, effect_chain(effects::make_time_load<9>(1, TipDrag{})));
}
static void BM_evaluate_effect_geometric_stiffening(benchmark::State& bs) {
  evaluate_scene(bs, stiffening_chain(scenes::make_link_geometric_stiffness<8>({}), std::make_index_sequence<10>{}));
}
BENCHMARK(BM_evaluate_effect_none);
BENCHMARK(BM_evaluate_effect_damping);
BENCHMARK(BM_evaluate_effect_spring_damper);
BENCHMARK(BM_evaluate_effect_tip_load);
BENCHMARK(BM_evaluate_effect_geometric_stiffening);

static void BM_genalpha_effect_none(benchmark::State& bs) { bench::genalpha_step_scene(bs, effect_chain()); }
static void BM_genalpha_effect_damping(benchmark::State& bs) {
  bench::genalpha_step_scene(bs, effect_chain(effects::ModalDamping<>{0.0, 0.0, 0.02}));
}
static void BM_genalpha_effect_spring_damper(benchmark::State& bs) {
  bench::genalpha_step_scene(bs, effect_chain(effects::SpringDamper<0, 9>{1, 1, 10.0, 0.5, 9.0, {}}));
}
static void BM_genalpha_effect_tip_load(benchmark::State& bs) {
  bench::genalpha_step_scene(bs, effect_chain(effects::make_time_load<9>(1, TipDrag{})));
}
static void BM_genalpha_effect_geometric_stiffening(benchmark::State& bs) {
  bench::genalpha_step_scene(bs, stiffening_chain(scenes::make_link_geometric_stiffness<8>({}), std::make_index_sequence<10>{}));
}
template <InertiaCoupling L, bool QV>
static void BM_genalpha_effect_inertia(benchmark::State& bs) {
  bench::genalpha_step_scene(bs, inertia_chain<8, L, QV>());
}
BENCHMARK(BM_genalpha_effect_none);
BENCHMARK(BM_genalpha_effect_damping);
BENCHMARK(BM_genalpha_effect_spring_damper);
BENCHMARK(BM_genalpha_effect_tip_load);
BENCHMARK(BM_genalpha_effect_geometric_stiffening);
BENCHMARK(BM_genalpha_effect_inertia<InertiaCoupling::first_order, true>);
BENCHMARK(BM_genalpha_effect_inertia<InertiaCoupling::constant, true>);

// Dormand-Prince at rtol = atol = 1e-10 on the ten-link chain released horizontal, 0.2 s of
// motion per iteration, with gravity alone and with geometric stiffening on every link. The
// stiffening loads read from the solve are iterated to each stage's own solve
// (integrators/common.hpp, LaggedLoadIteration), so the method keeps its order and the stiffened
// run takes about the steps of the other (counters steps, rejected; docs/effects.md).
template <class SceneT>
void dopri_run_scene(benchmark::State& bs, const SceneT& scene) {
  typename integrators::DormandPrince45<SceneT>::Options opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-10;
  const double t_end = 0.2;
  long steps = 0, rejected = 0;
  // Made once: the set-up (scene data, the integrator's workspace) is not what is timed.
  system::SceneData<SceneT> data(scene);
  integrators::DormandPrince45<SceneT> dp(scene, opt);
  const system::State<SceneT> start = scenes::chain_initial_state(scene);
  for (auto _ : bs) {
    system::State<SceneT> s = start;
    double h = 1e-5;
    while (s.t < t_end - 1e-12) {
      const auto r = dp.step(scene, data, s, std::min(h, t_end - s.t));
      if (r.status != Status::ok) {
        bs.SkipWithError("step failed");
        return;
      }
      h = r.h_next;
      ++steps;
      rejected += r.rejected;
    }
  }
  bs.counters["steps"] = double(steps) / double(bs.iterations());
  bs.counters["rejected"] = double(rejected) / double(bs.iterations());
}
static void BM_dopri_effect_none(benchmark::State& bs) { dopri_run_scene(bs, effect_chain()); }
static void BM_dopri_effect_geometric_stiffening(benchmark::State& bs) {
  dopri_run_scene(bs, stiffening_chain(scenes::make_link_geometric_stiffness<8>({}), std::make_index_sequence<10>{}));
}
BENCHMARK(BM_dopri_effect_none)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dopri_effect_geometric_stiffening)->Unit(benchmark::kMillisecond);
