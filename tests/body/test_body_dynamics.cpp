// One FFR body against brute force over its FE DOFs: the mass matrix M = L^T M_FE L with
// L(a) = [Gamma_t A^T, Gamma_r(a), Phi], and the power identity v^T Q_v + 1/2 v^T M_dot v = 0
// that the quadratic velocity vector must satisfy at every state.
#include <doctest/doctest.h>

#include <random>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;

namespace {
struct Fixture {
  fem::FEModel fe = test::steel_link(20);
  reduction::ModalBasis basis;
  Fixture() {
    reduction::ReductionSpec spec;
    spec.boundary_nodes = {20};
    spec.kept_modes = 6;
    basis = reduction::reduce(fe, spec);
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

template <int NM>
struct RandomBody {
  Eigen::Matrix<double, 7 + NM, 1> q;
  Eigen::Matrix<double, 6 + NM, 1> v;
  explicit RandomBody(unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 7 + NM; ++i) q[i] = u(gen);
    q.template segment<4>(3).normalize();
    q.template tail<NM>() *= 0.05;
    for (int i = 0; i < 6 + NM; ++i) v[i] = u(gen);
  }
};

template <int NM>
Eigen::MatrixXd full_mass(const body::FlexibleBodyData<NM, double>& d) {
  Eigen::MatrixXd M(6 + NM, 6 + NM);
  M.topLeftCorner(6, 6) = d.M_yy;
  M.topRightCorner(6, NM) = d.M_ya;
  M.bottomLeftCorner(NM, 6) = d.M_ya.transpose();
  M.bottomRightCorner(NM, NM).setIdentity();
  return M;
}
}  // namespace

TEST_CASE_TEMPLATE("mass matrix equals L^T M_FE L over all FE DOFs", T, std::integral_constant<int, 0>,
                   std::integral_constant<int, 3>, std::integral_constant<int, 12>) {
  constexpr int NM = T::value;
  const Fixture& fx = fixture();
  const body::FlexibleBodyModel<NM, double> model = reduction::make_body_model<NM>(fx.fe, fx.basis, {{20}});
  const Eigen::MatrixXd Phi = fx.basis.Phi.leftCols(NM);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const RandomBody<NM> s(seed);
    body::FlexibleBodyData<NM, double> d;
    body::body_dynamics(model, d, s.q, s.v);
    const int n = fx.fe.num_dofs();
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, 6 + NM);
    const Eigen::VectorXd x = Phi * s.q.template tail<NM>();
    for (int k = 0; k < fx.fe.num_nodes(); ++k) {
      const Vector3d xk = fx.fe.nodes[k] + x.segment<3>(6 * k);
      L.block<3, 3>(6 * k, 0) = d.A.transpose();
      L.block<3, 3>(6 * k, 3) = -skew(xk);
      L.block<3, 3>(6 * k + 3, 3).setIdentity();
    }
    L.rightCols(NM) = Phi;
    const Eigen::MatrixXd M_bf = L.transpose() * (fx.fe.M * L);
    const Eigen::MatrixXd M = full_mass(d);
    // Same sums in a different order: round-off only.
    CHECK((M - M_bf).norm() <= 1e-12 * M_bf.norm());
  }
}

TEST_CASE_TEMPLATE("power identity v^T Q_v + 1/2 v^T M_dot v = 0 at random states", T,
                   std::integral_constant<int, 0>, std::integral_constant<int, 3>, std::integral_constant<int, 12>) {
  constexpr int NM = T::value;
  const Fixture& fx = fixture();
  body::FlexibleBodyModel<NM, double> model = reduction::make_body_model<NM>(fx.fe, fx.basis, {{20}});
  model.omega2.setZero();  // Q_v alone: no elastic force
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const RandomBody<NM> s(seed);
    body::FlexibleBodyData<NM, double> d, dp, dm;
    body::body_dynamics(model, d, s.q, s.v);
    // M_dot by central differences along the motion (r += h r_dot, p <- p exp(h omega / 2), a += h a_dot).
    const double h = 1e-6;
    auto moved = [&](double sign) {
      Eigen::Matrix<double, 7 + NM, 1> q = s.q;
      q.template head<3>() += sign * h * s.v.template head<3>();
      const Eigen::Quaterniond p(q[3], q[4], q[5], q[6]);
      const Vector3d w = s.v.template segment<3>(3);
      const Eigen::Quaterniond dq(Eigen::AngleAxisd(sign * h * w.norm(), w.normalized()));
      const Eigen::Quaterniond pn = p * dq;
      q.template segment<4>(3) << pn.w(), pn.x(), pn.y(), pn.z();
      q.template tail<NM>() += sign * h * s.v.template tail<NM>();
      return q;
    };
    body::body_dynamics(model, dp, moved(1.0), s.v);
    body::body_dynamics(model, dm, moved(-1.0), s.v);
    const Eigen::MatrixXd M_dot = (full_mass(dp) - full_mass(dm)) / (2 * h);
    Eigen::VectorXd Qv(6 + NM);
    Qv << d.f_y, d.f_a;
    const Eigen::VectorXd v = s.v;
    const double power = v.dot(Qv), half = 0.5 * v.dot(M_dot * v);
    // Central differences: O(h^2) truncation plus eps/h round-off on |M| ~ 1e1: ~1e-9 of the terms.
    CHECK(std::abs(power + half) <= 1e-7 * (std::abs(power) + std::abs(half) + 1.0));
  }
}

TEST_CASE("body model input errors: unknown node, frame not a rotation, more nodes than the model holds") {
  const Fixture& fx = fixture();
  using Spec = reduction::AttachmentSpec;
  CHECK_THROWS_WITH_AS(reduction::make_body_model<4>(fx.fe, fx.basis, {{21}}),
                       doctest::Contains("attachment node 21 is not an FE node"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduction::make_body_model<4>(fx.fe, fx.basis, {Spec{3, 2.0 * Matrix3d::Identity()}}),
                       doctest::Contains("not a rotation matrix"), std::invalid_argument);
  const std::vector<Spec> too_many(body::max_attachment_nodes + 1, Spec{0});
  CHECK_THROWS_WITH_AS(reduction::make_body_model<4>(fx.fe, fx.basis, too_many),
                       doctest::Contains("more than FLEXCOND_MAX_ATTACHMENT_NODES"), std::invalid_argument);
  // At the capacity the model holds every node, in order, in place (no heap: copying it cannot allocate).
  std::vector<Spec> full;
  for (int k = 0; k < body::max_attachment_nodes; ++k) full.push_back(Spec{k});
  const body::FlexibleBodyModel<4, double> model = reduction::make_body_model<4>(fx.fe, fx.basis, full);
  REQUIRE(model.num_nodes() == body::max_attachment_nodes);
  for (int k = 0; k < body::max_attachment_nodes; ++k) CHECK(model.nodes[k].s == fx.fe.nodes[k]);
}
