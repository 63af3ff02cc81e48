// How fast generalized-alpha's Newton iteration contracts, against the exact Jacobian of the step's
// residual: the ten-link pendulum (8 modes) released horizontally and stepped by generalized-alpha
// capped at two Newton iterations a step (accept_iteration_limit, no substeps; 1 ms) to time t,
// which runs to t = 4.356 s, a little past where the real-time scheme's projection stops; there, the residual of the next step as a function
// of (x_dd, lambda) is differentiated by central differences, the step's solution is found by Newton
// with that Jacobian, and the spectral radius of the iteration I + W^-1 J (W: the matrix the
// integrator factors, M + K_e with the joints) is printed, with W alone and with parts of W + J
// (what W leaves out) added: the multipliers' geometric terms, the velocity rows, the body-diagonal
// blocks, the joints' constraint rows; and the same with W factored at the solution instead of the
// predictor (the limit of refactoring every iterate). A radius below 1 contracts; 0 is exact Newton. With
// --vibrating, the same at times t of the 4-mode chain whose links vibrate (h omega = 0.64), stepped
// by the converged default. Set-up wing (FE link, eigen-solver); a measuring tool, not a benchmark.
//
//   newton_contraction [t = 4.356] ...              (several times: one line block each)
//   newton_contraction --vibrating [t = 0.005] ...
#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <string>
#include <memory>

#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed_structured.hpp"
#include "flexcond/stabilization/projection.hpp"

using namespace flexcond;

