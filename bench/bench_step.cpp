// Step benchmarks of the ten-link pendulum (and chains of N links), side by side in one run:
// one evaluation, one evaluation + solve per solver (the seed's Fig. 2: cost versus modes), one
// step of generalized-alpha at 1 ms and of RK4, and the structured solve's growth with N.
// Each reports its estimated flop count (bench/flops.hpp) and the achieved GFLOP/s. Medians:
//   ./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//       --benchmark_out=results/bench_step.json --benchmark_out_format=json   (one command line)
#include <benchmark/benchmark.h>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flops.hpp"

using namespace flexcond;

namespace {
template <int N, int NM>
auto chain() { return scenes::make_pendulum_chain<N, NM>(scenes::default_link<NM>()); }

// A state in motion: the chain after 0.3 s of free fall from horizontal.
template <class SceneT>
system::State<SceneT> moving_state(const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 300; ++i) ga.step(scene, data, s, 1e-3);
  return s;
}

void report_flops(benchmark::State& bs, double flops) {
  bs.counters["flops"] = flops;
  bs.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
}  // namespace

template <int N, int NM>
static void BM_evaluate(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s = moving_state(scene);
  for (auto _ : bs) benchmark::DoNotOptimize(system::evaluate(scene, data, s.q, s.v));
  report_flops(bs, bench::evaluate_flops<SceneT>());
}

template <int N, int NM, template <class> class SolverT>
static void BM_evaluate_solve(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  SolverT<SceneT> solver(scene);
  const system::State s = moving_state(scene);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(solver.solve(scene, data));
  }
  report_flops(bs, bench::evaluate_flops<SceneT>() + bench::solve_flops<SceneT, SolverT<SceneT>>());
}

template <int N, int NM, integrators::NewtonMatrix NMX = integrators::NewtonMatrix::per_step, bool Fresh = true>
static void BM_genalpha_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = moving_state(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.newton_matrix = NMX;
  opt.fresh_projection = Fresh;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  long iters = 0, evals = 0, facts = 0, kin = 0, steps = 0;
  for (auto _ : bs) {
    const integrators::StepReport r = ga.step(scene, data, s, 1e-3);
    iters += r.iterations;
    evals += r.evaluations;
    facts += r.factorizations;
    kin += r.kinematic_evaluations;
    ++steps;
    if (r.status != Status::ok) bs.SkipWithError("step failed");
  }
  const double st = double(steps);
  bs.counters["iterations"] = double(iters) / st;
  bs.counters["evaluations"] = double(evals) / st;
  bs.counters["factorizations"] = double(facts) / st;
  report_flops(bs, (double(evals) * bench::evaluate_flops<SceneT>() +
                    double(facts) * bench::factor_flops<SceneT>() +
                    double(iters + 2) * bench::substitute_flops<SceneT>()) / st);
}

template <int N, int NM>
static void BM_rk4_step(benchmark::State& bs) {
  const auto scene = chain<N, NM>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = moving_state(scene);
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
  report_flops(bs, (double(evals) * bench::evaluate_flops<SceneT>() +
                    double(facts) * (bench::factor_flops<SceneT>() + bench::substitute_flops<SceneT>())) / double(steps));
}

#define FC_NM(NM)                                                          \
  BENCHMARK(BM_evaluate<10, NM>);                                          \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::Conventional>);             \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedDense>);           \
  BENCHMARK(BM_evaluate_solve<10, NM, solvers::CondensedStructured>);      \
  BENCHMARK(BM_genalpha_step<10, NM>);                                     \
  BENCHMARK(BM_rk4_step<10, NM>);
FC_NM(0)
FC_NM(4)
FC_NM(8)
FC_NM(16)
FC_NM(32)
// Against the defaults above (Newton matrix once per step, fresh projection): the Newton matrix
// refactored every iteration (the landed behaviour), and the cheaper predictor projection.
BENCHMARK(BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_iteration, true>);
BENCHMARK(BM_genalpha_step<10, 8, integrators::NewtonMatrix::per_step, false>);
// Growth with the body count.
BENCHMARK(BM_evaluate_solve<1, 8, solvers::CondensedStructured>);
BENCHMARK(BM_evaluate_solve<30, 8, solvers::CondensedStructured>);
BENCHMARK(BM_evaluate_solve<100, 8, solvers::CondensedStructured>);
BENCHMARK(BM_genalpha_step<1, 8>);
BENCHMARK(BM_genalpha_step<30, 8>);
BENCHMARK(BM_genalpha_step<100, 8>);

BENCHMARK_MAIN();
