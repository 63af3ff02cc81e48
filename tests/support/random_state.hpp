#pragma once
// Random (not necessarily consistent) states for checks that hold pointwise in state space.
#include <random>

#include "flexcond/system/state.hpp"

namespace flexcond::test {

/// Positions O(1) m, random rotations, modal coordinates O(a_scale), velocities O(1).
template <class SceneT>
system::State<SceneT> random_state(const SceneT& scene, unsigned seed, double a_scale = 0.02) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  system::State<SceneT> s = system::initial_state(scene);
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    const int oq = SceneT::q_offset(b), ov = SceneT::v_offset(b), nm = SceneT::nm[b];
    for (int i = 0; i < 3; ++i) s.q[oq + i] = u(gen);
    Eigen::Vector4d p(u(gen), u(gen), u(gen), u(gen));
    s.q.template segment<4>(oq + 3) = p.normalized();
    for (int i = 0; i < nm; ++i) s.q[oq + 7 + i] = a_scale * u(gen);
    for (int i = 0; i < 6 + nm; ++i) s.v[ov + i] = u(gen);
  }
  return s;
}

}  // namespace flexcond::test
