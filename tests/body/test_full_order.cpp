// Full order: a body that keeps every mode of its FE model must reproduce the unreduced nodal
// FFR model. The nodal model here is built independently, by brute force over the FE DOFs:
// T = 1/2 w^T M_FE w with w = L_n v, L_n = [Gamma_t A^T, Gamma_r(x), S] in nodal coordinates x,
// its momenta differentiated numerically, dT/dx by central differences, M_n = L_n^T M_FE L_n.
#include <doctest/doctest.h>

#include <random>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;

namespace {
constexpr int kElements = 4, kFree = 6 * kElements;  // node 0 clamped to the frame

struct NodalModel {
  const fem::FEModel& fe;
  Eigen::MatrixXd M, K;  // dense FE matrices
  explicit NodalModel(const fem::FEModel& f) : fe(f), M(f.M), K(f.K) {}

  // L_n for rotation A and nodal displacements x (free DOFs, reference node fixed).
  Eigen::MatrixXd L(const Matrix3d& A, const Eigen::VectorXd& x) const {
    const int n = fe.num_dofs();
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, 6 + kFree);
    for (int k = 0; k < fe.num_nodes(); ++k) {
      const Vector3d xk = fe.nodes[k] + (k > 0 ? Vector3d(x.segment<3>(6 * (k - 1))) : Vector3d::Zero());
      out.block<3, 3>(6 * k, 0) = A.transpose();
      out.block<3, 3>(6 * k, 3) = -skew(xk);
      out.block<3, 3>(6 * k + 3, 3).setIdentity();
    }
    out.bottomRightCorner(kFree, kFree).setIdentity();
    return out;
  }
  // Generalized momenta [dT/d r_dot (global); dT/d omega'; dT/d x_dot].
  Eigen::VectorXd momenta(const Matrix3d& A, const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    const Eigen::MatrixXd Ln = L(A, x);
    return Ln.transpose() * (M * (Ln * v));
  }
  double kinetic(const Matrix3d& A, const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    const Eigen::MatrixXd Ln = L(A, x);
    const Eigen::VectorXd w = Ln * v;
    return 0.5 * w.dot(M * w);
  }
  // Accelerations of the free body (no applied loads, elastic force -K x).
  Eigen::VectorXd accelerations(const Matrix3d& A, const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    const double h = 1e-6;
    const Vector3d w = v.segment<3>(3);
    const Eigen::VectorXd xd = v.tail(kFree);
    // d/dt of the momenta along the motion at fixed v (the velocity-product part).
    const Matrix3d Ap = A * Eigen::AngleAxisd(h * w.norm(), w.normalized()).toRotationMatrix();
    const Matrix3d Am = A * Eigen::AngleAxisd(-h * w.norm(), w.normalized()).toRotationMatrix();
    const Eigen::VectorXd Pdot = (momenta(Ap, x + h * xd, v) - momenta(Am, x - h * xd, v)) / (2 * h);
    // Body-frame rotational momentum equation: p_w_dot + w x p_w + u x p_u = 0, where the global
    // translational momentum is A p_u (so u x p_u = (A^T r_dot) x (A^T P_R)).
    const Eigen::VectorXd P = momenta(A, x, v);
    const Vector3d u = A.transpose() * v.head<3>(), p_u = A.transpose() * P.head<3>();
    Eigen::VectorXd rhs = -Pdot;
    rhs.segment<3>(3) -= w.cross(Vector3d(P.segment<3>(3))) + u.cross(p_u);
    for (int i = 0; i < kFree; ++i) {  // + dT/dx_i
      Eigen::VectorXd e = Eigen::VectorXd::Zero(kFree);
      e[i] = h;
      rhs[6 + i] += (kinetic(A, x + e, v) - kinetic(A, x - e, v)) / (2 * h);
    }
    rhs.tail(kFree) -= K.bottomRightCorner(kFree, kFree) * x;
    const Eigen::MatrixXd Ln = L(A, x);
    const Eigen::MatrixXd Mn = Ln.transpose() * M * Ln;
    return Mn.ldlt().solve(rhs);
  }
};
}  // namespace

TEST_CASE("full order: every mode kept reproduces the unreduced nodal FFR model") {
  const fem::FEModel fe = test::steel_link(kElements);
  reduction::ReductionSpec spec;
  spec.method = reduction::Method::normal_modes;
  spec.kept_modes = kFree;
  spec.solver = reduction::EigenSolver::dense;
  const reduction::ModalBasis basis = reduction::reduce(fe, spec);
  const body::FlexibleBodyModel<kFree, double> model = reduction::make_body_model<kFree>(fe, basis, {});
  const Eigen::MatrixXd Phi = basis.Phi.bottomRows(kFree);  // free DOFs: x = Phi a
  const NodalModel nodal(fe);
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x(kFree), v(6 + kFree);
    for (int i = 0; i < kFree; ++i) x[i] = 1e-3 * U(gen);
    for (int i = 0; i < 6 + kFree; ++i) v[i] = U(gen);
    Eigen::Vector4d p(U(gen), U(gen), U(gen), U(gen));
    p.normalize();
    const Matrix3d A = Eigen::Quaterniond(p[0], p[1], p[2], p[3]).toRotationMatrix();

    Eigen::Matrix<double, 7 + kFree, 1> qm;
    Eigen::Matrix<double, 6 + kFree, 1> vm;
    qm << Vector3d(U(gen), U(gen), U(gen)), p, Phi.lu().solve(x);
    vm << v.head<6>(), Phi.lu().solve(v.tail(kFree));
    body::FlexibleBodyData<kFree, double> d;
    body::body_dynamics(model, d, qm, vm);
    Eigen::MatrixXd Mm(6 + kFree, 6 + kFree);
    Mm << d.M_yy, d.M_ya, d.M_ya.transpose(), Eigen::MatrixXd::Identity(kFree, kFree);
    Eigen::VectorXd f(6 + kFree);
    f << d.f_y, d.f_a;
    const Eigen::VectorXd acc_modal = Mm.ldlt().solve(f);
    Eigen::VectorXd acc_mapped(6 + kFree);
    acc_mapped << acc_modal.head<6>(), Phi * acc_modal.tail(kFree);
    const Eigen::VectorXd acc_nodal = nodal.accelerations(A, x, v);
    // Central differences with h = 1e-6 leave ~1e-9 relative error in the nodal model's
    // velocity terms; the elastic part dominates |acc| and is exact. 1e-6 relative is a wide margin
    // that still catches any wrong inertia coupling (those are O(1e-3) of |acc| here).
    INFO("trial " << trial);
    CHECK((acc_mapped - acc_nodal).norm() <= 1e-6 * acc_nodal.norm());
    CHECK((acc_mapped.head<6>() - acc_nodal.head<6>()).norm() <= 1e-6 * acc_nodal.head<6>().norm());
  }
}
