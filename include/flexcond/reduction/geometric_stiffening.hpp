#pragma once
// Set-up wing: modal geometric stiffness for the unit load cases of body::ModalGeometricStiffness
// (theory brief section 8). Each case is a static load on the body clamped at its reference node
// (the FFR reference conditions): the d'Alembert force -M_FE a_c of a unit rigid acceleration
// field a_c, or a unit force at an attachment node. Its static solution gives the element axial
// forces N_c, and K_c = Phi^T K_sigma(N_c) Phi.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/fem/geometric_stiffness.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"

namespace flexcond::reduction {

/// The body-frame acceleration field of load case c < 12 at every FE DOF (translations: a
/// point's acceleration, rotations: a node's angular acceleration), rigid with the frame.
Eigen::VectorXd unit_acceleration_field(const fem::FEModel& fe, int c);

/// K_c for the lowest nm modes of `basis`; `nodes` are the body's attachment nodes in the order
/// its joints index them. `mesh`, `mat`, `sec` must be the ones `fe` was assembled from.
body::ReducedGeometricStiffness reduced_geometric_stiffness(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                            const fem::Section& sec, const fem::FEModel& fe,
                                                            const ModalBasis& basis, int reference_node,
                                                            const std::vector<AttachmentSpec>& nodes, int nm);

/// The same as ModalGeometricStiffness<NM> for effects::GeometricStiffening.
template <int NM>
body::ModalGeometricStiffness<NM, double> modal_geometric_stiffness(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                                    const fem::Section& sec, const fem::FEModel& fe,
                                                                    const ModalBasis& basis, int reference_node,
                                                                    const std::vector<AttachmentSpec>& nodes) {
  return body::fixed_geometric_stiffness<NM>(reduced_geometric_stiffness(mesh, mat, sec, fe, basis, reference_node, nodes, NM));
}

}  // namespace flexcond::reduction
