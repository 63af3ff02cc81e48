#pragma once
// Assembly: a state that satisfies the joints, from a rough pose. Positions by Gauss-Newton on
// c(q) = 0, each correction the smallest in the mass metric among those that zero the linearised
// constraints on the free coordinates,
//   delta_f = argmin 1/2 delta^T M_ff delta  s.t.  Phi_f delta = -c(q)
//           = L^-T y,  y the minimum-norm least-squares solution of (Phi_f L^-T) y = -c,  M_ff = L L^T,
// with a backtracking line search on max |c|; then the velocities, v_f += the same projection of
// -(Phi_q v + c_t). The minimum-norm solve (a complete orthogonal decomposition, rank-revealing)
// also serves dependent (redundant) joint rows, which a consistent pose satisfies anyway.
// Set-up-time code, not for the step: it forms dense nv x nv and nc x nv matrices and allocates.
#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "flexcond/solvers/conventional.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::system {

struct AssemblyOptions {
  /// Positions: iterate until max |c(q)| <= tolerance (m, or rad-equivalent). Where round-off stops
  /// the descent first (no step along the correction lowers max |c| any more), the pose counts as
  /// assembled when max |c| <= attainable, else assembly fails.
  double tolerance = 1e-12, attainable = 1e-10;
  double velocity_tolerance = 1e-10;  ///< max |Phi_q v + c_t| (m/s) of assembled velocities
  int max_iterations = 50;
  /// false (default): the modal coordinates and rates are kept as given and only the bodies'
  /// reference poses move (a rough pose is closed by moving bodies, not by deforming them); true:
  /// they are corrected too, in the same mass metric (for a nearly consistent deformed state).
  bool adjust_modes = false;
  /// Velocity coordinates (Scene::nv entries, State::v layout) kept as given, with the matching
  /// position coordinates; empty: none. fix_pose() marks a body's pose.
  std::vector<bool> fixed;
};

/// Keeps body b's pose (position and rotation) as given in assemble().
template <class SceneT>
void fix_pose(AssemblyOptions& opt, int b) {
  opt.fixed.resize(SceneT::nv, false);
  for (int i = 0; i < 6; ++i) opt.fixed[static_cast<std::size_t>(SceneT::v_offset(b) + i)] = true;
}

struct AssemblyReport {
  Status status = Status::ok;  ///< ok, not_converged (not reached: a pose the joints cannot take), singular_matrix, non_finite
  int iterations = 0;          ///< position corrections taken
  double position_residual = std::numeric_limits<double>::quiet_NaN();  ///< max |c(q)| at the end
  double velocity_residual = std::numeric_limits<double>::quiet_NaN();  ///< max |Phi_q v + c_t| at the end
  double correction = 0.0;     ///< max |q_assembled - q_given| over the coordinates (how rough the pose was)
  int rank = 0;                ///< rank of the free constraint Jacobian at the assembled pose
};

namespace detail {
/// The minimum-mass-norm correction of the free coordinates that moves the linearised constraints
/// by -rhs, from the augmented matrix of the last evaluation. False if M_ff is not positive definite.
template <class SceneT>
bool assembly_correction(const MatrixX<double>& augmented, const std::vector<int>& free, const VectorX<double>& rhs,
                         VectorX<double>& delta, int& rank) {
  constexpr int nv = SceneT::nv, nc = SceneT::nc;
  const int nf = static_cast<int>(free.size());
  MatrixX<double> M(nf, nf), Phi(nc, nf);
  for (int a = 0; a < nf; ++a) {
    for (int b = 0; b < nf; ++b) M(a, b) = augmented(free[a], free[b]);
    for (int r = 0; r < nc; ++r) Phi(r, a) = augmented(nv + r, free[a]);
  }
  const Eigen::LLT<MatrixX<double>> llt(M);
  if (llt.info() != Eigen::Success) return false;
  // B = Phi_f L^-T, so B y = Phi_f delta with delta = L^-T y and |y| = |delta|_M.
  const MatrixX<double> B = llt.matrixL().solve(Phi.transpose()).transpose();
  const Eigen::CompleteOrthogonalDecomposition<MatrixX<double>> cod(B);
  rank = static_cast<int>(cod.rank());
  const VectorX<double> y = cod.solve(VectorX<double>(-rhs));
  const VectorX<double> d = llt.matrixU().solve(y);
  delta.setZero(nv);
  for (int a = 0; a < nf; ++a) delta[free[a]] = d[a];
  return true;
}
}  // namespace detail

