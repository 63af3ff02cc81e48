#pragma once
// What the three acceleration solvers share. A solver is a policy class over the scene type
// that owns exactly the workspace it needs (as Eigen's decompositions do) and offers
//   factor(scene, data, shift, modal)  the iteration matrix [M + diag(shift), Phi_q^T; Phi_q, 0]
//                                   at the state last evaluated into data (shift: an optional
//                                   modal stiffness/damping shift in v layout, zero on the
//                                   reference coordinates; generalized-alpha passes K_e; modal:
//                                   optional full modal blocks of some bodies, ModalFactors),
//   substitute(scene, rhs_v, rhs_c, x, lambda)   [x; lambda] for the right-hand side
//                                   [rhs_v; rhs_c] with the last factorisation,
//   solve(scene, data)              both with the evaluated forces and gamma: data.v_dot, data.lambda.
// All three are noexcept and allocation-free, and report through Status.
#include <array>

#include <Eigen/Core>

#include "flexcond/core/status.hpp"
#include "flexcond/system/scene_data.hpp"

namespace flexcond::solvers {

template <class SceneT>
using ShiftVector = VectorN<typename SceneT::Scalar, SceneT::nv>;

/// Full modal blocks of the iteration matrix: factor[b], when not null, points to the lower
/// Cholesky factor L (NM x NM, column-major, body b's mode count; only the lower triangle is read) of body b's modal block
/// D = L L^T, which then replaces I + diag(shift) for that body (generalized-alpha's geometric
/// stiffness, integrators/generalized_alpha.hpp). The condensed solvers scale the body's modal
/// columns by L^-T instead of D^-1/2 and keep the pointer: L must stay unchanged until the
/// solver's next factor(). inverse_diagonal[b], when not null, points to 1 / L(j, j) (NM entries,
/// kept as long as L), which the condensed solvers' substitutions then multiply by instead of
/// dividing by L's diagonal.
template <class SceneT>
struct ModalFactors {
  std::array<const typename SceneT::Scalar*, (SceneT::num_bodies > 0 ? SceneT::num_bodies : 1)> factor{};
  std::array<const typename SceneT::Scalar*, (SceneT::num_bodies > 0 ? SceneT::num_bodies : 1)> inverse_diagonal{};
};

/// The modal block D = L L^T of a ModalFactors entry (conventional solvers; the condensed ones
/// work with L itself), reading L's lower triangle only.
template <int NM, class S>
Eigen::Matrix<S, NM, NM> modal_block(const S* modal_L) noexcept {
  const Eigen::Matrix<S, NM, NM> L = Eigen::Map<const Eigen::Matrix<S, NM, NM>>(modal_L).template triangularView<Eigen::Lower>();
  return L * L.transpose();
}

/// Generalized forces of the last evaluation in v layout: per body [f_y; f_a].
template <class SceneT>
void gather_forces(const system::SceneData<SceneT>& data, Eigen::Ref<VectorX<typename SceneT::Scalar>> f) noexcept {
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, o = SceneT::v_offset(b);
    const auto& d = system::hana::at_c<b>(data.bodies);
    f.template segment<6>(o) = d.f_y;
    f.template segment<SceneT::nm[b]>(o + 6) = d.f_a;
  });
}

/// Where a factorisation failed (singular_matrix): the body whose condensed mass is not positive
/// definite, or the joint (scene index) and its row that depends on the rows before it; -1 where
/// not known. The structured solver (the default) fills it; the others leave it unknown.
struct FactorFailure {
  int body = -1;
  int joint = -1;
  int row = -1;
};

/// CRTP base: solve() = factor() + substitute() with the evaluated forces.
template <class SceneT, class Derived>
class SolverBase {
 public:
  using Scalar = typename SceneT::Scalar;
  Status solve(const SceneT& scene, system::SceneData<SceneT>& data) noexcept {
    Derived& self = static_cast<Derived&>(*this);
    if (const Status s = self.factor(scene, data); s != Status::ok) return s;
    gather_forces(data, forces_);
    return self.substitute(scene, forces_, data.gamma, data.v_dot, data.lambda);
  }
  /// Where the last factorisation failed; a solver that can tell hides this with its own.
  const FactorFailure& failure() const noexcept { return unknown_failure_; }

 protected:
  static constexpr FactorFailure unknown_failure_{};
  ShiftVector<SceneT> forces_ = ShiftVector<SceneT>::Zero();
};

}  // namespace flexcond::solvers
