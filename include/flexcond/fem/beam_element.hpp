#pragma once
// Two-node 3D beam element, 12 DOF [u_x u_y u_z th_x th_y th_z] per node: axial, torsion and
// bending in both principal planes. Euler-Bernoulli, or Timoshenko with the shear parameter
// Phi = 12 E I / (kappa G A L^2) (Przemieniecki's shear-deformable stiffness and consistent mass).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/Core>

#include "flexcond/core/types.hpp"
#include "flexcond/fem/beam_options.hpp"
#include "flexcond/fem/material.hpp"

namespace flexcond::fem {

using ElementMatrix = Eigen::Matrix<double, 12, 12>;

/// The 12 x 12 element matrices.
struct LocalBeamMatrices {
  ElementMatrix K = ElementMatrix::Zero();
  ElementMatrix M = ElementMatrix::Zero();
};

/// Element stiffness and consistent mass in the element's local frame (x along the axis).
LocalBeamMatrices local_beam_matrices(const Material& mat, const Section& sec, double L, const BeamOptions& opt = {});

/// Rotation whose rows are the element axes (x along p1->p2, y in the plane of x and `ref`,
/// z = x cross y) expressed in global coordinates: v_local = R * v_global.
Matrix3d element_rotation(const Vector3d& p1, const Vector3d& p2, const Vector3d& ref);

/// Element matrices in global axes: K = T^T K_local T with T = blockdiag(R, R, R, R).
LocalBeamMatrices global_beam_matrices(const Material& mat, const Section& sec, const Vector3d& p1, const Vector3d& p2,
                                       const Vector3d& ref, const BeamOptions& opt = {});

}  // namespace flexcond::fem
