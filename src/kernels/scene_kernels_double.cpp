// The precompiled per-body scene kernels in double (core/precompiled_kernels.hpp): position rate and
// retraction, the residual and constraint-rate terms of a body and a joint side, and gravity.
#define FLEXCOND_INSTANTIATE_KERNELS 1
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_SCENE
#include "flexcond/effects/gravity.hpp"
#include "flexcond/system/residual.hpp"
#include "flexcond/system/state.hpp"
