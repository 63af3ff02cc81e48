#pragma once
// Beam meshes: node coordinates and two-node elements with their section reference vectors.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <stdexcept>
#include <vector>

#include "flexcond/core/types.hpp"

namespace flexcond::fem {

struct BeamElementDef {
  int node_a, node_b;
  Vector3d ref;  ///< vector in the element's local x-y plane, fixes the section axes
};

struct BeamMesh {
  std::vector<Vector3d> nodes;
  std::vector<BeamElementDef> elements;
  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
  int num_dofs() const noexcept { return 6 * num_nodes(); }
};

/// n_elements equal elements on the straight line p0 -> p1; node 0 at p0, node n at p1.
inline BeamMesh straight_beam(const Vector3d& p0, const Vector3d& p1, int n_elements,
                              const Vector3d& ref = Vector3d::UnitY()) {
  if (n_elements < 1)
    throw std::invalid_argument("flexcond: straight_beam needs n_elements >= 1");
  if (!((p1 - p0).norm() > 0.0))
    throw std::invalid_argument("flexcond: straight_beam end points coincide (zero-length element)");
  BeamMesh mesh;
  for (int i = 0; i <= n_elements; ++i)
    mesh.nodes.push_back(p0 + (p1 - p0) * (static_cast<double>(i) / n_elements));
  for (int i = 0; i < n_elements; ++i) mesh.elements.push_back({i, i + 1, ref});
  return mesh;
}

}  // namespace flexcond::fem
