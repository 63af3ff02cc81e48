// The precompiled joint kernels in float (core/precompiled_kernels.hpp): the built-in kinds between the
// ground and a body and between two bodies of one mode count.
#define FLEXCOND_INSTANTIATE_KERNELS 2
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_JOINT
#include "flexcond/joints/joint.hpp"