namespace {
constexpr int kBodies = 10;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

/// vibrating: the 4-mode chain released 30 deg below the horizontal with every link's modes 3-4
/// vibrating at +-0.3 (tests/system/test_redesign_guards.cpp, vibrating_start), stepped by the
/// converged default; otherwise the 8-mode horizontal release, stepped with two capped iterations.
template <class SceneT>
void probe(const SceneT& scene, double t_at, bool vibrating) {
  using GA = integrators::GeneralizedAlpha<SceneT>;
  constexpr int NM = SceneT::nm[0];
  constexpr int nv = SceneT::nv, nc = SceneT::nc, n = nv + nc, nb = 6 + NM;
  auto data = std::make_unique<system::SceneData<SceneT>>(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene, 1.0, vibrating ? -M_PI / 6 : 0.0);
  typename GA::Options capped;
  capped.accept_iteration_limit = true;
  capped.max_iterations = 2;
  capped.max_halvings = 0;
  if (vibrating) {
    for (int b = 0; b < SceneT::num_bodies; ++b)
      for (int j = 2; j < NM; ++j) s.v[SceneT::v_offset(b) + 6 + j] = (b + j) % 2 ? 0.3 : -0.3;
    solvers::CondensedStructured<SceneT> projector(scene);
    stabilization::ProjectionWorkspace<SceneT> ws;
    double violation = 0;
    stabilization::project(scene, *data, projector, ws, s.q, s.v, violation);
    capped = typename GA::Options{};
  }
  auto ga = std::make_unique<GA>(scene, capped);
  while (s.t < t_at - 1e-9)
    if (const Status st = ga->step(scene, *data, s, 1e-3).status; st != Status::ok && st != Status::iteration_limit) {
      std::printf("t = %.4f s: the run stopped before the probe\n", s.t);
      return;
    }
  const double h = 1e-3;
  const typename GA::Sensitivities sens = ga->sensitivities(h);
  const double dq_dx = sens.dq_dx, dv_dx = sens.dv_dx;
  const VecX x0 = ga->accelerations_at_end(), l0 = ga->multipliers_at_end();
  // The next step's residual at z = (x_dd, lambda), positions and velocities moving with x_dd as in
  // the step (sq, sv: 0 freezes them); with_lambda = false drops the multipliers' term.
  const auto residual = [&](const VecX& z, double sq, double sv, bool with_lambda) {
    VecX incr = h * s.v + 0.5 * h * h * x0 + sq * dq_dx * (z.head(nv) - x0);
    VecX q = s.q;
    system::retract<SceneT>(q, incr);
    const VecX v = s.v + h * x0 + sv * dv_dx * (z.head(nv) - x0);
    system::evaluate(scene, *data, q, v);
    VecX rv(nv), rc(nc);
    const VecX lambda = with_lambda ? VecX(z.tail(nc)) : VecX::Zero(nc);
    system::dynamic_residual(*data, z.head(nv), lambda, rv, rc);
    VecX r(n);
    r << rv, rc;
    return r;
  };
  const auto jacobian = [&](const VecX& z, double sq, double sv, bool with_lambda) {
    MatX J(n, n);
    for (int i = 0; i < n; ++i) {
      const double e = 1e-4 * std::max(1.0, std::abs(z[i]));
      VecX zp = z, zm = z;
      zp[i] += e;
      zm[i] -= e;
      J.col(i) = (residual(zp, sq, sv, with_lambda) - residual(zm, sq, sv, with_lambda)) / (2 * e);
    }
    return J;
  };
  VecX z(n);
  z << x0, l0;
  double first_correction = 0;
  for (int it = 0; it < 30; ++it) {
    const VecX d = jacobian(z, 1, 1, true).fullPivLu().solve(-residual(z, 1, 1, true));
    if (it == 0) first_correction = d.cwiseAbs().maxCoeff();
    z += d;
    if (d.cwiseAbs().maxCoeff() < 1e-10 * std::max(1.0, z.cwiseAbs().maxCoeff())) break;
  }
  const MatX J = jacobian(z, 1, 1, true);
  const VectorN<double, nv> shift = ga->modal_shift(h);
  // W as the step factors it, with the modal shift K_e, at the state of iterate zz: the inverse of
  // the solver's substitution, column by column.
  const auto factored = [&](const VecX& zz) {
    residual(zz, 1, 1, true);
    solvers::CondensedStructured<SceneT> solver(scene);
    solver.factor(scene, *data, &shift);
    MatX W_inv(n, n);
    for (int i = 0; i < n; ++i) {
      VecX e = VecX::Zero(n), dx(nv), dl(nc);
      e[i] = 1;
      solver.substitute(scene, e.head(nv), e.tail(nc), dx, dl);
      W_inv.col(i) << dx, dl;
    }
    return MatX(W_inv.inverse());
  };
  const auto radius = [&](const MatX& Wm) {
    const MatX G = MatX::Identity(n, n) + Wm.inverse() * J;
    return G.eigenvalues().cwiseAbs().maxCoeff();
  };
  // Parts of what a matrix W leaves out, E = -J - W: the velocity rows (all columns), their
  // body-diagonal blocks, the joints' rows (d(Phi_q x - gamma)/dx beyond Phi_q).
  struct Parts {
    MatX velocity_rows, body, constraint_rows;
  };
  const auto parts = [&](const MatX& W) {
    const MatX E = -J - W;
    Parts p{E, MatX::Zero(n, n), MatX::Zero(n, n)};
    p.velocity_rows.bottomRows(nc).setZero();
    for (int b = 0; b < kBodies; ++b) p.body.block(b * nb, b * nb, nb, nb) = E.block(b * nb, b * nb, nb, nb);
    p.constraint_rows.bottomRows(nc) = E.bottomRows(nc);
    return p;
  };
  VecX predictor(n);
  predictor << x0, l0;
  const MatX W = factored(predictor);
  const Parts E = parts(W);
  MatX E_lambda = MatX::Zero(n, n);  // the multipliers' geometric terms
  E_lambda.leftCols(nv) = -(J - jacobian(z, 1, 1, false)).leftCols(nv);
  int at = 0;
  const double x_max = z.head(nv).cwiseAbs().maxCoeff(&at);
  std::printf("t = %.4f s: max |x_dd| %.3g (body %d, coordinate %d), max |lambda| %.3g, first exact-Newton correction %.3g\n",
              s.t, x_max, at / nb, at % nb, z.tail(nc).cwiseAbs().maxCoeff(), first_correction);
  std::printf("  spectral radius: W %.4f | W + multipliers' terms %.4f | W + velocity rows %.4f | W + body-diagonal blocks %.4f"
              " | W + constraint rows %.4f\n",
              radius(W), radius(W + E_lambda), radius(W + E.velocity_rows), radius(W + E.body),
              radius(W + E.constraint_rows));
  // Factored at the solution instead (what refactoring converges to), and what that matrix omits.
  const MatX Ws = factored(z);
  const Parts Es = parts(Ws);
  std::printf("  factored at the solution: W* %.4f | W* + velocity rows %.4f | W* + body-diagonal blocks %.4f"
              " | W* + constraint rows %.4f | W* + body-diagonal blocks + constraint rows %.4f\n",
              radius(Ws), radius(Ws + Es.velocity_rows), radius(Ws + Es.body), radius(Ws + Es.constraint_rows),
              radius(Ws + Es.body + Es.constraint_rows));
}
/// The chain of NM-mode links, probed at the times given (argv[first...]) or at t_default.
template <int NM>
void probe_chain(int argc, char** argv, int first, bool vibrating, double t_default) {
  const auto link = std::make_unique<const body::FlexibleBodyModel<NM, double>>(scenes::make_link<NM>({}));
  const auto scene = std::make_unique<const scenes::PendulumChain<kBodies, NM>>(scenes::make_pendulum_chain<kBodies, NM>(*link));
  if (argc <= first) probe(*scene, t_default, vibrating);
  for (int i = first; i < argc; ++i) probe(*scene, std::atof(argv[i]), vibrating);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--vibrating")
    probe_chain<4>(argc, argv, 2, true, 0.005);
  else
    probe_chain<8>(argc, argv, 1, false, 4.356);
  return 0;
}
