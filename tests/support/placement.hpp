#pragma once
// Puts body b's frame at origin[b] with rotation R[b] (the rest of the state unchanged).
#include "flexcond/system/state.hpp"

namespace flexcond::test {

template <class SceneT, int N>
void place_bodies(system::State<SceneT>& s, const Matrix3d (&R)[N], const Vector3d (&origin)[N]) {
  static_assert(N == SceneT::num_bodies, "one pose per body");
  for (int b = 0; b < N; ++b) {
    s.position(b) = origin[b];
    s.set_rotation(b, Eigen::Quaterniond(R[b]));
  }
}

}  // namespace flexcond::test
