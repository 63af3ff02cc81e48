#pragma once
// Mechanical energy and momentum of a scene at the state last passed to evaluate():
// kinetic 1/2 v^T M v, strain 1/2 a^T K_aa a, and the potential of every effect that has one.
#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::system {

/// In the scene's scalar S; Energy is the double one.
template <class S>
struct BasicEnergy {
  S kinetic = S(0), strain = S(0), potential = S(0);
  S total() const noexcept { return kinetic + strain + potential; }
};
using Energy = BasicEnergy<double>;

template <class E, class M, class D>
concept HasPotential = requires(const E& e, const M& m, const D& d) { e.potential(m, d); };

template <class E, class SceneT, class D>
concept HasScenePotential = requires(const E& e, const SceneT& s, const D& d) { e.potential_scene(s, d); };

template <class SceneT>
BasicEnergy<typename SceneT::Scalar> energy(const SceneT& scene, const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& q,
                                            const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v) noexcept {
  BasicEnergy<typename SceneT::Scalar> e;
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b];
    const auto& m = body::model_of(hana::at_c<b>(scene.bodies));
    const auto& d = hana::at_c<b>(data.bodies);
    e.kinetic += body::kinetic_energy(d, v.template segment<6 + NM>(SceneT::v_offset(b)));
    e.strain += body::strain_energy(m, q.template segment<7 + NM>(SceneT::q_offset(b)));
    static_for<SceneT::num_effects>([&](auto ec) {
      const auto& eff = hana::at_c<decltype(ec)::value>(scene.effects);
      if constexpr (HasPotential<std::decay_t<decltype(eff)>, std::decay_t<decltype(m)>, std::decay_t<decltype(d)>>)
        e.potential += eff.potential(m, d);
    });
  });
  static_for<SceneT::num_effects>([&](auto ec) {
    const auto& eff = hana::at_c<decltype(ec)::value>(scene.effects);
    if constexpr (HasScenePotential<std::decay_t<decltype(eff)>, SceneT, SceneData<SceneT>>)
      e.potential += eff.potential_scene(scene, data);
  });
  return e;
}

/// Linear momentum P and angular momentum L about the global origin.
template <class SceneT>
void momentum(const SceneT& scene, const SceneData<SceneT>& data, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& v,
              Vector3<typename SceneT::Scalar>& P, Vector3<typename SceneT::Scalar>& L) noexcept {
  using S = typename SceneT::Scalar;
  P.setZero();
  L.setZero();
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, NM = SceneT::nm[b];
    const auto& d = hana::at_c<b>(data.bodies);
    const VectorN<S, 6 + NM> vb = v.template segment<6 + NM>(SceneT::v_offset(b));
    // Generalized momentum M v: the first three rows are A p_u (global), the next three p_w (body).
    Vector6<S> p = d.M_yy * vb.template head<6>();
    if constexpr (NM > 0) p.noalias() += d.M_ya * vb.template tail<NM>();
    P += p.template head<3>();
    L += d.r.cross(p.template head<3>()) + d.A * p.template tail<3>();
    (void)scene;
  });
}

}  // namespace flexcond::system
