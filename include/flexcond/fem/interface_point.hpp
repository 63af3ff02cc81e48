#pragma once
// Interface points: 6-DOF points of a body tied to a set of FE nodes. Joints, loads, sensors and
// Craig-Bampton boundaries attach to them where an FE model has no single node to attach to (a
// solid's end face).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <optional>
#include <string>
#include <vector>

#include "flexcond/core/types.hpp"

namespace flexcond::fem {

/// How the point is tied to its node set.
enum class Coupling {
  rigid,        ///< the set moves rigidly with the point (RBE2-like: stiffens the set)
  distributing  ///< the point moves as the weighted least-squares rigid fit of the set's
                ///< translations (RBE3-like: adds no stiffness)
};

struct InterfacePoint {
  std::string name;
  std::vector<int> nodes;             ///< FE node indices of the set
  Coupling coupling = Coupling::rigid;
  std::vector<double> weights;        ///< distributing: one per node, > 0 (empty: equal)
  std::optional<Vector3d> position;   ///< empty: the (weighted) centroid of the set
};

}  // namespace flexcond::fem
