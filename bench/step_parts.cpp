// What one step of the ten-link pendulum is made of: the median time of each part on a moving
// state (t = 0.3 s of the horizontal release, 1 ms steps of generalized-alpha up to there) -- one full
// evaluation (masses, forces, joints), one kinematic evaluation (the joints alone, as the
// projection evaluates), one factorisation and one substitution of the condensed structured
// solve with generalized-alpha's modal shift, one residual -- and whole steps of the real-time
// scheme (GeneralizedAlpha::real_time()) and of the default generalized-alpha, continuing from that
// state. The sum the real-time scheme's counts predict (2 evaluations, 2 kinematic evaluations,
// 2 factorisations, 4 substitutions and 1 residual: the first iteration solves for the iterate from
// system::iteration_rhs, without one; one iteration, real_time(1): 1, 2, 2, 3, 0) is
// printed next to its measured step: what is left is the integrator's own vector work. 10 links x 8
// and 16 modes; then the same at 8 modes for 10, 20, 40, 80 and 200 links, per link (the growth with
// the chain, docs/performance.md), and the step's workspace at those lengths.
//
//   taskset -c 1 build/release/bench/step_parts
//
// (no Google Benchmark: 7 rounds of 200 calls each, the median round).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/default_link.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;

namespace {
template <class F>
double median_us(F&& f) {
  std::vector<double> rounds;
  for (int r = 0; r < 7; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 200; ++i) f();
    rounds.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 200.0);
  }
  std::sort(rounds.begin(), rounds.end());
  return rounds[3];
}

struct Parts {
  double ev, kin, fa, su, res, rt_step, rt1_step, ga_step;
  double rt_sum() const { return 2 * ev + 2 * kin + 2 * fa + 4 * su + res; }
  double rt1_sum() const { return ev + 2 * kin + 2 * fa + 3 * su; }
};

/// generalized_alpha: also the default generalized-alpha step (ga_step, else 0).
template <int N, int NM, bool generalized_alpha = true>
Parts parts() {
  using SceneT = scenes::PendulumChain<N, NM>;
  using GA = integrators::GeneralizedAlpha<SceneT>;
  const auto scene = std::make_unique<const SceneT>(scenes::make_pendulum_chain<N, NM>(scenes::default_link<NM>()));
  auto data = std::make_unique<system::SceneData<SceneT>>(*scene);
  system::State<SceneT> s = scenes::chain_initial_state(*scene);
  auto rt = std::make_unique<GA>(*scene, GA::real_time());
  for (int i = 0; i < 300; ++i) rt->step(*scene, *data, s, 1e-3);
  const system::State<SceneT> s0 = s;
  auto solver = std::make_unique<solvers::CondensedStructured<SceneT>>(*scene);
  // The modal shift of a 1 ms generalized-alpha step, as the step factors.
  const VectorN<double, SceneT::nv> shift = rt->modal_shift(1e-3);
  VectorN<double, SceneT::nv> x, r_v = VectorN<double, SceneT::nv>::Ones();
  VectorN<double, SceneT::nc> lambda, r_c = VectorN<double, SceneT::nc>::Ones();
  const double ev = median_us([&] { system::evaluate(*scene, *data, s.q, s.v); });
  // As the projection evaluates: c and Phi_q without the joints' rates.
  const double kin = median_us([&] { system::evaluate_kinematics<system::JointDepth::jacobians>(*scene, *data, s.q, s.v); });
  system::evaluate(*scene, *data, s.q, s.v);
  const double fa = median_us([&] { solver->factor(*scene, *data, &shift); });
  const double su = median_us([&] { solver->substitute(*scene, r_v, r_c, x, lambda); });
  const double res = median_us([&] { system::dynamic_residual(*data, x, lambda, r_v, r_c); });
  const double rt_step = median_us([&] { rt->step(*scene, *data, s, 1e-3); });
  s = s0;
  auto rt1 = std::make_unique<GA>(*scene, GA::real_time(1));
  rt1->step(*scene, *data, s, 1e-3);
  const double rt1_step = median_us([&] { rt1->step(*scene, *data, s, 1e-3); });
  double ga_step = 0;
  if constexpr (generalized_alpha) {
    s = s0;
    auto ga = std::make_unique<GA>(*scene);
    ga->step(*scene, *data, s, 1e-3);
    ga_step = median_us([&] { ga->step(*scene, *data, s, 1e-3); });
  }
  return {ev, kin, fa, su, res, rt_step, rt1_step, ga_step};
}

template <int NM>
void ten_links() {
  const Parts p = parts<10, NM>();
  std::printf("10 x %2d: evaluate %6.2f  kinematics %5.2f  factor %5.2f  substitute %5.2f  residual %5.2f | real-time step "
              "%6.2f (parts %6.2f) | one iteration %6.2f (parts %6.2f) | generalized-alpha step %6.2f us\n",
              NM, p.ev, p.kin, p.fa, p.su, p.res, p.rt_step, p.rt_sum(), p.rt1_step, p.rt1_sum(), p.ga_step);
}

template <int N>
void per_link() {
  // Generalized-alpha's iterations vary with the motion the rounds cover: its step is left out here.
  const Parts p = parts<N, 8, false>();
  const double n = N;
  std::printf("%3d x 8, per link: evaluate %5.3f  kinematics %5.3f  factor %5.3f  substitute %5.3f  residual %5.3f | "
              "real-time step %5.3f (parts %5.3f) | one iteration %5.3f us\n",
              N, p.ev / n, p.kin / n, p.fa / n, p.su / n, p.res / n, p.rt_step / n, p.rt_sum() / n, p.rt1_step / n);
}

/// The per-run workspace of an N-link chain's step (its SceneData and GeneralizedAlpha, the
/// solver's blocks inside the latter), in kB: what the step reads and writes besides the one model.
template <int N>
double workspace_kB() {
  using SceneT = scenes::PendulumChain<N, 8>;
  return double(sizeof(system::SceneData<SceneT>) + sizeof(integrators::GeneralizedAlpha<SceneT>)) / 1024.0;
}
}  // namespace

int main() {
  std::printf("ten-link pendulum at t = 0.3 s of the horizontal release, one core; medians in microseconds\n");
  ten_links<8>();
  ten_links<16>();
  std::printf("growth with the chain, 8 modes, each figure divided by the link count\n");
  per_link<10>();
  per_link<20>();
  per_link<40>();
  per_link<80>();
  per_link<200>();
  std::printf("workspace of the 8-mode chain's step (SceneData + GeneralizedAlpha): 10 links %.0f kB, 40 links %.0f kB, "
              "80 links %.0f kB, 200 links %.0f kB\n",
              workspace_kB<10>(), workspace_kB<40>(), workspace_kB<80>(), workspace_kB<200>());
  return 0;
}
