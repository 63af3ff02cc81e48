#pragma once
// The optional precompiled kernel library (CMake target flexcond::kernels), as Pinocchio's
// optional template instantiation library: the per-body, per-joint and per-body-shape kernels of
// the step for the common mode counts, joint row counts and attachment patterns, in both scalars,
// compiled once. A unit that links it (the target defines FLEXCOND_PRECOMPILED_KERNELS) declares
// them extern and neither instantiates nor optimises them; any other mode count, pattern, scalar
// or inertia level is instantiated where used, as without the library. Header-only use is
// unchanged: without the define, everything is instantiated in place. The library must be
// compiled with the same target flags as its users (-march), as every unit that shares Eigen
// types must.

/// X(NM, S) for every precompiled mode count, per scalar.
#define FLEXCOND_FOR_EACH_KERNEL_DOUBLE(X) FLEXCOND_FOR_EACH_KERNEL_DOUBLE_1(X) FLEXCOND_FOR_EACH_KERNEL_DOUBLE_2(X)
#define FLEXCOND_FOR_EACH_KERNEL_DOUBLE_1(X) X(0, double) X(1, double) X(2, double) X(4, double)
#define FLEXCOND_FOR_EACH_KERNEL_DOUBLE_2(X) X(8, double) X(16, double) X(32, double)
#define FLEXCOND_FOR_EACH_KERNEL_FLOAT(X) X(0, float) X(4, float) X(8, float) X(16, float)
/// The mode counts whose Gram-form condensation is precompiled: 32, where the automatic form takes
/// it (from solvers::gram_min_modes on), and 16, where a scene may ask for it (CondensationForm::gram).
#define FLEXCOND_FOR_EACH_GRAM_KERNEL_DOUBLE(X) X(16, double) X(32, double)
#define FLEXCOND_FOR_EACH_GRAM_KERNEL_FLOAT(X) X(16, float)
/// X(NM, S, R) for the row counts of the built-in joints (spherical 3, revolute and prismatic 5,
/// fixed 6): one joint side's residual and constraint-rate kernels.
#define FLEXCOND_FOR_EACH_JOINT_ROWS(X, NM, S) X(NM, S, 3) X(NM, S, 5) X(NM, S, 6)
/// X(NM, S, G, R...) for every precompiled attachment pattern (the row counts of the joints on a
/// body, in joint order): in double one or two built-in joints, as in chains and trees of them; in
/// float the revolute and spherical chains.
#define FLEXCOND_FOR_EACH_ATTACHMENT_DOUBLE(X, NM, S, G)                                                \
  X(NM, S, G, 3) X(NM, S, G, 5) X(NM, S, G, 6) X(NM, S, G, 3, 3) X(NM, S, G, 3, 5) X(NM, S, G, 5, 3)  \
  X(NM, S, G, 5, 5) X(NM, S, G, 5, 6) X(NM, S, G, 6, 5) X(NM, S, G, 6, 6) X(NM, S, G, 3, 6) X(NM, S, G, 6, 3)
#define FLEXCOND_FOR_EACH_ATTACHMENT_FLOAT(X, NM, S, G) X(NM, S, G, 3) X(NM, S, G, 5) X(NM, S, G, 3, 3) X(NM, S, G, 5, 5)

/// The library's units, one per scalar and layer: a unit defines FLEXCOND_INSTANTIATE_KERNELS
/// (1 double, 2 float) and FLEXCOND_KERNEL_LAYER to one of these, and instantiates that layer only
/// (the double condensation in two units: FLEXCOND_KERNEL_PART 1 and 2, the two mode-count lists).
#define FLEXCOND_KERNEL_LAYER_BODY 1          // body/body_dynamics.hpp
#define FLEXCOND_KERNEL_LAYER_JOINT 2         // joints/joint.hpp
#define FLEXCOND_KERNEL_LAYER_CONDENSATION 3  // solvers/body_condensation.hpp
#define FLEXCOND_KERNEL_LAYER_SCENE 4         // system/state.hpp, system/residual.hpp, effects/gravity.hpp

// FLEXCOND_KERNELS_DOUBLE(layer), FLEXCOND_KERNELS_FLOAT(layer): whether a header declares (extern,
// where the kernels are used) or defines (in the library's own unit of that layer and scalar) its
// kernels.
#if !defined(FLEXCOND_KERNEL_PART)
#define FLEXCOND_KERNEL_PART 0  // every part
#endif
#if defined(FLEXCOND_INSTANTIATE_KERNELS)
#if !defined(FLEXCOND_KERNEL_LAYER)
#error "flexcond: a kernel library unit defines FLEXCOND_KERNEL_LAYER with FLEXCOND_INSTANTIATE_KERNELS"
#endif
#define FLEXCOND_KERNEL_LINKAGE
#define FLEXCOND_KERNELS_DOUBLE(layer) (FLEXCOND_INSTANTIATE_KERNELS == 1 && FLEXCOND_KERNEL_LAYER == (layer))
#define FLEXCOND_KERNELS_FLOAT(layer) (FLEXCOND_INSTANTIATE_KERNELS == 2 && FLEXCOND_KERNEL_LAYER == (layer))
#elif defined(FLEXCOND_PRECOMPILED_KERNELS)
#define FLEXCOND_KERNEL_LINKAGE extern
#define FLEXCOND_KERNELS_DOUBLE(layer) 1
#define FLEXCOND_KERNELS_FLOAT(layer) 1
#else
#define FLEXCOND_KERNELS_DOUBLE(layer) 0
#define FLEXCOND_KERNELS_FLOAT(layer) 0
#endif
