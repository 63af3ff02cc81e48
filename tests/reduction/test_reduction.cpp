// Normal modes, Craig-Bampton and Enhanced Craig-Bampton against the full FE model.
#include <doctest/doctest.h>

#include <iostream>
#include <random>

#include "support/reduction_metrics.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;
using namespace flexcond::reduction;

namespace {
ModalBasis reduce_link(const fem::FEModel& fe, Method method, int k, std::vector<int> boundary = {20}) {
  ReductionSpec spec;
  spec.method = method;
  spec.reference_node = 0;
  spec.boundary_nodes = std::move(boundary);
  spec.kept_modes = k;
  return reduce(fe, spec);
}
double orthonormality_error(const fem::FEModel& fe, const ModalBasis& mb) {
  return (mb.Phi.transpose() * (fe.M * mb.Phi) - Eigen::MatrixXd::Identity(mb.num_modes(), mb.num_modes())).norm();
}
}  // namespace

TEST_CASE("all interior modes kept: CB and ECB reproduce every full eigenvalue to 1e-9") {
  // Small model so k = n_s is cheap; with every residual mode kept the bases span the full
  // space, so only round-off of the reduced eigen-solve separates them from the full one.
  const fem::FEModel fe = test::steel_link(6, 1.0, fem::Section::rectangle(0.02, 0.03));
  const test::DenseModes full = test::dense_modes(fe, {0});
  const int ns = fe.num_dofs() - 12;
  for (Method m : {Method::craig_bampton, Method::enhanced_craig_bampton}) {
    const ModalBasis mb = reduce_link(fe, m, ns, {6});
    REQUIRE(mb.num_modes() == full.lambda.size());
    for (Eigen::Index i = 0; i < full.lambda.size(); ++i) {
      INFO("mode " << i << " of " << full.lambda.size());
      CHECK(std::abs(mb.omega2[i] / full.lambda[i] - 1.0) < 1e-9);
    }
    CHECK(orthonormality_error(fe, mb) < 1e-10);
  }
}

TEST_CASE("orthonormal output: Phi^T M Phi = I, Phi^T K Phi = diag(omega^2), ascending, omega = sqrt") {
  const fem::FEModel fe = test::steel_link();
  for (Method m : {Method::normal_modes, Method::craig_bampton, Method::enhanced_craig_bampton})
    for (int k : {2, 4, 8}) {
      const ModalBasis mb = reduce_link(fe, m, k);
      CHECK(orthonormality_error(fe, mb) < 1e-10);
      // Phi^T K Phi formed explicitly cancels K_ss Psi_c against K_sb (the reason the reduction
      // uses closed forms), so it only confirms diagonality to ~1e-7 of the largest omega^2.
      const Eigen::MatrixXd Kaa = mb.Phi.transpose() * (fe.K * mb.Phi);
      const Eigen::MatrixXd D = mb.omega2.asDiagonal();
      CHECK((Kaa - D).norm() < 1e-6 * mb.omega2.maxCoeff());
      for (int i = 1; i < mb.num_modes(); ++i) CHECK(mb.omega2[i] >= mb.omega2[i - 1]);
      CHECK((mb.omega().array().square() - mb.omega2.array()).abs().maxCoeff() < 1e-12 * mb.omega2.maxCoeff());
      CHECK(mb.frequencies_hz()[0] == doctest::Approx(mb.omega()[0] / (2 * 3.14159265358979323846)));
      // Reference node rows are exactly zero: the frame is clamped there.
      CHECK(mb.Phi.topRows(6).norm() == 0.0);
    }
}

TEST_CASE("normal modes: reported frequencies equal a dense eigen-solve of the full model") {
  const fem::FEModel fe = test::steel_link();
  const test::DenseModes full = test::dense_modes(fe, {0});
  const ModalBasis mb = reduce_link(fe, Method::normal_modes, 10);
  for (int i = 0; i < 10; ++i) CHECK(mb.omega()[i] == doctest::Approx(std::sqrt(full.lambda[i])).epsilon(1e-10));
}

TEST_CASE("Craig-Bampton is statically exact at the interface; ECB's error falls with k") {
  const fem::FEModel fe = test::steel_link();
  for (int k : {0, 2, 4, 8}) {
    const ModalBasis cb = reduce_link(fe, Method::craig_bampton, k);
    // Static modes span K^-1 of any interface load: only round-off of K^-1 (cond ~ 1e10).
    CHECK(test::interface_compliance_error(fe, cb, 0, 20) < 1e-8);
    CHECK(std::abs(test::tip_compliance_error(fe, cb, 0, 20, 1)) < 1e-10);
  }
  // ECB is not statically exact: O'Callahan's estimate adds lambda_est F_rs M~ to every static
  // shape. Whole 6x6 tip compliance (axial and torsion included, whose residual modes are all
  // condensed) and the bending tip-force compliance alone must both fall as k grows.
  double prev = 1.0, prev_bend = 1.0;
  for (int k : {2, 4, 8, 16}) {
    const ModalBasis ecb = reduce_link(fe, Method::enhanced_craig_bampton, k);
    const double e = test::interface_compliance_error(fe, ecb, 0, 20);
    const double eb = std::abs(test::tip_compliance_error(fe, ecb, 0, 20, 1));
    MESSAGE("ECB interface compliance error, k = " << k << ": 6x6 " << e << ", bending tip force " << eb);
    CHECK(e < prev);
    CHECK(eb < prev_bend);
    prev = e;
    prev_bend = eb;
  }
  CHECK(prev_bend < 1e-4);
}

