// The precompiled joint kernels in float (core/precompiled_kernels.hpp): the built-in kinds between the
// ground and a body and between two bodies of one mode count.
#define FLEXCOND_INSTANTIATE_KERNELS 2
#include "flexcond/joints/joint.hpp"
