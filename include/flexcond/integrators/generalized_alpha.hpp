#pragma once
// Implicit generalized-alpha (Chung & Hulbert 1993) in the form of Arnold & Bruls (2007), on
// the Lie group R^3 x SO(3) x R^NM of each body (Bruls, Cardona & Arnold 2012), for the stiff
// modal coordinates. With x_dd the true and a the pseudo accelerations:
//   q_{n+1} = q_n (+) h [v_n + h (1/2 - beta) a_n + h beta a_{n+1}]      ((+): system::retract)
//   v_{n+1} = v_n + h (1 - gamma) a_n + h gamma a_{n+1}
//   (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) x_dd_{n+1} + alpha_f x_dd_n
// and x_dd_{n+1}, lambda_{n+1} solving the constrained equations of motion at (q_{n+1}, v_{n+1})
// with the constraint on acceleration level, Phi_q x_dd = gamma (index 1); the drift this leaves
// is removed by the projection after the step (or damped by Baumgarte). Undamped schemes are
// weakly unstable on index-3 equations, which is why c(q_{n+1}) = 0 is not imposed inside Newton.
// alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), gamma = 1/2 + alpha_f - alpha_m,
// beta = (gamma + 1/2)^2 / 4: second order, spectral radius rho_inf at h omega -> infinity and
// no numerical damping at all for rho_inf = 1.
//
// Newton on x_dd with dq/dx_dd = 1/beta' = h^2 beta (1 - alpha_f)/(1 - alpha_m), dv/dx_dd =
// gamma'/beta' = h gamma (1 - alpha_f)/(1 - alpha_m), and the iteration matrix
// M + K_e, K_e = K_aa/beta' + D_aa gamma'/beta' (the stiff part; the rigid-body terms are left
// out, they contract by ~h omega_rigid per iteration). Newton stops when the correction, or its
// estimated remainder theta/(1 - theta) |dx| with the measured rate theta, meets the tolerance. Written for the new iterate directly,
// each iteration is the ordinary constrained solve
//   [M + K_e, Phi_q^T; Phi_q, 0] [x_dd; lambda] = [f + K_e x_dd_k; gamma].
// Scaling the modal coordinates by s = (1 + k_e)^-1/2 makes the modal block the identity again,
// so the condensed solve (Eq. 1-2) runs unchanged.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "flexcond/integrators/common.hpp"

namespace flexcond::integrators {

template <class SceneT>
class GeneralizedAlpha {
 public:
  struct Options {
    double rho_inf = 0.8;  ///< spectral radius at infinite frequency, [0, 1]; 1: no numerical damping
    solvers::Solver solver = solvers::Solver::condensed_structured;
    /// Newton stops when every acceleration correction |dx_dd_i| <= atol + rtol |x_dd_i|.
    double newton_rtol = 1e-8, newton_atol = 1e-6;
    int max_iterations = 25;  ///< measured: 4 per step typical, up to 16 in the whip of the horizontal release
    bool project = true;  ///< position and velocity projection after the step
    system::ProjectionOptions projection{};
    system::Baumgarte baumgarte{};
  };