TEST_CASE("ECB beats CB: first 8 eigenvalues at k >= 8, first 3 by 100x at k = 4") {
  const fem::FEModel fe = test::steel_link();
  const test::DenseModes full = test::dense_modes(fe, {0});
  for (int k : {8, 16}) {
    const Eigen::VectorXd cb = test::eigenvalue_errors(reduce_link(fe, Method::craig_bampton, k), full, 8);
    const Eigen::VectorXd ecb = test::eigenvalue_errors(reduce_link(fe, Method::enhanced_craig_bampton, k), full, 8);
    for (int i = 0; i < 8; ++i) {
      // Both are upper bounds (Rayleigh-Ritz), so errors are >= 0 up to the round-off of the
      // reference solve (cond(K) ~ 1e5 at 20 elements; seen: -2.4e-11).
      CHECK(cb[i] > -1e-10);
      CHECK(ecb[i] > -1e-10);
      CHECK(std::abs(ecb[i]) <= std::abs(cb[i]) + 1e-10);
    }
  }
  const Eigen::VectorXd cb = test::eigenvalue_errors(reduce_link(fe, Method::craig_bampton, 4), full, 3);
  const Eigen::VectorXd ecb = test::eigenvalue_errors(reduce_link(fe, Method::enhanced_craig_bampton, 4), full, 3);
  for (int i = 0; i < 3; ++i) {
    MESSAGE("k = 4, mode " << i + 1 << ": CB " << cb[i] << "  ECB " << ecb[i] << "  ratio " << cb[i] / ecb[i]);
    CHECK(std::abs(ecb[i]) * 100.0 <= std::abs(cb[i]));
  }
}

TEST_CASE("repeated eigenvalues: square section keeps both modes of every bending pair") {
  // A peer dedups equal eigenvalues and returns one mode per pair; here k asked = k delivered,
  // each pair spans both bending planes, and the result is bitwise reproducible.
  const fem::FEModel fe = test::steel_link();  // 0.02 x 0.02: I_y = I_z
  for (Method m : {Method::normal_modes, Method::craig_bampton, Method::enhanced_craig_bampton}) {
    for (int k : {4, 6, 8}) {
      const ModalBasis mb = reduce_link(fe, m, k);
      const int expected = m == Method::normal_modes ? k : k + 6;
      REQUIRE(mb.num_modes() == expected);
      // The two lowest modes are the first bending pair.
      CHECK(std::abs(mb.omega2[1] / mb.omega2[0] - 1.0) < 1e-8);
      Eigen::Matrix2d plane;  // rows: (u_y, u_z) at the tip; columns: the pair
      plane << mb.Phi(6 * 20 + 1, 0), mb.Phi(6 * 20 + 1, 1), mb.Phi(6 * 20 + 2, 0), mb.Phi(6 * 20 + 2, 1);
      const Eigen::JacobiSVD<Eigen::Matrix2d> svd(plane);
      CHECK(svd.singularValues()[1] > 0.1 * svd.singularValues()[0]);
      // Canonical form: each pair member is a pure one-plane mode.
      CHECK(std::min(std::abs(plane(0, 0)), std::abs(plane(1, 0))) < 1e-9 * plane.norm());
      const ModalBasis again = reduce_link(fe, m, k);
      CHECK((again.Phi - mb.Phi).cwiseAbs().maxCoeff() == 0.0);
      CHECK((again.omega2 - mb.omega2).cwiseAbs().maxCoeff() == 0.0);
    }
  }
}

TEST_CASE("near-dependent basis vectors are reported and removed (or rejected), not returned as garbage") {
  // A reduced basis whose third vector repeats the first up to 1e-9: M_bar is singular to
  // ~1e-18 relative, far below the 1e-10 dependence tolerance.
  std::mt19937 gen(3);
  std::normal_distribution<double> n01;
  const int n = 12;
  Eigen::MatrixXd B(n, n), T(n, 4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B(i, j) = n01(gen);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 4; ++j) T(i, j) = n01(gen);
  for (int i = 0; i < n; ++i) T(i, 2) = T(i, 0) + 1e-9 * n01(gen);
  const Eigen::MatrixXd M = B * B.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd K = 1e4 * (B.transpose() * B + Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd M_bar = T.transpose() * M * T, K_bar = T.transpose() * K * T;
  const OrthonormalBasis ob = orthonormalize(M_bar, K_bar);
  CHECK(ob.report.removed == 1);
  CHECK(ob.report.mass_condition > 1e12);
  REQUIRE(ob.X.cols() == 3);
  CHECK((ob.X.transpose() * M_bar * ob.X - Eigen::Matrix3d::Identity()).norm() < 1e-10);
  CHECK(ob.X.row(2).norm() == 0.0);  // the later duplicate column is the one dropped
  OrthonormalizationOptions reject;
  reject.policy = DependencePolicy::reject;
  CHECK_THROWS_WITH_AS(orthonormalize(M_bar, K_bar, reject), doctest::Contains("near-dependent"), std::invalid_argument);
  // A well-conditioned basis loses nothing.
  CHECK(orthonormalize(T.leftCols(2).transpose() * M * T.leftCols(2), T.leftCols(2).transpose() * K * T.leftCols(2))
            .report.removed == 0);
}
