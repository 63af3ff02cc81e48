#pragma once
// Run-time scene of the seed's validation model (theory brief section 10): N identical
// flexible links, link 0 pinned to the ground at the origin, link k's root (node 0) pinned to
// link k-1's tip (node 1), revolute axes along global z, gravity along -y.
#include <boost/hana/append.hpp>
#include <boost/hana/tuple.hpp>
#include <cmath>
#include <type_traits>
#include <utility>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/system/scene.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::scenes {

namespace detail {
template <int NM, class S, std::size_t... I>
auto chain_bodies(const body::FlexibleBodyModel<NM, S>& link, std::index_sequence<I...>) {
  return boost::hana::make_tuple(((void)I, link)...);
}
template <class S, std::size_t... I>
auto chain_joints(std::index_sequence<I...>) {
  return boost::hana::make_tuple(joints::Revolute<joints::ground, 0, S>{0, 0, {}},
                                 joints::Revolute<static_cast<int>(I), static_cast<int>(I) + 1, S>{1, 0, {}}...);
}
template <int N, int NM, class S, class Effects>
auto chain_scene(const body::FlexibleBodyModel<NM, S>& link, Effects effects) {
  return system::make_scene(chain_bodies(link, std::make_index_sequence<N>{}),
                            chain_joints<S>(std::make_index_sequence<N - 1>{}), std::move(effects));
}
}  // namespace detail

/// The chain with the effects given (a hana tuple: gravity, loads, actuators; effects/*.hpp).
/// Joint 0 pins link 0 to the ground, joint k (k >= 1) pins link k to link k - 1. Gravity along
/// -y is kept unless the tuple names an effects::Gravity of its own (Gravity{Vector3d::Zero()}
/// for none): it is appended after the effects given, so their input indices stay as written.
template <int N, int NM, class S = double, class... E>
auto make_pendulum_chain(const body::FlexibleBodyModel<NM, double>& link, boost::hana::tuple<E...> fx) {
  static_assert(N >= 1, "flexcond: a chain needs at least one link");
  if constexpr (!(std::is_same_v<E, effects::Gravity> || ...)) {
    return make_pendulum_chain<N, NM, S>(link, boost::hana::append(std::move(fx), effects::Gravity{}));
  } else if constexpr (std::is_same_v<S, double>) {
    return detail::chain_scene<N>(link, std::move(fx));
  } else {
    return detail::chain_scene<N>(body::cast_model<S>(link), std::move(fx));
  }
}

/// The chain in scalar S (default double) from a link made by the set-up wing (double); for
/// another S the link is cast once (body::cast_model) and every link is a copy of the cast model.
template <int N, int NM, class S = double>
auto make_pendulum_chain(const body::FlexibleBodyModel<NM, double>& link,
                         const Vector3d& gravity = Vector3d(0.0, -9.81, 0.0)) {
  return make_pendulum_chain<N, NM, S>(link, boost::hana::make_tuple(effects::Gravity{gravity}));
}

/// The type of make_pendulum_chain<N, NM, S>(link) (gravity only): what a unit names to declare or
/// share the chain's integrators (integrators/instantiate.hpp) or to hold it as a member.
template <int N, int NM, class S = double>
using PendulumChain = decltype(make_pendulum_chain<N, NM, S>(std::declval<const body::FlexibleBodyModel<NM, double>&>()));

/// Released at rest, straight along the direction `angle` (rad, from +x about z; 0 is the seed's
/// horizontal release, -pi/6 the release 30 deg below the horizontal).
template <class SceneT>
system::State<SceneT> chain_initial_state(const SceneT& scene, typename SceneT::Scalar length = 1,
                                          typename SceneT::Scalar angle = 0) {
  using S = typename SceneT::Scalar;
  system::State<SceneT> s = system::initial_state(scene);
  const Quaternion<S> p(AngleAxis<S>(angle, Vector3<S>::UnitZ()));
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    s.position(b) = static_cast<S>(b) * length * Vector3<S>(std::cos(angle), std::sin(angle), S(0));
    s.set_rotation(b, p);
  }
  return s;
}

}  // namespace flexcond::scenes
