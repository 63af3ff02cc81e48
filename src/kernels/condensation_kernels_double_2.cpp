// The precompiled condensation kernels in double (core/precompiled_kernels.hpp), second part: one
// body's condensed blocks, right-hand side and modal recovery for the second mode-count list
// (FLEXCOND_FOR_EACH_KERNEL_DOUBLE_2) with every listed attachment pattern, and the Gram forms.
#define FLEXCOND_INSTANTIATE_KERNELS 1
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_CONDENSATION
#define FLEXCOND_KERNEL_PART 2
#include "flexcond/solvers/body_condensation.hpp"
