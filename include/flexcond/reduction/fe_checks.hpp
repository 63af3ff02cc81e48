#pragma once
// Input validation of an FE model before reduction. Each failure throws std::invalid_argument
// naming the offending matrix or parameter; nothing is computed from a model that fails.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include "flexcond/fem/assembly.hpp"

#include <Eigen/Core>

namespace flexcond::reduction {

using fem::SparseMatrix;

/// Square, symmetric, finite M and K of the right size, M positive definite; throws
/// std::invalid_argument naming the matrix otherwise. (K's definiteness on the interior is
/// checked by the partition, where it is defined.)
void check_fe_model(const fem::FEModel& fe);

/// The six rigid motions of the nodes (columns u_x, u_y, u_z, th_x, th_y, th_z about the origin)
/// as FE DOF vectors; a translation-only node carries no rotation rows.
Eigen::MatrixXd rigid_motions(const fem::FEModel& fe);

/// K of a free body: the rigid motions store no energy (|K g| <= 1e-8 |K| |g| for each). Throws
/// std::invalid_argument otherwise (constrained matrices, or node coordinates or a DOF map that
/// do not match the matrices).
void check_free_body(const fem::FEModel& fe);

}  // namespace flexcond::reduction
