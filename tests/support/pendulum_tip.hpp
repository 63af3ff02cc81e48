#pragma once
// The ten-link pendulum's tip trajectory, shared by the regression test
// (tests/system/test_redesign_guards.cpp) and the program that generated its reference
// (tests/tools/make_pendulum_tip_reference.cpp), so both run exactly the same simulation.
// No doctest here: the generator is a plain program.
#include <vector>

#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "support/state_of.hpp"

namespace flexcond::test {

/// Global position of attachment node `node` of body b: r + A (s + Phi a), computed from the
/// state vector with Eigen's own quaternion (not the library's evaluation), in the scene's scalar
/// (double or float), returned in double.
template <int b, class SceneT>
Vector3d node_position(const SceneT& scene, const StateOf<SceneT>& s, int node) {
  using S = typename SceneT::Scalar;
  constexpr int NM = SceneT::nm[b], o = SceneT::q_offset(b);
  const auto& nd = body::model_of(boost::hana::at_c<b>(scene.bodies)).nodes[node];
  const Eigen::Quaternion<S> p(s.q[o + 3], s.q[o + 4], s.q[o + 5], s.q[o + 6]);
  const Eigen::Matrix<S, NM, 1> a = s.q.template segment<NM>(o + 7);
  const Vector3<S> x = s.q.template segment<3>(o) + p.normalized().toRotationMatrix() * (nd.s + nd.Phi * a);
  return x.template cast<double>();
}

/// The tip of a chain: node 1 (the tip node of scenes::make_link) of its last body.
template <class SceneT>
Vector3d tip_position(const SceneT& scene, const StateOf<SceneT>& s) {
  return node_position<SceneT::num_bodies - 1>(scene, s, 1);
}

struct TipTrajectory {
  Status status = Status::ok;      ///< first failed step's status, or ok
  std::vector<Vector3d> tip;       ///< tip at t = 0, every, 2 every, ... steps
};

/// The README's benchmark run: chain released at rest along +x (scenes::chain_initial_state),
/// RK4 with projection (default options) at step h, solver policy Solver; the tip (node 1 of the
/// last link) recorded every `every` steps, n_steps steps in all.
template <class Solver, class SceneT>
TipTrajectory chain_tip_trajectory(const SceneT& scene, double h, int n_steps, int every) {
  system::SceneData<SceneT> data(scene);
  StateOf<SceneT> s = scenes::chain_initial_state(scene);
  typename integrators::RK4<SceneT, Solver>::Options opt;
  opt.project = true;
  integrators::RK4<SceneT, Solver> rk4(scene, opt);
  TipTrajectory out;
  out.tip.push_back(tip_position(scene, s));
  for (int i = 1; i <= n_steps; ++i) {
    const Status st = rk4.step(scene, data, s, h).status;
    if (st != Status::ok) {
      out.status = st;
      return out;
    }
    if (i % every == 0) out.tip.push_back(tip_position(scene, s));
  }
  return out;
}

/// The same with the solver chosen at run time (solvers::Solver).
template <class SceneT>
TipTrajectory chain_tip_trajectory(const SceneT& scene, solvers::Solver sv, double h, int n_steps, int every) {
  return solvers::with_solver<SceneT>(sv, [&](auto tag) {
    return chain_tip_trajectory<typename decltype(tag)::type>(scene, h, n_steps, every);
  });
}

}  // namespace flexcond::test
