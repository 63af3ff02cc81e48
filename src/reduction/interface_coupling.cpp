// Interface points as coordinates (declared in flexcond/reduction/interface_coupling.hpp).
#include "flexcond/reduction/interface_coupling.hpp"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace flexcond::reduction {

namespace {
[[noreturn]] void point_error(const fem::InterfacePoint& p, int index, const std::string& what) {
  throw std::invalid_argument("flexcond: interface point " + std::to_string(index) +
                              (p.name.empty() ? std::string() : " '" + p.name + "'") + ": " + what);
}

/// Rows of the rigid motion of a node at offset r from the point: u = u_p + th_p x r, th = th_p.
Eigen::Matrix<double, 6, 6> rigid_rows(const Vector3d& r) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
  A.block<3, 3>(0, 3) = -skew(r);
  return A;
}
}  // namespace

CoupledCoordinates couple(const fem::FEModel& fe, const std::vector<fem::InterfacePoint>& points) {
  using Eigen::MatrixXd;
  const int n = fe.num_dofs(), nn = fe.num_nodes();
  std::vector<int> owner(nn, -1);  // the point whose set holds a node
  CoupledCoordinates out;
  std::vector<char> eliminated(n, 0);
  // Each eliminated DOF: its row of T over (free FE DOFs, point DOFs), filled once q is numbered.
  struct DependentRow {
    int dof;
    std::vector<std::pair<int, double>> fe_terms;  // (FE DOF, coefficient), FE DOFs stay free
    int point;
    Eigen::Matrix<double, 1, 6> point_terms;
  };
  std::vector<DependentRow> dependent;

  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    const fem::InterfacePoint& p = points[pi];
    const int ip = static_cast<int>(pi);
    if (p.nodes.empty()) point_error(p, ip, "its node set is empty");
    for (int k : p.nodes) {
      if (k < 0 || k >= nn) point_error(p, ip, "node " + std::to_string(k) + " is not a node of the model");
      if (owner[k] == ip) point_error(p, ip, "node " + std::to_string(k) + " is listed twice");
      if (owner[k] >= 0)
        point_error(p, ip, "node " + std::to_string(k) + " is also in the set of point " + std::to_string(owner[k]));
      owner[k] = ip;
    }
    std::vector<double> w = p.weights;
    if (p.coupling == fem::Coupling::rigid && !w.empty()) point_error(p, ip, "a rigid coupling takes no weights");
    if (w.empty()) w.assign(p.nodes.size(), 1.0);
    if (w.size() != p.nodes.size())
      point_error(p, ip, std::to_string(w.size()) + " weights for " + std::to_string(p.nodes.size()) + " nodes");
    double wsum = 0.0;
    Vector3d centroid = Vector3d::Zero();
    for (std::size_t j = 0; j < w.size(); ++j) {
      if (!(w[j] > 0.0) || !std::isfinite(w[j])) point_error(p, ip, "weights must be finite and > 0");
      wsum += w[j];
      centroid += w[j] * fe.nodes[p.nodes[j]];
    }
    const Vector3d xp = p.position ? *p.position : Vector3d(centroid / wsum);
    if (!xp.allFinite()) point_error(p, ip, "its position is not finite");
    out.positions.push_back(xp);

    // The set's motion must fix all six DOFs of the point: A^T W A (A: the rigid rows of every
    // coupled DOF) positive definite, relative to the set's size.
    double extent = 0.0;
    for (int k : p.nodes) extent = std::max(extent, (fe.nodes[k] - xp).norm());
    const bool rotations_used = p.coupling == fem::Coupling::rigid;
    Matrix6d N = Matrix6d::Zero();
    for (std::size_t j = 0; j < p.nodes.size(); ++j) {
      const int k = p.nodes[j];
      const Eigen::Matrix<double, 6, 6> A = rigid_rows(fe.nodes[k] - xp);
      const int rows = rotations_used && fe.has_rotations(k) ? 6 : 3;
      N += w[j] * A.topRows(rows).transpose() * A.topRows(rows);
    }
    const double scale = std::max(1.0, extent * extent);
    Eigen::SelfAdjointEigenSolver<Matrix6d> Ns(N / wsum);
    if (!(Ns.eigenvalues().minCoeff() > 1e-10 * scale))
      point_error(p, ip, "its nodes do not fix the point's rotation (collinear or coincident translation-only nodes)");

    if (p.coupling == fem::Coupling::rigid) {
      // Every DOF of the set follows the point.
      for (int k : p.nodes) {
        const Eigen::Matrix<double, 6, 6> A = rigid_rows(fe.nodes[k] - xp);
        for (int d = 0; d < fe.dofs_at(k); ++d) {
          eliminated[fe.first_dof(k) + d] = 1;
          dependent.push_back({fe.first_dof(k) + d, {}, ip, A.row(d)});
        }
      }
    } else {
      // u_p = R u_set with R = (A^T W A)^-1 A^T W over the set's translations (Eq. of the
      // weighted least-squares rigid fit); solved for six of them.
      const int m = 3 * static_cast<int>(p.nodes.size());
      MatrixXd R(6, m);
      std::vector<int> dofs(m);
      for (std::size_t j = 0; j < p.nodes.size(); ++j) {
        const int k = p.nodes[j];
        const Eigen::Matrix<double, 6, 6> A = rigid_rows(fe.nodes[k] - xp);
        R.middleCols<3>(3 * static_cast<int>(j)) = w[j] * A.topRows<3>().transpose();
        for (int d = 0; d < 3; ++d) dofs[3 * j + d] = fe.first_dof(k) + d;
      }
      R = N.ldlt().solve(R);
      const Eigen::ColPivHouseholderQR<MatrixXd> qr(R);
      const Eigen::VectorXi perm = qr.colsPermutation().indices();
      Matrix6d RD;
      for (int c = 0; c < 6; ++c) RD.col(c) = R.col(perm[c]);
      const Matrix6d RDinv = RD.inverse();
      for (int c = 0; c < 6; ++c) {
        DependentRow row{dofs[perm[c]], {}, ip, RDinv.row(c)};
        for (int i = 6; i < m; ++i) {
          const double coeff = -(RDinv.row(c) * R.col(perm[i]))(0);
          if (coeff != 0.0) row.fe_terms.push_back({dofs[perm[i]], coeff});
        }
        eliminated[row.dof] = 1;
        dependent.push_back(std::move(row));
      }
    }
  }

  // q: the free FE DOFs ascending, then six per point.
  std::vector<int> q_of(n, -1);
  int nq = 0;
  for (int i = 0; i < n; ++i)
    if (!eliminated[i]) q_of[i] = nq++;
  for (std::size_t pi = 0; pi < points.size(); ++pi) {
    out.point_first.push_back(nq);
    nq += 6;
  }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(n) + 6 * dependent.size());
  for (int i = 0; i < n; ++i)
    if (q_of[i] >= 0) t.emplace_back(i, q_of[i], 1.0);
  for (const DependentRow& row : dependent) {
    for (int c = 0; c < 6; ++c)
      if (row.point_terms(c) != 0.0) t.emplace_back(row.dof, out.point_first[row.point] + c, row.point_terms(c));
    for (const auto& [dof, coeff] : row.fe_terms) t.emplace_back(row.dof, q_of[dof], coeff);
  }
  out.T.resize(n, nq);
  out.T.setFromTriplets(t.begin(), t.end());
  return out;
}

}  // namespace flexcond::reduction
