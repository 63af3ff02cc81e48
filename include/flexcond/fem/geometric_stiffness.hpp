#pragma once
// Geometric (initial-stress) stiffness of the beam element: the second variation of the axial
// force's work N * 1/2 (v'^2 + w'^2) over cubic Hermite lateral shape functions, plus the
// torsional term N (I_p / A) theta_x'^2 / 2 (a bar under tension resists twist through the
// fibres' tilt). Theory brief section 8. The Euler-Bernoulli form is used for both beam
// theories: the shear correction to K_sigma is of order Phi and below the modal truncation error.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/fem/assembly.hpp"

namespace flexcond::fem {

/// K_sigma of one element in its local frame for axial force N (tension positive).
ElementMatrix local_geometric_stiffness(double N, double L, const Section& sec);

/// Axial force of every element of `mesh` for the nodal displacements u (6 per node, body axes):
/// N_e = EA / L (u_b - u_a) . e_x, with e_x the element axis.
std::vector<double> element_axial_forces(const BeamMesh& mesh, const Material& mat, const Section& sec,
                                         const Eigen::Ref<const Eigen::VectorXd>& u);

/// Global K_sigma of the mesh for the element axial forces N (one per element, tension positive).
SparseMatrix assemble_geometric_stiffness(const BeamMesh& mesh, const Section& sec, const std::vector<double>& N);

}  // namespace flexcond::fem
