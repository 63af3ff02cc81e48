#pragma once
// Global assembly of a beam mesh into sparse mass and stiffness matrices (6 DOF per node,
// DOF 6*i + d for node i, d = u_x, u_y, u_z, th_x, th_y, th_z).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <Eigen/SparseCore>
#include <vector>

#include "flexcond/fem/beam_element.hpp"
#include "flexcond/fem/beam_mesh.hpp"

namespace flexcond::fem {

using SparseMatrix = Eigen::SparseMatrix<double>;

/// An FE model of one body in its body frame: the input of every reduction.
struct FEModel {
  SparseMatrix M, K;
  std::vector<Vector3d> nodes;  ///< undeformed node positions (body frame)
  int num_nodes() const noexcept { return static_cast<int>(nodes.size()); }
  int num_dofs() const noexcept { return 6 * num_nodes(); }
};

inline FEModel assemble(const BeamMesh& mesh, const Material& mat, const Section& sec,
                        const BeamOptions& opt = {}) {
  const int n = mesh.num_dofs();
  std::vector<Eigen::Triplet<double>> tk, tm;
  tk.reserve(mesh.elements.size() * 144);
  tm.reserve(mesh.elements.size() * 144);
  for (const BeamElementDef& e : mesh.elements) {
    if (e.node_a < 0 || e.node_b < 0 || e.node_a >= mesh.num_nodes() || e.node_b >= mesh.num_nodes())
      throw std::invalid_argument("flexcond: beam element refers to an unknown node");
    const LocalBeamMatrices g =
        global_beam_matrices(mat, sec, mesh.nodes[e.node_a], mesh.nodes[e.node_b], e.ref, opt);
    const int base[2] = {6 * e.node_a, 6 * e.node_b};
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 12; ++j) {
        const int gi = base[i / 6] + i % 6, gj = base[j / 6] + j % 6;
        if (g.K(i, j) != 0.0) tk.emplace_back(gi, gj, g.K(i, j));
        if (g.M(i, j) != 0.0) tm.emplace_back(gi, gj, g.M(i, j));
      }
  }
  FEModel model;
  model.K.resize(n, n);
  model.M.resize(n, n);
  model.K.setFromTriplets(tk.begin(), tk.end());
  model.M.setFromTriplets(tm.begin(), tm.end());
  model.nodes = mesh.nodes;
  return model;
}

}  // namespace flexcond::fem