  explicit GeneralizedAlpha(const SceneT& scene, Options opt = {}) : opt_(opt) {
    if (!(opt.rho_inf >= 0.0 && opt.rho_inf <= 1.0))
      throw std::invalid_argument("flexcond: generalized-alpha rho_inf must lie in [0, 1]");
    if (!(opt.newton_rtol >= 0.0) || !(opt.newton_atol > 0.0) || opt.max_iterations < 1)
      throw std::invalid_argument("flexcond: generalized-alpha needs newton_atol > 0, newton_rtol >= 0, max_iterations >= 1");
    const double r = opt.rho_inf;
    alpha_m_ = (2.0 * r - 1.0) / (r + 1.0);
    alpha_f_ = r / (r + 1.0);
    gamma_ = 0.5 + alpha_f_ - alpha_m_;
    beta_ = 0.25 * (gamma_ + 0.5) * (gamma_ + 0.5);
    for (Eigen::VectorXd* x : {&q_new_, &q_last_}) x->setZero(SceneT::nq);
    for (Eigen::VectorXd* x : {&v_new_, &v_last_, &x_dd_, &acc_, &x_k_, &incr_, &v_base_, &stiff_, &damp_, &k_e_, &scale_})
      x->setZero(SceneT::nv);
    c_dot_.setZero(SceneT::nc);
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b) + 6;
      const auto& m = system::hana::at_c<b>(scene.bodies);
      stiff_.template segment<NM>(o) = m.omega2;
      damp_.template segment<NM>(o) = m.damping;
    });
  }

  const Options& options() const noexcept { return opt_; }
  double alpha_m() const noexcept { return alpha_m_; }
  double alpha_f() const noexcept { return alpha_f_; }
  double gamma() const noexcept { return gamma_; }
  double beta() const noexcept { return beta_; }

  /// Forget the accelerations carried between steps; the next step restarts from a solve at
  /// its state. Done automatically when the state passed in is not the one this object left.
  void reset() noexcept { started_ = false; }

  /// Advances state by h. `data` is scratch, as for RK4::step().
  StepReport step(const SceneT& scene, system::SceneData<SceneT>& data, system::State& state, double h) noexcept {
    StepReport rep;
    if (!(h > 0.0) || !std::isfinite(h)) {
      rep.status = Status::step_too_small;
      return rep;
    }
    if (!state.q.allFinite() || !state.v.allFinite()) {
      rep.status = Status::non_finite;
      return rep;
    }
    const bool same_state = started_ && state.t == t_last_ && state.q == q_last_ && state.v == v_last_;
    if (!same_state) {  // consistent start: x_dd_0 from the equations, a_0 = x_dd_0
      started_ = false;  // x_dd_, acc_ belong to no committed state until this step succeeds
      if ((rep.status = accelerations(scene, data, state.q, state.v, opt_.solver, opt_.baumgarte, c_dot_)) !=
          Status::ok)
        return rep;
      x_dd_ = data.v_dot;
      acc_ = x_dd_;
    }
    // a_{n+1} = c_a x_dd_{n+1} + (alpha_f x_dd_n - alpha_m a_n) / (1 - alpha_m)
    const double c_a = (1.0 - alpha_f_) / (1.0 - alpha_m_);
    const double dq_dx = h * h * beta_ * c_a, dv_dx = h * gamma_ * c_a;  // 1/beta', gamma'/beta'
    incr_ = h * state.v;
    incr_.noalias() += (h * h * (0.5 - beta_) - h * h * beta_ * alpha_m_ / (1.0 - alpha_m_)) * acc_;
    incr_.noalias() += (h * h * beta_ * alpha_f_ / (1.0 - alpha_m_)) * x_dd_;
    v_base_ = state.v;
    v_base_.noalias() += (h * (1.0 - gamma_) - h * gamma_ * alpha_m_ / (1.0 - alpha_m_)) * acc_;
    v_base_.noalias() += (h * gamma_ * alpha_f_ / (1.0 - alpha_m_)) * x_dd_;
    k_e_ = dq_dx * stiff_ + dv_dx * damp_;
    scale_ = (1.0 + k_e_.array()).rsqrt().matrix();

    x_k_ = x_dd_;  // predictor: constant acceleration
    bool converged = false;
    double previous = 0.0;
    for (int it = 1; it <= opt_.max_iterations && !converged; ++it) {
      rep.iterations = it;
      position_and_velocity(state, dq_dx, dv_dx);
      if ((rep.status = system::evaluate(scene, data, q_new_, v_new_)) != Status::ok) return rep;
      system::apply_baumgarte(data, v_new_, opt_.baumgarte, c_dot_);
      stiffen(data);
      if ((rep.status = solvers::solve(scene, data, opt_.solver)) != Status::ok) return rep;
      rep.correction = 0.0;
      for (Eigen::Index i = 0; i < x_k_.size(); ++i) {
        const double x = data.v_dot[i] * scale_[i];  // back from the scaled modal coordinates
        rep.correction = std::max(rep.correction, std::abs(x - x_k_[i]) / (opt_.newton_atol + opt_.newton_rtol * std::abs(x)));
        x_k_[i] = x;
      }
      const double theta = it > 1 ? rep.correction / previous : 1.0;
      converged = rep.correction <= 1.0 || (theta < 0.5 && theta / (1.0 - theta) * rep.correction <= 1.0);
      previous = rep.correction;
    }
    if (!converged) {
      rep.status = x_k_.allFinite() ? Status::not_converged : Status::non_finite;
      return rep;
    }
    position_and_velocity(state, dq_dx, dv_dx);
    if ((rep.status = finish_step(scene, data, q_new_, v_new_, opt_.project, opt_.solver, opt_.projection,
                                  rep.constraint_violation)) != Status::ok)
      return rep;
    // Commit: pseudo-acceleration recurrence, then the state.
    acc_ = (alpha_f_ * x_dd_ - alpha_m_ * acc_ + (1.0 - alpha_f_) * x_k_) / (1.0 - alpha_m_);
    x_dd_ = x_k_;
    state.q = q_new_;
    state.v = v_new_;
    state.t += h;
    q_last_ = state.q;
    v_last_ = state.v;
    t_last_ = state.t;
    started_ = true;
    return rep;
  }

  /// True accelerations x_dd at the end of the last step (valid after a successful step).
  const Eigen::VectorXd& accelerations_at_end() const noexcept { return x_dd_; }

 private:
  void position_and_velocity(const system::State& state, double dq_dx, double dv_dx) noexcept {
    q_new_ = state.q;
    v_new_ = incr_;  // v_new_ as scratch for the tangent increment
    v_new_.noalias() += dq_dx * x_k_;
    system::retract<SceneT>(q_new_, v_new_);
    v_new_ = v_base_;
    v_new_.noalias() += dv_dx * x_k_;
  }

  // Adds K_e x_dd_k to the modal forces and scales the modal coordinates so M_aa = I again.
  void stiffen(system::SceneData<SceneT>& data) const noexcept {
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b) + 6;
      if constexpr (NM > 0) {
        auto& d = system::hana::at_c<b>(data.bodies);
        const Eigen::Matrix<double, NM, 1> s = scale_.template segment<NM>(o);
        d.f_a.noalias() += k_e_.template segment<NM>(o).cwiseProduct(x_k_.template segment<NM>(o));
        d.f_a.array() *= s.array();
        d.M_ya.array().rowwise() *= s.transpose().array();
        d.Phi_a.array().rowwise() *= s.transpose().array();
      }
    });
  }

  Options opt_;
  double alpha_m_ = 0.0, alpha_f_ = 0.0, gamma_ = 0.0, beta_ = 0.0;
  bool started_ = false;
  double t_last_ = 0.0;
  Eigen::VectorXd q_new_, q_last_, v_new_, v_last_, x_dd_, acc_, x_k_, incr_, v_base_, stiff_, damp_, k_e_, scale_,
      c_dot_;
};

}  // namespace flexcond::integrators
