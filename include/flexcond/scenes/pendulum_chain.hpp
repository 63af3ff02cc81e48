#pragma once
// Run-time scene of the seed's validation model (theory brief section 10): N identical
// flexible links, link 0 pinned to the ground at the origin, link k's root (node 0) pinned to
// link k-1's tip (node 1), revolute axes along global z, gravity along -y. The links share one
// model (body/shared_model.hpp).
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
template <class Body, std::size_t... I>
auto chain_bodies(const Body& link, std::index_sequence<I...>) {
  return boost::hana::make_tuple(((void)I, link)...);
}
template <class S, std::size_t... I>
auto chain_joints(std::index_sequence<I...>) {
  return boost::hana::make_tuple(joints::Revolute<joints::ground, 0, S>{0, 0, {}},
                                 joints::Revolute<static_cast<int>(I), static_cast<int>(I) + 1, S>{1, 0, {}}...);
}
}  // namespace detail

/// The chain of N links, each a copy of `link`: a body::FlexibleBodyModel (every link holds its own
/// model) or a body::SharedModel (every link reads the one model it shares), with the effects given
/// (a hana tuple: gravity, loads, actuators; effects/*.hpp). Joint 0 pins link 0 to the ground,
/// joint k (k >= 1) pins link k to link k - 1. Gravity along -y is kept unless the tuple names an
/// effects::Gravity of its own (Gravity{Vector3d::Zero()} for none): it is appended after the
/// effects given, so their input indices stay as written.
template <int N, body::SceneBody Body, class... E>
auto make_pendulum_chain_of(const Body& link, boost::hana::tuple<E...> fx) {
  static_assert(N >= 1, "flexcond: a chain needs at least one link");
  if constexpr (!(std::is_same_v<E, effects::Gravity> || ...)) {
    return make_pendulum_chain_of<N>(link, boost::hana::append(std::move(fx), effects::Gravity{}));
  } else {
    return system::make_scene(detail::chain_bodies(link, std::make_index_sequence<N>{}),
                              detail::chain_joints<typename Body::Scalar>(std::make_index_sequence<N - 1>{}),
                              std::move(fx));
  }
}

/// The chain in scalar S (default double) from a link made by the set-up wing (double), with the
/// effects given: the links share one model (body::SharedModel), cast once to S
/// (body::cast_model) when S is not double.
template <int N, int NM, class S = double, class... E>
auto make_pendulum_chain(const body::FlexibleBodyModel<NM, double>& link, boost::hana::tuple<E...> fx) {
  if constexpr (std::is_same_v<S, double>) {
    return make_pendulum_chain_of<N>(body::share(link), std::move(fx));
  } else {
    return make_pendulum_chain_of<N>(body::share(body::cast_model<S>(link)), std::move(fx));
  }
}

/// The chain with gravity only.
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
