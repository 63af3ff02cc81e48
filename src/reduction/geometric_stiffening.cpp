// Modal geometric stiffness of the unit load cases (declared in
// flexcond/reduction/geometric_stiffening.hpp).
#include "flexcond/reduction/geometric_stiffening.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "flexcond/core/setup_error.hpp"
#include "flexcond/reduction/dof_partition.hpp"

namespace flexcond::reduction {

/// The body-frame acceleration field of load case c < 12 at every FE DOF (translations: a
/// point's acceleration, rotations: a node's angular acceleration), rigid with the frame.
Eigen::VectorXd unit_acceleration_field(const fem::FEModel& fe, int c) {
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(fe.num_dofs());
  static constexpr int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {1, 2}, {2, 0}};
  for (int k = 0; k < fe.num_nodes(); ++k) {
    const Vector3d& x = fe.nodes[k];
    if (c < 6) {
      // w x (w x x) = (w w^T - w^T w I) x: the coefficient of w_i w_j in it.
      const int i = pair[c][0], j = pair[c][1];
      Matrix3d C = Matrix3d::Zero();
      if (i == j) {
        C(i, i) = 1.0;
        C -= Matrix3d::Identity();
      } else {
        C(i, j) = C(j, i) = 1.0;
      }
      acc.segment<3>(6 * k) = C * x;
    } else if (c < 9) {
      const Vector3d e = Vector3d::Unit(c - 6);
      acc.segment<3>(6 * k) = e.cross(x);
      acc.segment<3>(6 * k + 3) = e;
    } else {
      acc.segment<3>(6 * k) = Vector3d::Unit(c - 9);
    }
  }
  return acc;
}

body::ReducedGeometricStiffness reduced_geometric_stiffness(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                            const fem::Section& sec, const fem::FEModel& fe,
                                                            const ModalBasis& basis, int reference_node,
                                                            const std::vector<AttachmentSpec>& nodes, int nm) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  body::ReducedGeometricStiffness out;
  out.nm = nm;
  if (nm <= 0) return out;
  if (mesh.num_dofs() != fe.num_dofs() || !fe.node_dof_start.empty())
    setup_error("flexcond: modal_geometric_stiffness: mesh and FE model differ (a beam mesh's model is needed)");
  for (const AttachmentSpec& a : nodes)
    if (a.interface_point >= 0 || a.fe_node < 0 || a.fe_node >= fe.num_nodes())
      setup_error("flexcond: modal_geometric_stiffness: every attachment must be a node of the beam mesh");
  if (basis.num_modes() < nm || basis.Phi.rows() != fe.num_dofs())
    setup_error("flexcond: modal_geometric_stiffness: the basis has too few modes or the wrong DOF count");
  if (nodes.size() > static_cast<std::size_t>(body::max_attachment_nodes))
    setup_error("flexcond: modal_geometric_stiffness: more attachment nodes than FLEXCOND_MAX_ATTACHMENT_NODES");
  const MatrixXd Phi = basis.Phi.leftCols(nm);
  const DofPartition part = make_partition(fe.num_nodes(), reference_node, {});
  const PartitionedMatrix Kp = partition_matrix(fe.K, part);
  const Eigen::SimplicialLDLT<SparseMatrix> K_ss(Kp.ss);
  if (K_ss.info() != Eigen::Success)
    setup_error("flexcond: modal_geometric_stiffness: the stiffness with the reference node clamped is singular");

  const auto add_case = [&](int load, const VectorXd& f) {
    VectorXd f_s(part.s.size());
    for (std::size_t i = 0; i < part.s.size(); ++i) f_s[static_cast<Eigen::Index>(i)] = f[part.s[i]];
    const VectorXd u_s = K_ss.solve(f_s);
    VectorXd u = VectorXd::Zero(fe.num_dofs());
    for (std::size_t i = 0; i < part.s.size(); ++i) u[part.s[i]] = u_s[static_cast<Eigen::Index>(i)];
    const std::vector<double> N = fem::element_axial_forces(mesh, mat, sec, u);
    // A load that stresses no element axially (to round-off of the total load) is dropped.
    double n_max = 0.0;
    for (double n : N) n_max = std::max(n_max, std::abs(n));
    if (!(n_max > 1e-10 * f.lpNorm<1>())) return;
    const SparseMatrix Ks = fem::assemble_geometric_stiffness(mesh, sec, N);
    const MatrixXd Kc = Phi.transpose() * (Ks * Phi);
    out.cases.push_back({load, 0.5 * (Kc + Kc.transpose())});
  };
  for (int c = 0; c < 12; ++c) add_case(c, -(fe.M * unit_acceleration_field(fe, c)));
  for (std::size_t k = 0; k < nodes.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      VectorXd f = VectorXd::Zero(fe.num_dofs());
      f.segment<3>(6 * nodes[k].fe_node) = Vector3d::Unit(i);
      add_case(12 + 3 * static_cast<int>(k) + i, f);
    }
  return out;
}

}  // namespace flexcond::reduction
