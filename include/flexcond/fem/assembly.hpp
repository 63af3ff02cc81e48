#pragma once
// Global assembly of a beam mesh into sparse mass and stiffness matrices (6 DOF per node,
// DOF 6*i + d for node i, d = u_x, u_y, u_z, th_x, th_y, th_z).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/SparseCore>
#include <vector>

#include "flexcond/fem/beam_element.hpp"
#include "flexcond/fem/beam_mesh.hpp"

namespace flexcond::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// An FE model of one body in its body frame: the input of every reduction.
struct FEModel {
  SparseMatrix M, K;
  std::vector<Vector3d> nodes;  ///< undeformed node positions (body frame)
  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
  int num_dofs() const noexcept { return 6 * num_nodes(); }
};

/// K and M of `mesh` in its coordinates, 6 DOF per node.
FEModel assemble(const BeamMesh& mesh, const Material& mat, const Section& sec, const BeamOptions& opt = {});

}  // namespace flexcond::fem
