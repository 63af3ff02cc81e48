#pragma once
// The reactions of a scene whose redundant rows were removed (system/dependent_rows.hpp), spread
// over every row as the multipliers of least norm. A solver with rows removed returns multipliers
// that are zero in those rows: the constraint forces Phi_q^T lambda are right, but the split among
// the joints depends on which rows went. Every lambda with the same forces differs by a null vector
// of Phi_q^T, so the least-norm one is the projection onto range(Phi_q), the same whichever rows
// were removed (for a planar loop in 3D: the out-of-plane load shared by every joint).
//
// For a frame's output, not the step: allocated at construction, then each update is one kinematic
// evaluation of the scene with every row and a column-pivoted QR of Phi_q (O(nc^2 nv)), noexcept
// and allocation-free.
#include <Eigen/QR>

#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/sensors.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::system {

/// The scene with no row removed.
template <class SceneT>
SceneT with_every_row(SceneT scene) noexcept {
  static_for<SceneT::num_joints>([&](auto jc) {
    auto& joint = hana::at_c<decltype(jc)::value>(scene.joints);
    if constexpr (requires { joint.removed_rows; }) joint.removed_rows = 0;
  });
  return scene;
}

/// Phi_q (nc x nv) at the state `data` was last evaluated at, into m (sized nc x nv): each
/// joint's rows [Jy Ja] in the columns of its bodies. Removed rows are zero (the evaluation
/// zeroes them).
template <class SceneT>
void put_constraint_jacobian(const SceneData<SceneT>& data, Eigen::Ref<MatrixX<typename SceneT::Scalar>> m) noexcept {
  m.setZero();
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value, R = SceneT::rows[j], g = SceneT::row_offset(j);
    using JointT = std::decay_t<decltype(hana::at_c<j>(std::declval<const SceneT&>().joints))>;
    const auto& jb = hana::at_c<j>(data.joints);
    const auto side = [&](auto bc, const auto& Jy, const auto& Ja) {
      constexpr int b = decltype(bc)::value;
      if constexpr (b >= 0) {
        constexpr int o = SceneT::v_offset(b), nm = std::decay_t<decltype(Ja)>::ColsAtCompileTime;
        m.template block<R, 6>(g, o) += Jy;
        m.template block<R, nm>(g, o + 6) += Ja;
      }
    };
    side(std::integral_constant<int, JointT::body_i>{}, jb.Jy_i, jb.Ja_i);
    side(std::integral_constant<int, JointT::body_j>{}, jb.Jy_j, jb.Ja_j);
  });
}

template <class SceneT>
class MinimumNormReactions {
 public:
  using Scalar = typename SceneT::Scalar;
  using ConstraintVector = VectorN<Scalar, SceneT::nc>;
  static constexpr int nc = SceneT::nc, nv = SceneT::nv;

  /// tolerance: a QR pivot below it times the largest counts as zero (as in dependent_rows).
  explicit MinimumNormReactions(const SceneT& scene, Scalar tolerance = Scalar(1e-9))
      : scene_(with_every_row(scene)), data_(scene_), jacobian_(MatrixX<Scalar>::Zero(nc, nv)), qr_(nc, nv),
        y_(VectorX<Scalar>::Zero(nc)) {
    qr_.setThreshold(tolerance);
  }

  /// The least-norm multipliers with the forces of `lambda` (a solver's, at `state`).
  Status update(const State<SceneT>& state, const ConstraintVector& lambda) noexcept {
    data_.time = state.t;
    if (const Status s = evaluate_kinematics(scene_, data_, state.q, state.v); s != Status::ok) return s;
    put_constraint_jacobian(data_, jacobian_);
    qr_.compute(jacobian_);
    rank_ = static_cast<int>(qr_.rank());
    // range(Phi_q) is spanned by the first `rank` columns of Q = H_0 ... H_{m-1}: y = Q^T lambda,
    // keep those, back. The reflectors by hand: Eigen's HouseholderSequence::adjoint() allocates.
    y_ = lambda;
    const Eigen::Index m = qr_.hCoeffs().size();
    for (Eigen::Index k = 0; k < m; ++k) reflect(k);
    y_.tail(nc - rank_).setZero();
    for (Eigen::Index k = m - 1; k >= 0; --k) reflect(k);
    if (!all_finite(y_)) return Status::non_finite;
    lambda_ = y_;
    return Status::ok;
  }

  const ConstraintVector& multipliers() const noexcept { return lambda_; }
  int rank() const noexcept { return rank_; }  ///< of Phi_q at the last update
  /// Joint J's reaction from the least-norm multipliers (system::joint_reaction on every row).
  template <int J>
  Wrench<Scalar> reaction() const noexcept {
    return joint_reaction<J>(scene_, data_, lambda_);
  }

 private:
  /// y <- H_k y, H_k = I - tau_k v_k v_k^T, v_k = [1; the k-th column of matrixQR below its diagonal].
  void reflect(Eigen::Index k) noexcept {
    const Eigen::Index n = nc - k;
    const Eigen::Ref<const VectorX<Scalar>> v = qr_.matrixQR().col(k).tail(n - 1);
    const Scalar d = qr_.hCoeffs()[k] * (y_[k] + v.dot(y_.tail(n - 1)));
    y_[k] -= d;
    y_.tail(n - 1) -= d * v;
  }

  SceneT scene_;
  SceneData<SceneT> data_;
  MatrixX<Scalar> jacobian_;
  Eigen::ColPivHouseholderQR<MatrixX<Scalar>> qr_;
  VectorX<Scalar> y_;
  ConstraintVector lambda_ = ConstraintVector::Zero();
  int rank_ = 0;
};

}  // namespace flexcond::system
