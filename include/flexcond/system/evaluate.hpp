#pragma once
// One evaluation of the scene at (q, v): every body's mass blocks and forces (intrinsic plus
// the scene's effects), and every joint's rows scattered into the bodies' constraint stacks
// and the global gamma and value vectors.
#include <boost/hana/tuple.hpp>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/core/status.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::system {

template <class SceneT>
Status evaluate(const SceneT& scene, SceneData<SceneT>& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& v) noexcept {
  if (!q.allFinite() || !v.allFinite()) return Status::non_finite;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    constexpr int nq_b = 7 + SceneT::nm[b], nv_b = 6 + SceneT::nm[b];
    const auto& model = hana::at_c<b>(scene.bodies);
    auto& d = hana::at_c<b>(data.bodies);
    body::body_dynamics(model, d, q.template segment<nq_b>(SceneT::q_offset(b)),
                        v.template segment<nv_b>(SceneT::v_offset(b)));
    static_for<SceneT::num_effects>([&](auto ec) {
      hana::at_c<decltype(ec)::value>(scene.effects).apply(model, d);
    });
  });
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    constexpr int bi = SceneT::side_i[j], bj = SceneT::side_j[j], R = SceneT::rows[j];
    const auto& joint = hana::at_c<j>(scene.joints);
    auto& jb = hana::at_c<j>(data.joints);
    auto side = [&](auto bc, int node) {
      constexpr int b = decltype(bc)::value;
      if constexpr (b < 0) {
        return joints::GroundSide<double>{joint.anchor};
      } else {
        const auto& model = hana::at_c<b>(scene.bodies);
        return joints::BodySide<SceneT::nm[b], double>{model.nodes[node], hana::at_c<b>(data.bodies)};
      }
    };
    joints::evaluate_joint(joint, side(std::integral_constant<int, bi>{}, joint.node_i),
                           side(std::integral_constant<int, bj>{}, joint.node_j), jb);
    data.value.template segment<R>(SceneT::row_offset(j)) = jb.value;
    data.gamma.template segment<R>(SceneT::row_offset(j)) = jb.gamma;
    if constexpr (bi >= 0) {
      auto& d = hana::at_c<bi>(data.bodies);
      d.Phi_y.template middleRows<R>(SceneT::local_offset(j, bi)) = jb.Jy_i;
      d.Phi_a.template middleRows<R>(SceneT::local_offset(j, bi)) = jb.Ja_i;
    }
    if constexpr (bj >= 0) {
      auto& d = hana::at_c<bj>(data.bodies);
      d.Phi_y.template middleRows<R>(SceneT::local_offset(j, bj)) = jb.Jy_j;
      d.Phi_a.template middleRows<R>(SceneT::local_offset(j, bj)) = jb.Ja_j;
    }
  });
  return Status::ok;
}

}  // namespace flexcond::system
