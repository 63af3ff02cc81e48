#pragma once
// Input validation of an FE model before reduction. Each failure throws std::invalid_argument
// naming the offending matrix or parameter; nothing is computed from a model that fails.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include "flexcond/fem/assembly.hpp"

namespace flexcond::reduction {

using fem::SparseMatrix;

/// Square, symmetric, finite M and K of the right size, M positive definite; throws
/// std::invalid_argument naming the matrix otherwise. (K's definiteness on the interior is
/// checked by the partition, where it is defined.)
void check_fe_model(const fem::FEModel& fe);

}  // namespace flexcond::reduction
