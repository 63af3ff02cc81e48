#pragma once
// Modal damping as effects the scene names: a diagonal D_aa on the modal velocities (the modes
// are mass-orthonormal and K_aa is diagonal, so Rayleigh damping alpha M_aa + beta K_aa stays
// diagonal: d_i = alpha + beta omega_i^2). A scene without a damping effect has no damping
// beyond the body model's own (FlexibleBodyModel::damping, set explicitly by the set-up, e.g.
// LinkSpec::damping_ratio). Each term is used as given: stiffness-only Rayleigh (alpha = 0,
// beta > 0) damps every mode by beta omega_i^2, nothing is dropped.
// The implicit integrator takes the same diagonal into its iteration matrix and the explicit
// ones into their stability limit (total_modal_damping below).
#include <boost/hana/tuple.hpp>
#include <cmath>

#include "flexcond/core/static_for.hpp"
#include "flexcond/effects/effect.hpp"

namespace flexcond::effects {

inline constexpr int all_bodies = -1;

/// d_i = alpha + beta omega_i^2 + 2 zeta omega_i on every mode of body B (all_bodies: of every
/// flexible body). alpha in 1/s (mass-proportional), beta in s (stiffness-proportional), zeta
/// the same ratio on every mode.
template <int B = all_bodies>
struct ModalDamping {
  double alpha = 0.0, beta = 0.0, ratio = 0.0;

  template <int b, class Model>
  typename Model::ModalVector modal_damping(std::integral_constant<int, b>, const Model& m) const noexcept {
    using S = typename Model::Scalar;
    typename Model::ModalVector d = Model::ModalVector::Zero();
    if constexpr (B == all_bodies || B == b) {
      d.array() = S(alpha) + S(beta) * m.omega2.array();
      if (ratio != 0.0) d.array() += S(2 * ratio) * m.omega2.array().sqrt();
    }
    return d;
  }
  template <class T>
  void apply(T& t) const noexcept {
    if constexpr ((B == all_bodies || B == T::body) && T::nm > 0)
      t.data.f_a -= modal_damping(std::integral_constant<int, T::body>{}, t.model).cwiseProduct(t.data.adot);
  }
};

/// A damping ratio per mode of body B (NM its mode count): d_i = 2 zeta_i omega_i.
template <int B, int NM>
struct ModalDampingRatios {
  Eigen::Matrix<double, NM, 1> ratios = Eigen::Matrix<double, NM, 1>::Zero();

  template <int b, class Model>
  typename Model::ModalVector modal_damping(std::integral_constant<int, b>, const Model& m) const noexcept {
    typename Model::ModalVector d = Model::ModalVector::Zero();
    if constexpr (B == b) {
      static_assert(Model::nm == NM, "flexcond: ModalDampingRatios<B, NM>: NM must be body B's mode count");
      d.array() = (2.0 * ratios.array()).template cast<typename Model::Scalar>() * m.omega2.array().sqrt();
    }
    return d;
  }
  template <class T>
  void apply(T& t) const noexcept {
    if constexpr (T::body == B)
      t.data.f_a -= modal_damping(std::integral_constant<int, B>{}, t.model).cwiseProduct(t.data.adot);
  }
};

template <class E, class Model>
concept ModalDampingEffect =
    requires(const E& e, const Model& m) { e.modal_damping(std::integral_constant<int, 0>{}, m); };

/// Body B's whole modal damping diagonal: the model's own plus every damping effect's.
template <int B, class SceneT>
auto total_modal_damping(const SceneT& scene) noexcept {
  const auto& m = body::model_of(boost::hana::at_c<B>(scene.bodies));
  using Model = std::decay_t<decltype(m)>;
  typename Model::ModalVector d = m.damping;
  static_for<SceneT::num_effects>([&](auto ec) {
    const auto& e = boost::hana::at_c<decltype(ec)::value>(scene.effects);
    if constexpr (ModalDampingEffect<std::decay_t<decltype(e)>, Model>)
      d += e.modal_damping(std::integral_constant<int, B>{}, m);
  });
  return d;
}

}  // namespace flexcond::effects
