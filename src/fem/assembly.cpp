// Global assembly of a beam mesh (declared in flexcond/fem/assembly.hpp).
#include "flexcond/fem/assembly.hpp"

#include <stdexcept>
#include <vector>

namespace flexcond::fem {

FEModel assemble(const BeamMesh& mesh, const Material& mat, const Section& sec,
                        const BeamOptions& opt) {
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
