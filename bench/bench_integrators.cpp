// One step of each integrator on the ten-link pendulum versus the mode count: generalized-alpha at
// 1 ms (iterations, evaluations and factorisations per step as counters), its real-time scheme,
// RK4 and Dormand-Prince. Part of
// bench_step (bench/CMakeLists.txt).
#include "bench_common.hpp"

using namespace flexcond;
using bench::chain;

template <int N, int NM, integrators::NewtonMatrix NMX = integrators::NewtonMatrix::per_step,
          stabilization::ProjectionMasses Masses = stabilization::ProjectionMasses::held_once>
static void BM_genalpha_step(benchmark::State& bs) { bench::genalpha_step<N, NM, NMX, Masses>(bs); }

template <int N, int NM>
static void BM_realtime_step(benchmark::State& bs) { bench::realtime_step<N, NM>(bs); }
template <int N, int NM>
static void BM_realtime_step_copies(benchmark::State& bs) { bench::realtime_step_copies<N, NM>(bs); }
/// One Newton iteration (GeneralizedAlpha::real_time(1), rho_inf 0.7).
template <int N, int NM>
static void BM_realtime_step_one(benchmark::State& bs) { bench::realtime_step<N, NM, 1>(bs); }
/// One iteration, the projection in the Newton matrix's metric: one factorisation a step.
template <int N, int NM>
static void BM_realtime_step_one_factorisation(benchmark::State& bs) {
  bench::realtime_step<N, NM, 1, stabilization::ProjectionMasses::iteration_matrix>(bs);
}

template <int N, int NM>
static void BM_rk4_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = bench::moving_state(scene);
  typename integrators::RK4<SceneT>::Options o;
  o.check_stability = false;
  integrators::RK4<SceneT> rk4(scene, o);
  long evals = 0, facts = 0, steps = 0;
  for (auto _ : bs) {
    const integrators::StepReport r = rk4.step(scene, data, s, 2e-5);
    evals += r.evaluations;
    facts += r.factorizations;
    ++steps;
    if (r.status != Status::ok) bs.SkipWithError("step failed");
  }
  bench::report_flops(bs, (double(evals) * bench::evaluate_flops<SceneT>() +
                           double(facts) * (bench::factor_flops<SceneT>() + bench::substitute_flops<SceneT>())) /
                              double(steps));
}

/// One accepted Dormand-Prince step (rtol 1e-6, atol 1e-8), the trial step taken from the last
/// report; counters: the accepted step h (so a step's time converts to time per simulated second)
/// and the rejected trials per step. Restarts from the moving state every 1000 steps.
template <int N, int NM>
static void BM_dopri5_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s0 = bench::moving_state(scene);
  system::State s = s0;
  typename integrators::DormandPrince45<SceneT>::Options o;
  o.rtol = 1e-6;
  o.atol = 1e-8;
  integrators::DormandPrince45<SceneT> dp(scene, o);
  double h = 1e-5, h_sum = 0.0;
  long steps = 0, rejected = 0;
  int since_restart = 0;
  for (auto _ : bs) {
    bench::restart_every_1000(bs, s, s0, since_restart);
    const auto r = dp.step(scene, data, s, h);
    if (r.status != Status::ok) bs.SkipWithError("step failed");
    h = r.h_next;
    h_sum += r.h_used;
    rejected += r.rejected;
    ++steps;
  }
  bs.counters["h_used"] = h_sum / double(steps);
  bs.counters["rejected"] = double(rejected) / double(steps);
}

#define FC_NM(NM)                        \
  BENCHMARK(BM_genalpha_step<10, NM>);   \
  BENCHMARK(BM_realtime_step<10, NM>);   \
  BENCHMARK(BM_realtime_step_one<10, NM>); \
  BENCHMARK(BM_realtime_step_one_factorisation<10, NM>); \
  BENCHMARK(BM_rk4_step<10, NM>);        \
  BENCHMARK(BM_dopri5_step<10, NM>);
FC_NM(0)
FC_NM(4)
FC_NM(8)
FC_NM(16)
FC_NM(32)
// The ten links' model shared (above, the default) against a copy in every link.
BENCHMARK(BM_realtime_step_copies<10, 8>);
// Against the defaults above (Newton matrix once per step, projection with held masses factored
// once): the Newton matrix refactored every iteration, the projection refactored at every
// correction, and the fresh projection.
BENCHMARK(BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_iteration>);
BENCHMARK(BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_step, stabilization::ProjectionMasses::held>);
BENCHMARK(BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_step, stabilization::ProjectionMasses::fresh>);
