// Input checks of an FE model (declared in flexcond/reduction/fe_checks.hpp).
#include "flexcond/reduction/fe_checks.hpp"

#include <Eigen/SparseCholesky>
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexcond::reduction {

namespace detail {
void check_square_symmetric_finite(const SparseMatrix& A, int n, const char* name) {
  if (A.rows() != A.cols())
    throw std::invalid_argument(std::string("flexcond: ") + name + " is not square (" +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + ")");
  if (A.rows() != n)
    throw std::invalid_argument(std::string("flexcond: ") + name + " has " + std::to_string(A.rows()) +
                                " rows but the model has " + std::to_string(n) + " DOFs");
  double max_abs = 0.0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
      if (!std::isfinite(it.value()))
        throw std::invalid_argument(std::string("flexcond: ") + name + " contains NaN or Inf");
      max_abs = std::max(max_abs, std::abs(it.value()));
    }
  const SparseMatrix diff = A - SparseMatrix(A.transpose());
  const double asym = diff.nonZeros() ? diff.coeffs().abs().maxCoeff() : 0.0;
  if (asym > 1e-12 * max_abs)
    throw std::invalid_argument(std::string("flexcond: ") + name + " is not symmetric (max |A - A^T| = " +
                                std::to_string(asym) + ")");
}

/// Smallest LDL^T pivot relative to the largest diagonal entry; negative means indefinite.
double relative_min_pivot(const SparseMatrix& A, bool& ok) {
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(A);
  ok = ldlt.info() == Eigen::Success;
  if (!ok || A.rows() == 0) return 0.0;
  const double dmax = A.diagonal().cwiseAbs().maxCoeff();
  return ldlt.vectorD().minCoeff() / (dmax > 0.0 ? dmax : 1.0);
}
}  // namespace detail

void check_fe_model(const fem::FEModel& fe) {
  if (!fe.node_dof_start.empty()) {
    if (fe.node_dof_start.size() != fe.nodes.size() + 1 || fe.node_dof_start[0] != 0)
      throw std::invalid_argument("flexcond: FE model's node_dof_start must have one entry per node and one more, from 0");
    for (int k = 0; k < fe.num_nodes(); ++k)
      if (fe.dofs_at(k) != 3 && fe.dofs_at(k) != 6)
        throw std::invalid_argument("flexcond: FE node " + std::to_string(k) + " has " + std::to_string(fe.dofs_at(k)) +
                                    " DOFs; a node has 3 (solid) or 6 (beam, shell)");
  }
  const int n = fe.num_dofs();
  if (n == 0) throw std::invalid_argument("flexcond: FE model has no nodes");
  for (const Vector3d& p : fe.nodes)
    if (!p.allFinite()) throw std::invalid_argument("flexcond: FE node coordinates contain NaN or Inf");
  detail::check_square_symmetric_finite(fe.M, n, "mass matrix M");
  detail::check_square_symmetric_finite(fe.K, n, "stiffness matrix K");
  bool ok = false;
  const double pm = detail::relative_min_pivot(fe.M, ok);
  if (!ok || !(pm > 1e-14))
    throw std::invalid_argument("flexcond: mass matrix M is not positive definite");
}

Eigen::MatrixXd rigid_motions(const fem::FEModel& fe) {
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(fe.num_dofs(), 6);
  for (int k = 0; k < fe.num_nodes(); ++k) {
    const int i = fe.first_dof(k);
    G.block<3, 3>(i, 0).setIdentity();
    G.block<3, 3>(i, 3) = -skew(fe.nodes[k]);
    if (fe.has_rotations(k)) G.block<3, 3>(i + 3, 3).setIdentity();
  }
  return G;
}

void check_free_body(const fem::FEModel& fe) {
  static const char* names[6] = {"translation x", "translation y", "translation z",
                                 "rotation about x", "rotation about y", "rotation about z"};
  const Eigen::MatrixXd G = rigid_motions(fe);
  double kmax = 0.0;
  for (int k = 0; k < fe.K.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(fe.K, k); it; ++it) kmax = std::max(kmax, std::abs(it.value()));
  const Eigen::MatrixXd KG = fe.K * G;
  for (int c = 0; c < 6; ++c) {
    const double r = KG.col(c).cwiseAbs().maxCoeff(), g = G.col(c).cwiseAbs().maxCoeff();
    if (r > 1e-8 * kmax * g * std::sqrt(static_cast<double>(fe.num_dofs())))
      throw std::invalid_argument(std::string("flexcond: stiffness matrix K stores energy in the rigid ") + names[c] +
                                  " (|K g| / (|K| |g|) = " + std::to_string(r / (kmax * g)) +
                                  "): the matrices are not those of a free body, or the node coordinates "
                                  "or DOF map do not match them");
  }
}

}  // namespace flexcond::reduction
