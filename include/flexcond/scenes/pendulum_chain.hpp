#pragma once
// Run-time scene of the seed's validation model (theory brief section 10): N identical
// flexible links, link 0 pinned to the ground at the origin, link k's root (node 0) pinned to
// link k-1's tip (node 1), revolute axes along global z, gravity along -y.
#include <boost/hana/tuple.hpp>
#include <cmath>
#include <utility>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/system/scene.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::scenes {

namespace detail {
template <int NM, std::size_t... I>
auto chain_bodies(const body::FlexibleBodyModel<NM, double>& link, std::index_sequence<I...>) {
  return boost::hana::make_tuple(((void)I, link)...);
}
template <std::size_t... I>
auto chain_joints(std::index_sequence<I...>) {
  return boost::hana::make_tuple(joints::Revolute<joints::ground, 0>{0, 0, {}},
                                 joints::Revolute<static_cast<int>(I), static_cast<int>(I) + 1>{1, 0, {}}...);
}
}  // namespace detail

template <int N, int NM>
auto make_pendulum_chain(const body::FlexibleBodyModel<NM, double>& link,
                         const Vector3d& gravity = Vector3d(0.0, -9.81, 0.0)) {
  static_assert(N >= 1, "flexcond: a chain needs at least one link");
  return system::make_scene(detail::chain_bodies(link, std::make_index_sequence<N>{}),
                            detail::chain_joints(std::make_index_sequence<N - 1>{}),
                            boost::hana::make_tuple(effects::Gravity{gravity}));
}

/// Released at rest, straight along the direction `angle` (rad, from +x about z; 0 is the seed's
/// horizontal release, -pi/6 the release 30 deg below the horizontal).
template <class SceneT>
system::State<SceneT> chain_initial_state(const SceneT& scene, double length = 1.0, double angle = 0.0) {
  system::State<SceneT> s = system::initial_state(scene);
  const Eigen::Quaterniond p(Eigen::AngleAxisd(angle, Vector3d::UnitZ()));
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    s.position(b) = b * length * Vector3d(std::cos(angle), std::sin(angle), 0.0);
    s.set_rotation(b, p);
  }
  return s;
}

}  // namespace flexcond::scenes
