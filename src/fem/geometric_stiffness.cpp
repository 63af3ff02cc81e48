// Geometric stiffness of the beam element (declared in flexcond/fem/geometric_stiffness.hpp).
#include "flexcond/fem/geometric_stiffness.hpp"

#include "flexcond/core/setup_error.hpp"

namespace flexcond::fem {

/// K_sigma of one element in its local frame for axial force N (tension positive).
ElementMatrix local_geometric_stiffness(double N, double L, const Section& sec) {
  ElementMatrix K = ElementMatrix::Zero();
  const double L2 = L * L, c = N / (30.0 * L);
  const double kg[4][4] = {{36, 3 * L, -36, 3 * L},
                           {3 * L, 4 * L2, -3 * L, -L2},
                           {-36, -3 * L, 36, -3 * L},
                           {3 * L, -L2, -3 * L, 4 * L2}};
  // Same DOF sets and rotation sign convention as detail::add_bending.
  const int xy[4] = {1, 5, 7, 11}, xz[4] = {2, 4, 8, 10};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double s = ((i % 2) != (j % 2)) ? -1.0 : 1.0;
      K(xy[i], xy[j]) += c * kg[i][j];
      K(xz[i], xz[j]) += s * c * kg[i][j];
    }
  const double kt = N * sec.polar() / (sec.A * L);
  K(3, 3) += kt;
  K(9, 9) += kt;
  K(3, 9) -= kt;
  K(9, 3) -= kt;
  return K;
}

/// Axial force of every element of `mesh` for the nodal displacements u (6 per node, body axes):
/// N_e = EA / L (u_b - u_a) . e_x, with e_x the element axis.
std::vector<double> element_axial_forces(const BeamMesh& mesh, const Material& mat, const Section& sec,
                                                const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (u.size() != mesh.num_dofs())
    setup_error("flexcond: element_axial_forces: displacement vector and mesh have different DOF counts");
  std::vector<double> N;
  N.reserve(mesh.elements.size());
  for (const BeamElementDef& e : mesh.elements) {
    const Vector3d d = mesh.nodes[e.node_b] - mesh.nodes[e.node_a];
    const double L = d.norm();
    N.push_back(mat.E * sec.A / L * (u.segment<3>(6 * e.node_b) - u.segment<3>(6 * e.node_a)).dot(d / L));
  }
  return N;
}

/// Global K_sigma of the mesh for the element axial forces N (one per element, tension positive).
SparseMatrix assemble_geometric_stiffness(const BeamMesh& mesh, const Section& sec,
                                                 const std::vector<double>& N) {
  if (N.size() != mesh.elements.size())
    setup_error("flexcond: assemble_geometric_stiffness needs one axial force per element");
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(mesh.elements.size() * 64);
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    const BeamElementDef& e = mesh.elements[i];
    const Vector3d& p1 = mesh.nodes[e.node_a];
    const Vector3d& p2 = mesh.nodes[e.node_b];
    const Matrix3d R = element_rotation(p1, p2, e.ref);
    ElementMatrix T = ElementMatrix::Zero();
    for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
    const ElementMatrix Kg = T.transpose() * local_geometric_stiffness(N[i], (p2 - p1).norm(), sec) * T;
    const int base[2] = {6 * e.node_a, 6 * e.node_b};
    for (int r = 0; r < 12; ++r)
      for (int c = 0; c < 12; ++c)
        if (Kg(r, c) != 0.0) t.emplace_back(base[r / 6] + r % 6, base[c / 6] + c % 6, 0.5 * (Kg(r, c) + Kg(c, r)));
  }
  SparseMatrix K(mesh.num_dofs(), mesh.num_dofs());
  K.setFromTriplets(t.begin(), t.end());
  return K;
}

}  // namespace flexcond::fem
