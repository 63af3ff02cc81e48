#pragma once
// Global assembly of a beam mesh into sparse mass and stiffness matrices (6 DOF per node,
// DOF 6*i + d for node i, d = u_x, u_y, u_z, th_x, th_y, th_z).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include "flexcond/fem/beam_element.hpp"
#include "flexcond/fem/beam_mesh.hpp"
#include "flexcond/fem/fe_model.hpp"

namespace flexcond::fem {

/// K and M of `mesh` in its coordinates, 6 DOF per node.
FEModel assemble(const BeamMesh& mesh, const Material& mat, const Section& sec, const BeamOptions& opt = {});

}  // namespace flexcond::fem
