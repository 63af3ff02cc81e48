// float against double: one evaluation + structured solve and one generalized-alpha step of the
// ten-link chain at 8 and 16 modes in each scalar (the float scene is cast from the double link,
// scenes::make_pendulum_chain<N, NM, float>). Part of bench_step (bench/CMakeLists.txt).
// The float step times t = 0.3 ... 0.4 s after the horizontal release (restart every 100 steps),
// both scalars alike: over the longer stretch of bench_common's step (to 1.3 s) the float Newton
// iteration stops converging (counter float_fails_at: the time of the first failed step from the
// moving state, 0 if all 1000 steps pass; its status in the counter status).
#include "bench_common.hpp"

using namespace flexcond;

template <int NM, class S>
static void BM_scalar_evaluate_solve(benchmark::State& bs) {
  bench::evaluate_solve<10, NM, solvers::CondensedStructured, S>(bs);
}

template <int NM, class S>
static void BM_scalar_genalpha_step(benchmark::State& bs) {
  const auto scene = bench::chain<10, NM, S>();
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const system::State s0 = bench::moving_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  // Outside the timing: how far the step gets from the moving state in 1000 steps.
  system::State s = s0;
  double fails_at = 0.0, status = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const auto r = ga.step(scene, data, s, S(1e-3));
    if (r.status != Status::ok) {
      fails_at = double(s.t);
      status = double(static_cast<int>(r.status));
      break;
    }
  }
  ga.reset();
  s = s0;
  long steps = 0, iters = 0;
  int since = 0;
  for (auto _ : bs) {
    if (++since > 100) {
      bs.PauseTiming();
      s = s0;
      ga.reset();
      since = 1;
      bs.ResumeTiming();
    }
    const auto r = ga.step(scene, data, s, S(1e-3));
    if (r.status != Status::ok) bs.SkipWithError("step failed");
    iters += r.iterations;
    ++steps;
  }
  bs.counters["iterations"] = double(iters) / double(steps);
  bs.counters["float_fails_at"] = fails_at;
  bs.counters["status"] = status;
}
BENCHMARK(BM_scalar_evaluate_solve<8, double>);
BENCHMARK(BM_scalar_evaluate_solve<8, float>);
BENCHMARK(BM_scalar_evaluate_solve<16, double>);
BENCHMARK(BM_scalar_evaluate_solve<16, float>);
BENCHMARK(BM_scalar_genalpha_step<8, double>);
BENCHMARK(BM_scalar_genalpha_step<8, float>);
BENCHMARK(BM_scalar_genalpha_step<16, double>);
BENCHMARK(BM_scalar_genalpha_step<16, float>);
