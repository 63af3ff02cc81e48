#pragma once
// Shared by the step benchmarks (bench_*.cpp, one binary bench_step): the chains they time, a
// state in motion, and the flop and per-step counters each benchmark reports.
#include <benchmark/benchmark.h>

#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/solvers/conventional_sparse.hpp"
#include "flops.hpp"

namespace flexcond::bench {

template <int N, int NM, class S = double>
auto chain() { return scenes::make_pendulum_chain<N, NM, S>(scenes::default_link<NM>()); }

/// The same chain with its own copy of the link model in every link instead of one shared model
/// (scenes::make_pendulum_chain_of): what sharing saves, side by side (docs/performance.md).
template <int N, int NM>
auto chain_of_copies() {
  return scenes::make_pendulum_chain_of<N>(scenes::default_link<NM>(), boost::hana::make_tuple(effects::Gravity{}));
}

/// A state in motion: the chain after 0.3 s of free fall from horizontal.
template <class SceneT>
system::State<SceneT> moving_state(const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  for (int i = 0; i < 300; ++i) ga.step(scene, data, s, typename SceneT::Scalar(1e-3));
  return s;
}

/// Puts s back to s0 every 1000 iterations, outside the timing, so every repetition times the same
/// stretch of motion (`since` counts the iterations since the last restart).
template <class StateT>
void restart_every_1000(benchmark::State& bs, StateT& s, const StateT& s0, int& since) {
  if (++since > 1000) {
    bs.PauseTiming();
    s = s0;
    since = 1;
    bs.ResumeTiming();
  }
}

inline void report_flops(benchmark::State& bs, double flops) {
  bs.counters["flops"] = flops;
  bs.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

/// One evaluation + solve of `scene` with solver SolverT (factor and substitute).
template <template <class> class SolverT, class SceneT>
void evaluate_solve_scene(benchmark::State& bs, const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  SolverT<SceneT> solver(scene);
  const system::State s = moving_state(scene);
  for (auto _ : bs) {
    system::evaluate(scene, data, s.q, s.v);
    benchmark::DoNotOptimize(solver.solve(scene, data));
  }
  if constexpr (std::is_same_v<SolverT<SceneT>, solvers::ConventionalSparse<SceneT>>)
    report_flops(bs, evaluate_flops<SceneT>() + sparse_lu_flops(solver.matrix(), solver.factorization()));
  else
    report_flops(bs, evaluate_flops<SceneT>() + solve_flops<SceneT, SolverT<SceneT>>());
}

/// One evaluation + solve of the N-link chain with solver SolverT.
template <int N, int NM, template <class> class SolverT, class S = double>
void evaluate_solve(benchmark::State& bs) { evaluate_solve_scene<SolverT>(bs, chain<N, NM, S>()); }

/// One generalized-alpha step at 1 ms, with its iterations and evaluations per step. The run
/// restarts from the moving state every second of simulated time, so every repetition times the
/// same stretch (t = 0.3 ... 1.3 s of the horizontal release), not the excited motion after the
/// whip at 4.35 s that needs substeps (tests/integrators/test_generalized_alpha.cpp).
/// RealTime = k > 0: the fixed-cost scheme GeneralizedAlpha::real_time(k) (NMX unused), its
/// projection with Masses.
template <integrators::NewtonMatrix NMX = integrators::NewtonMatrix::per_step,
          stabilization::ProjectionMasses Masses = stabilization::ProjectionMasses::held_once, int RealTime = 0,
          class SceneT>
void genalpha_step_scene(benchmark::State& bs, const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  const system::State s0 = moving_state(scene);
  system::State s = s0;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  typename GA::Options opt = RealTime > 0 ? GA::real_time(RealTime) : typename GA::Options{};
  if constexpr (RealTime == 0) opt.newton_matrix = NMX;
  opt.projection_masses = Masses;
  GA ga(scene, opt);
  long iters = 0, evals = 0, facts = 0, kin = 0, steps = 0, substepped = 0;
  int since_restart = 0;
  for (auto _ : bs) {
    restart_every_1000(bs, s, s0, since_restart);
    const auto r = ga.step(scene, data, s, typename SceneT::Scalar(1e-3));
    substepped += r.substeps > 1;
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
  bs.counters["kinematic_evaluations"] = double(kin) / st;
  bs.counters["factorizations"] = double(facts) / st;
  bs.counters["substepped"] = double(substepped) / st;
  report_flops(bs, (double(evals) * evaluate_flops<SceneT>() + double(facts) * factor_flops<SceneT>() +
                    double(iters + 2) * substitute_flops<SceneT>()) / st);
}

/// The generalized-alpha step of the N-link chain (scalar S).
template <int N, int NM, integrators::NewtonMatrix NMX = integrators::NewtonMatrix::per_step,
          stabilization::ProjectionMasses Masses = stabilization::ProjectionMasses::held_once, class S = double>
void genalpha_step(benchmark::State& bs) { genalpha_step_scene<NMX, Masses>(bs, chain<N, NM, S>()); }

/// The real-time scheme's step of the N-link chain (GeneralizedAlpha::real_time(K), its projection
/// with Masses).
template <int N, int NM, int K = 2, stabilization::ProjectionMasses Masses = stabilization::ProjectionMasses::held_once>
void realtime_step(benchmark::State& bs) {
  genalpha_step_scene<integrators::NewtonMatrix::per_step, Masses, K>(bs, chain<N, NM>());
}

/// The real-time scheme's step of the N-link chain of copied link models.
template <int N, int NM>
void realtime_step_copies(benchmark::State& bs) {
  genalpha_step_scene<integrators::NewtonMatrix::per_step, stabilization::ProjectionMasses::held_once, 2>(
      bs, chain_of_copies<N, NM>());
}

}  // namespace flexcond::bench
