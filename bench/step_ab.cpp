// Side-by-side step cost of two trees of the library: the ten-link 8-mode pendulum (horizontal
// release, 2 s, 1 ms), generalized-alpha with the default options of the tree it is compiled
// against; per-step wall times, the median over every step of 5 runs, the tip error against the
// stored RK4 0.2 ms reference, and evaluations, kinematic evaluations and factorisations a step.
// Compiled once per tree with the same flags, the kernels inline (no kernel library), and run
// alternately on one core, from the repository root after scripts/test.sh (build/test's set-up
// library):
//   git worktree add /tmp/old <commit> && mkdir -p results
//   for t in old new; do root=.; [ $t = old ] && root=/tmp/old
//     clang++-14 -std=c++20 -O3 -DNDEBUG -I$root/include -I$root/tests -isystem /usr/include/eigen3 \
//       $root/bench/step_ab.cpp build/test/libflexcond_setup.a -o results/step_ab_$t; done
//   for r in 1 2 3; do taskset -c 1 results/step_ab_old; taskset -c 1 results/step_ab_new; done
// Give the binaries names of one length (old, new): the same binary run as results/ab_x_p1 and as
// results/ab_x_new took 21.2 and 19.1 us a step (the path, copied onto the stack at start, moves
// every stack address).
// The set-up library comes from the current tree, so both trees must share the body model's layout;
// -march=native needs the set-up library built with it too (Eigen's alignment differs:
// build/release/libflexcond_setup.a after scripts/bench.sh). -DSTEP_AB_REAL_TIME times the real-time
// scheme (GeneralizedAlpha::real_time()) instead of the default options, on a tree that has it;
// -DSTEP_AB_PROJECTION=iteration_matrix (or fresh, held, held_once) sets Options::projection_masses,
// -DSTEP_AB_NEWTON_MATRIX=per_iteration Options::newton_matrix, -DSTEP_AB_ITERATIONS=k the real-time
// scheme's iterations (GeneralizedAlpha::real_time(k)), -DSTEP_AB_RHO=r Options::rho_inf,
// -DSTEP_AB_EXTRAPOLATE=0 the constant-acceleration predictor, -DSTEP_AB_NM=m the links' mode count
// (default 8; the tip error stays against the 8-mode chain's reference), -DSTEP_AB_FORM=direct (or gram) the
// condensed solver's form (CondensationForm; else automatic). A run that fails prints where.
#include <algorithm>
#include <chrono>
#include <string>
#include <cstdio>
#include <vector>
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "support/pendulum_tip_reference.hpp"
#include "support/pendulum_tip.hpp"
using namespace flexcond;
int main() {
#ifdef STEP_AB_NM
  constexpr int NM = STEP_AB_NM;
#else
  constexpr int NM = 8;
#endif
  const auto scene = scenes::make_pendulum_chain<10, NM>(scenes::make_link<NM>({}));
  using SceneT = std::decay_t<decltype(scene)>;
#ifdef STEP_AB_FORM
  using GA = integrators::GeneralizedAlpha<SceneT, solvers::CondensedStructured<SceneT, solvers::CondensationForm::STEP_AB_FORM>>;
#else
  using GA = integrators::GeneralizedAlpha<SceneT>;
#endif
  namespace ref = test::pendulum_tip_reference;
  std::vector<double> us;
  double err = 0; long fa = 0, kin = 0, ev = 0;
  for (int run = 0; run < 5; ++run) {
    system::SceneData<SceneT> data(scene);
    auto s = scenes::chain_initial_state(scene);
#if defined(STEP_AB_ITERATIONS) && !defined(STEP_AB_REAL_TIME)
#error "STEP_AB_ITERATIONS sets the real-time scheme's iterations: define STEP_AB_REAL_TIME too"
#elif defined(STEP_AB_REAL_TIME) && defined(STEP_AB_ITERATIONS)
    typename GA::Options opt = GA::real_time(STEP_AB_ITERATIONS);
#elif defined(STEP_AB_REAL_TIME)
    typename GA::Options opt = GA::real_time();
#else
    typename GA::Options opt;
#endif
#ifdef STEP_AB_NEWTON_MATRIX
    opt.newton_matrix = integrators::NewtonMatrix::STEP_AB_NEWTON_MATRIX;
#endif
#ifdef STEP_AB_RHO
    opt.rho_inf = STEP_AB_RHO;
#endif
#ifdef STEP_AB_EXTRAPOLATE
    opt.extrapolate = STEP_AB_EXTRAPOLATE;
#endif
#ifdef STEP_AB_PROJECTION
    opt.projection_masses = stabilization::ProjectionMasses::STEP_AB_PROJECTION;
#endif
    GA ga(scene, opt);
    for (int k = 1; k < ref::samples; ++k) {
      for (int i = 0; i < 100; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto r = ga.step(scene, data, s, 1e-3);
        us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        if (r.status != Status::ok) {
          std::printf("failed at t = %.3f s (%s)\n", s.t, std::string(to_string(r.status)).c_str());
          return 1;
        }
        fa += r.factorizations; kin += r.kinematic_evaluations; ev += r.evaluations;
      }
      const Vector3d p = test::node_position<SceneT::num_bodies - 1>(scene, s, 1);
      err = std::max(err, (p - Vector3d(ref::tip[k][0], ref::tip[k][1], ref::tip[k][2])).norm());
    }
  }
  std::sort(us.begin(), us.end());
  std::printf("median %.2f us  p99 %.1f  err %.3e m  ev %.2f kin %.2f fact %.2f\n", us[us.size() / 2], us[us.size() * 99 / 100], err,
              ev / 1e4, kin / 1e4, fa / 1e4);
}