/// Moves `state` (q, then v) onto the joints at time state.t. On any status but ok, `state` is
/// unchanged; the report says how far the last iterate was.
template <class SceneT>
AssemblyReport assemble(const SceneT& scene, State<SceneT>& state, const AssemblyOptions& opt = {}) {
  static_assert(std::is_same_v<typename SceneT::Scalar, double>, "flexcond: assemble() works in double");
  constexpr int nv = SceneT::nv, nc = SceneT::nc;
  AssemblyReport rep;
  if (!opt.fixed.empty() && static_cast<int>(opt.fixed.size()) != nv)
    setup_error("flexcond: AssemblyOptions::fixed needs one entry per velocity coordinate (Scene::nv)");
  if (!state.q.allFinite() || !state.v.allFinite()) {
    rep.status = Status::non_finite;
    return rep;
  }
  std::vector<bool> moves(nv, true);
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value;
    if (!opt.adjust_modes)
      for (int i = 6; i < 6 + SceneT::nm[b]; ++i) moves[static_cast<std::size_t>(SceneT::v_offset(b) + i)] = false;
  });
  for (std::size_t i = 0; i < opt.fixed.size(); ++i)
    if (opt.fixed[i]) moves[i] = false;
  std::vector<int> free;
  for (int i = 0; i < nv; ++i)
    if (moves[static_cast<std::size_t>(i)]) free.push_back(i);

  SceneData<SceneT> data(scene);
  data.time = state.t;
  State<SceneT> s = state;
  MatrixX<double> augmented(nv + nc, nv + nc);
  VectorX<double> delta(nv), rhs(nc);
  const auto violation = [&](const State<SceneT>& x, double& out) {
    const Status st = evaluate(scene, data, x.q, x.v);
    out = st == Status::ok ? (nc > 0 ? data.value.cwiseAbs().maxCoeff() : 0.0) : std::numeric_limits<double>::infinity();
    return st;
  };
  double c = 0.0;
  if ((rep.status = violation(s, c)) != Status::ok) return rep;
  for (; c > opt.tolerance; ++rep.iterations) {
    if (rep.iterations == opt.max_iterations) {
      rep.status = Status::not_converged;
      rep.position_residual = c;
      return rep;
    }
    solvers::assemble_augmented<SceneT>(data, nullptr, augmented);
    rhs = data.value;
    if (!detail::assembly_correction<SceneT>(augmented, free, rhs, delta, rep.rank)) {
      rep.status = Status::singular_matrix;
      return rep;
    }
    // Full Gauss-Newton step, halved while it does not reduce the violation (far from the pose the
    // linearisation can overshoot).
    double step = 1.0, c_new = c;
    State<SceneT> trial = s;
    for (int k = 0; k < 30; ++k, step *= 0.5) {
      trial.q = s.q;
      retract<SceneT>(trial.q, VectorX<double>(step * delta));
      if (violation(trial, c_new) == Status::ok && c_new < c) break;
    }
    if (!(c_new < c)) {
      if (c <= opt.attainable) break;  // round-off reached: as assembled as the arithmetic allows
      rep.status = Status::not_converged;  // no descent: the joints cannot take this pose from here
      rep.position_residual = c;
      return rep;
    }
    s.q = trial.q;
    c = c_new;
  }
  // Fixed coordinates as given, bit for bit: the retraction renormalises every quaternion, even
  // under a zero increment. A body's rotation is restored when all three of its rotation
  // coordinates are fixed.
  static_for<SceneT::num_bodies>([&](auto bc) {
    constexpr int b = decltype(bc)::value, oq = SceneT::q_offset(b), ov = SceneT::v_offset(b);
    for (int i = 0; i < 3; ++i)
      if (!moves[static_cast<std::size_t>(ov + i)]) s.q[oq + i] = state.q[oq + i];
    if (!moves[static_cast<std::size_t>(ov + 3)] && !moves[static_cast<std::size_t>(ov + 4)] &&
        !moves[static_cast<std::size_t>(ov + 5)])
      s.q.template segment<4>(oq + 3) = state.q.template segment<4>(oq + 3);
  });
  // Velocities at the assembled pose (evaluated again: the line search may have left a trial in data).
  if ((rep.status = violation(s, c)) != Status::ok) return rep;
  rep.position_residual = c;
  if (!(c <= opt.tolerance || c <= opt.attainable)) {  // e.g. a fixed quaternion that is not of unit length
    rep.status = Status::not_converged;
    return rep;
  }
  solvers::assemble_augmented<SceneT>(data, nullptr, augmented);
  constraint_rate(data, s.v, rhs);
  if (!detail::assembly_correction<SceneT>(augmented, free, rhs, delta, rep.rank)) {
    rep.status = Status::singular_matrix;
    return rep;
  }
  s.v += delta;
  constraint_rate(data, s.v, rhs);
  rep.velocity_residual = nc > 0 ? rhs.cwiseAbs().maxCoeff() : 0.0;
  if (!(rep.velocity_residual <= opt.velocity_tolerance)) {
    rep.status = Status::not_converged;
    return rep;
  }
  // Positions as coordinates (quaternions compared as stored).
  rep.correction = (s.q - state.q).cwiseAbs().maxCoeff();
  state = s;
  return rep;
}

}  // namespace flexcond::system
