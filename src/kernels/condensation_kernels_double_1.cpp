// The precompiled condensation kernels in double (core/precompiled_kernels.hpp), first part: one
// body's condensed blocks, right-hand side and modal recovery for the first mode-count list
// (FLEXCOND_FOR_EACH_KERNEL_DOUBLE_1) and every listed attachment pattern.
#define FLEXCOND_INSTANTIATE_KERNELS 1
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_CONDENSATION
#define FLEXCOND_KERNEL_PART 1
#include "flexcond/solvers/body_condensation.hpp"
