#pragma once
// Beam theory choice for the element matrices (a light header: no Eigen algorithms).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif

namespace flexcond::fem {

enum class BeamTheory { euler_bernoulli, timoshenko };

struct BeamOptions {
  BeamTheory theory = BeamTheory::euler_bernoulli;
  /// Rotary inertia of the bending rotations (Rayleigh beam). The polar inertia of torsion is
  /// always present: without it the twist DOFs would carry no mass at all.
  bool rotary_inertia = true;
};

}  // namespace flexcond::fem
