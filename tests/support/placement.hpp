#pragma once
// Puts body b's frame at origin[b] with rotation R[b] (the rest of the state unchanged).
#include "flexcond/system/state.hpp"

namespace flexcond::test {

template <class SceneT, int N>
void place_bodies(system::State& s, const Matrix3d (&R)[N], const Vector3d (&origin)[N]) {
  static_assert(N == SceneT::num_bodies, "one pose per body");
  for (int b = 0; b < N; ++b) {
    s.q.segment<3>(SceneT::q_offset(b)) = origin[b];
    const Eigen::Quaterniond p(R[b]);
    s.q.segment<4>(SceneT::q_offset(b) + 3) << p.w(), p.x(), p.y(), p.z();
  }
}

}  // namespace flexcond::test
