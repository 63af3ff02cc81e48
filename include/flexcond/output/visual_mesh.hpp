#pragma once
// The visual part of a body: its whole FE mesh and the mode shapes at every node, for output
// (a deformed mesh to look at), never read by the step. The set-up wing writes it
// (reduction/visual_export.hpp), output/visual_file.hpp loads it, output/vtk.hpp draws it.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "flexcond/core/types.hpp"

namespace flexcond::output {

/// VTK's numbers of the cell types a visual mesh holds (node order as VTK's).
enum class CellType : std::uint8_t {
  vertex = 1,
  line = 3,
  triangle = 5,
  quad = 9,
  tetra = 10,
  hexahedron = 12,
  wedge = 13,
  quadratic_edge = 21,
  quadratic_triangle = 22,
  quadratic_quad = 23,
  quadratic_tetra = 24,
  quadratic_hexahedron = 25,
};

/// Nodes of a cell type, or 0 for a number that is not one of CellType.
constexpr int cell_node_count(int type) noexcept {
  switch (type) {
    case 1: return 1;
    case 3: return 2;
    case 5: return 3;
    case 9: return 4;
    case 10: return 4;
    case 12: return 8;
    case 13: return 6;
    case 21: return 3;
    case 22: return 6;
    case 23: return 8;
    case 24: return 10;
    case 25: return 20;
    default: return 0;
  }
}

struct VisualMesh {
  std::vector<Vector3d> nodes;  ///< undeformed positions, body frame
  /// Translation of every node per mode: rows 3 k .. 3 k + 2 for node k, one column a mode.
  Eigen::MatrixXd modes;
  std::vector<std::uint8_t> cell_types;  ///< CellType values
  std::vector<int> cell_nodes;           ///< node indices of all cells, one after the other

  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
  int num_modes() const noexcept { return static_cast<int>(modes.cols()); }
  int num_cells() const noexcept { return static_cast<int>(cell_types.size()); }

  /// Empty when consistent; otherwise what is wrong.
  std::string check() const {
    if (modes.rows() != 3 * num_nodes()) return "the mode matrix has " + std::to_string(modes.rows()) + " rows for " +
                                                 std::to_string(num_nodes()) + " nodes (3 a node)";
    std::size_t k = 0;
    for (int c = 0; c < num_cells(); ++c) {
      const int n = cell_node_count(cell_types[c]);
      if (n == 0) return "cell " + std::to_string(c) + " has the unknown type " + std::to_string(cell_types[c]);
      if (k + static_cast<std::size_t>(n) > cell_nodes.size()) return "the cells list fewer nodes than their types need";
      for (int i = 0; i < n; ++i, ++k)
        if (cell_nodes[k] < 0 || cell_nodes[k] >= num_nodes())
          return "cell " + std::to_string(c) + " names node " + std::to_string(cell_nodes[k]) + ", not a node";
    }
    if (k != cell_nodes.size()) return "the cells list more nodes than their types need";
    for (const Vector3d& x : nodes)
      if (!x.allFinite()) return "a node position is not finite";
    if (!modes.allFinite()) return "a mode shape value is not finite";
    return {};
  }

  /// Position of node k in the body frame for the modal coordinates a: s_k + Phi_k a.
  Vector3d deformed(int k, const Eigen::Ref<const Eigen::VectorXd>& a) const {
    if (modes.cols() == 0) return nodes[static_cast<std::size_t>(k)];  // rigid: no rows of an empty matrix
    return nodes[static_cast<std::size_t>(k)] + modes.middleRows<3>(3 * k) * a;
  }
};

}  // namespace flexcond::output
