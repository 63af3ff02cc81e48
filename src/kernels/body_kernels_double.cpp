// The precompiled body kernels in double (core/precompiled_kernels.hpp): body_dynamics and
// body_kinematics for the listed mode counts; the modal rate bounds of the stability limit.
#define FLEXCOND_INSTANTIATE_KERNELS 1
#define FLEXCOND_KERNEL_LAYER FLEXCOND_KERNEL_LAYER_BODY
#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/integrators/modal_rate_bounds.hpp"
