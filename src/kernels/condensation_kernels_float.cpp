// The precompiled condensation kernels in float (core/precompiled_kernels.hpp): one body's condensed
// blocks, right-hand side and modal recovery for the listed mode counts and attachment patterns.
#define FLEXCOND_INSTANTIATE_KERNELS 2
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_CONDENSATION
#include "flexcond/solvers/body_condensation.hpp"
