#pragma once
// The optional precompiled kernel library (CMake target flexcond::kernels), as Pinocchio's
// optional template instantiation library: the per-body and per-joint kernels of the step for
// the common mode counts and both scalars, compiled once. A unit that links it (the target defines
// FLEXCOND_PRECOMPILED_KERNELS) declares them extern and neither instantiates nor optimises them;
// any other mode count, scalar or inertia level is instantiated where used, as without the
// library. Header-only use is unchanged: without the define, everything is instantiated in place.
// The library must be compiled with the same target flags as its users (-march), as every unit
// that shares Eigen types must.

/// X(NM, S) for every precompiled mode count, per scalar.
#define FLEXCOND_FOR_EACH_KERNEL_DOUBLE(X) \
  X(0, double) X(1, double) X(2, double) X(4, double) X(8, double) X(16, double) X(32, double)
#define FLEXCOND_FOR_EACH_KERNEL_FLOAT(X) X(0, float) X(4, float) X(8, float) X(16, float)

// `extern template` where the kernels are used; definitions in the library's own sources, one
// unit per scalar and layer (FLEXCOND_INSTANTIATE_KERNELS = 1: double, 2: float).
#if defined(FLEXCOND_INSTANTIATE_KERNELS)
#define FLEXCOND_KERNEL_LINKAGE
#define FLEXCOND_KERNELS_DOUBLE (FLEXCOND_INSTANTIATE_KERNELS == 1)
#define FLEXCOND_KERNELS_FLOAT (FLEXCOND_INSTANTIATE_KERNELS == 2)
#elif defined(FLEXCOND_PRECOMPILED_KERNELS)
#define FLEXCOND_KERNEL_LINKAGE extern
#define FLEXCOND_KERNELS_DOUBLE 1
#define FLEXCOND_KERNELS_FLOAT 1
#else
#define FLEXCOND_KERNELS_DOUBLE 0
#define FLEXCOND_KERNELS_FLOAT 0
#endif
