#pragma once
// The suite's closed loop: a spatial RSSR four-bar of three flexible links. Link 0 turns on a
// ground revolute at the origin, links 0-1 and 1-2 are joined by spherical joints, and link 2's
// tip turns on a ground revolute at (pivot_x, 0, 0); that closure joint is eliminated last. Also
// its planar variant, every joint a revolute.
#include <cmath>

#include "flexcond/effects/gravity.hpp"
#include "flexcond/system/scene.hpp"
#include "support/placement.hpp"

namespace flexcond::test {

template <class Link0, class Link1, class Link2>
auto rssr_four_bar(const Link0& link0, const Link1& link1, const Link2& link2, double pivot_x = 1.0) {
  namespace hana = boost::hana;
  using joints::ground;
  joints::GroundAnchor<double> far_pivot;
  far_pivot.point = Vector3d(pivot_x, 0.0, 0.0);
  return system::make_scene(hana::make_tuple(link0, link1, link2),
                            hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Spherical<0, 1>{1, 0, {}},
                                             joints::Spherical<1, 2>{1, 0, {}},
                                             joints::Revolute<2, ground>{1, 0, far_pivot}),
                            hana::make_tuple(effects::Gravity{}));
}

template <class Link>
auto rssr_four_bar(const Link& link, double pivot_x = 1.0) {
  return rssr_four_bar(link, link, link, pivot_x);
}

/// The RSSR four-bar with its two spherical joints replaced by revolutes, gravity as given: planar,
/// so in 3D three of its 20 rows depend on the others (rank 17 for 18 rigid coordinates, one
/// degree of freedom).
template <class Link>
auto planar_four_bar(const Link& link, const Vector3d& gravity = Vector3d(0.0, -9.81, 0.0)) {
  namespace hana = boost::hana;
  using joints::ground;
  joints::GroundAnchor<double> far_pivot;
  far_pivot.point = Vector3d(1.0, 0.0, 0.0);
  return system::make_scene(hana::make_tuple(link, link, link),
                            hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}},
                                             joints::Revolute<1, 2>{1, 0, {}}, joints::Revolute<2, ground>{1, 0, far_pivot}),
                            hana::make_tuple(effects::Gravity{gravity}));
}

/// The unit four-bar (links of 1 m, pivot at 1 m) assembled as a square, links up, across and
/// down, undeformed; crank and rocker turning at crank_rate with the coupler translating: the
/// rigid parallelogram motion, consistent with the joints (0: at rest).
template <class SceneT>
system::State<SceneT> four_bar_square(const SceneT& scene, double crank_rate = 0.0) {
  system::State<SceneT> s = system::initial_state(scene);
  const Matrix3d R[3] = {Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix(), Matrix3d::Identity(),
                         Eigen::AngleAxisd(-M_PI / 2, Vector3d::UnitZ()).toRotationMatrix()};
  const Vector3d origin[3] = {Vector3d::Zero(), Vector3d(0, 1, 0), Vector3d(1, 1, 0)};
  place_bodies<SceneT>(s, R, origin);
  s.v[SceneT::v_offset(0) + 5] = crank_rate;
  s.v[SceneT::v_offset(2) + 5] = crank_rate;
  s.v.template segment<3>(SceneT::v_offset(1)) = Vector3d(-crank_rate, 0.0, 0.0);
  s.v.template segment<3>(SceneT::v_offset(2)) = Vector3d(-crank_rate, 0.0, 0.0);
  return s;
}

}  // namespace flexcond::test
