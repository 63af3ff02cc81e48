#pragma once
// Redundant joints: the constraint rows that depend on the others at a state (a planar loop
// modelled in 3D repeats its out-of-plane rows), found by a rank-revealing QR of the constraint
// Jacobian, reported by joint and row, and removed from every solver (joints::Joint::removed_rows:
// zero row, unit pivot, zero multiplier); the multipliers of least norm with the same constraint
// forces, which spread the reactions over all rows again. Set-up-time code like system::assemble:
// dense factorisations, it allocates, it may throw.
#include <Eigen/QR>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/minimum_norm_reactions.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::system {

struct ConstraintRow {
  int joint = 0, row = 0;  ///< joint index in the scene, row within the joint
};

struct DependentRows {
  int rank = 0;  ///< of the constraint Jacobian Phi_q (modal columns included)
  int rows = 0;  ///< the scene's constraint rows
  std::vector<ConstraintRow> dependent;  ///< rows - rank of them, each depending on the others
};

/// Phi_q (nc x nv) at the state evaluated last in data.
template <class SceneT>
MatrixX<double> constraint_jacobian(const SceneData<SceneT>& data) {
  MatrixX<double> m(SceneT::nc, SceneT::nv);
  put_constraint_jacobian(data, m);
  return m;
}

namespace detail {
template <class SceneT>
MatrixX<double> jacobian_at(const SceneT& scene, const State<SceneT>& state) {
  static_assert(std::is_same_v<typename SceneT::Scalar, double>, "flexcond: dependent rows are found in double");
  SceneData<SceneT> data(scene);
  data.time = state.t;
  if (evaluate_kinematics(scene, data, state.q, state.v) != Status::ok)
    throw std::invalid_argument("flexcond: dependent rows: the state is not finite");
  return constraint_jacobian(data);
}

template <class SceneT>
ConstraintRow row_of(int g) {
  ConstraintRow r;
  for (int j = 0; j < SceneT::num_joints; ++j)
    if (g >= SceneT::row_offset(j) && g < SceneT::row_offset(j) + SceneT::rows[j]) r = {j, g - SceneT::row_offset(j)};
  return r;
}

}  // namespace detail

/// The rows of Phi_q at `state` (every row, also those removed already) that depend on the others:
/// column-pivoted QR of Phi_q^T, a pivot below tolerance times the largest counting as zero; the
/// rows it orders last are reported.
template <class SceneT>
DependentRows dependent_rows(const SceneT& scene, const State<SceneT>& state, double tolerance = 1e-9) {
  const MatrixX<double> J = detail::jacobian_at(with_every_row(scene), state);
  Eigen::ColPivHouseholderQR<MatrixX<double>> qr(J.transpose());
  qr.setThreshold(tolerance);
  DependentRows out;
  out.rows = SceneT::nc;
  out.rank = static_cast<int>(qr.rank());
  const Eigen::VectorXi perm = qr.colsPermutation().indices();
  for (int k = out.rank; k < SceneT::nc; ++k) out.dependent.push_back(detail::row_of<SceneT>(perm[k]));
  return out;
}

/// Removes exactly the rows in `rows.dependent` (earlier removals are undone first); returns how
/// many. Throws std::invalid_argument when a row belongs to a joint type without removed_rows.
template <class SceneT>
int remove_dependent_rows(SceneT& out, const DependentRows& rows) {
  SceneT scene = with_every_row(out);  // `out` changes only when every row was removable
  int removed = 0;
  for (const ConstraintRow& r : rows.dependent) {
    bool done = false;
    static_for<SceneT::num_joints>([&](auto jc) {
      constexpr int j = decltype(jc)::value;
      static_assert(SceneT::rows[j] <= 8, "flexcond: removed_rows is a mask of 8 rows");
      if (j != r.joint) return;
      auto& joint = hana::at_c<j>(scene.joints);
      if constexpr (requires { joint.removed_rows; }) {
        if (r.row >= 0 && r.row < SceneT::rows[j]) {
          joint.removed_rows = static_cast<std::uint8_t>(joint.removed_rows | (1u << r.row));
          done = true;
        }
      }
    });
    if (!done)
      throw std::invalid_argument("flexcond: row " + std::to_string(r.row) + " of joint " + std::to_string(r.joint) +
                                  " cannot be removed (no such row, or a joint type without removed_rows)");
    ++removed;
  }
  out = scene;
  return removed;
}

/// The multipliers of least norm over every row (removed ones too) that give the same constraint
/// forces Phi_q^T lambda as `lambda` at `state`: a solver's multipliers with rows removed differ
/// from them by a null vector of Phi_q^T, these are the same whichever rows were removed. Once;
/// a run that reads them every frame keeps a MinimumNormReactions instead.
template <class SceneT>
VectorX<double> minimum_norm_multipliers(const SceneT& scene, const State<SceneT>& state,
                                         const VectorN<double, SceneT::nc>& lambda) {
  MinimumNormReactions<SceneT> reactions(scene);
  if (reactions.update(state, lambda) != Status::ok)
    throw std::invalid_argument("flexcond: minimum-norm multipliers: the state is not finite");
  return reactions.multipliers();
}

}  // namespace flexcond::system
