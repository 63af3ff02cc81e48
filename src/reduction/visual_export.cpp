// The visual part of a reduced body (declared in flexcond/reduction/visual_export.hpp).
#include "flexcond/reduction/visual_export.hpp"

#include <cinttypes>
#include <cstdio>
#include <stdexcept>

#include "flexcond/output/visual_file.hpp"

namespace flexcond::reduction {

output::VisualMesh visual_mesh(const fem::FEModel& fe, const ModalBasis& basis, int nm,
                               std::vector<std::uint8_t> cell_types, std::vector<int> cell_nodes) {
  if (nm < 0 || (nm > 0 && (basis.num_modes() < nm || basis.Phi.rows() != fe.num_dofs())))
    throw std::invalid_argument("flexcond: visual_mesh: the basis has fewer than " + std::to_string(nm) +
                                " modes or another DOF count than the FE model");
  output::VisualMesh m;
  m.nodes = fe.nodes;
  m.modes = Eigen::MatrixXd::Zero(3 * fe.num_nodes(), nm);
  for (int k = 0; k < fe.num_nodes() && nm > 0; ++k) m.modes.middleRows<3>(3 * k) = basis.Phi.block(fe.first_dof(k), 0, 3, nm);
  if (cell_types.empty()) {
    for (int k = 0; k < fe.num_nodes(); ++k) {
      cell_types.push_back(static_cast<std::uint8_t>(output::CellType::vertex));
      cell_nodes.push_back(k);
    }
  }
  m.cell_types = std::move(cell_types);
  m.cell_nodes = std::move(cell_nodes);
  const std::string bad = m.check();
  if (!bad.empty()) throw std::invalid_argument("flexcond: visual_mesh: " + bad);
  return m;
}

output::VisualMesh visual_mesh(const fem::BeamMesh& mesh, const fem::FEModel& fe, const ModalBasis& basis, int nm) {
  std::vector<std::uint8_t> types;
  std::vector<int> nodes;
  for (const fem::BeamElementDef& e : mesh.elements) {
    types.push_back(static_cast<std::uint8_t>(output::CellType::line));
    nodes.push_back(e.node_a);
    nodes.push_back(e.node_b);
  }
  return visual_mesh(fe, basis, nm, std::move(types), std::move(nodes));
}

void save_visual_file(const std::string& path, const output::VisualMesh& m) {
  const std::string bad = m.check();
  if (!bad.empty()) throw std::invalid_argument("flexcond: save_visual_file: " + bad);
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::invalid_argument("flexcond: cannot write visual file '" + path + "'");
  std::fprintf(f, "flexcond-visual %d\nnodes %d\nmodes %d\ncells %d\ncell_nodes %zu\nchecksum %016" PRIx64 "\npositions\n",
               output::visual_format_version, m.num_nodes(), m.num_modes(), m.num_cells(), m.cell_nodes.size(),
               output::visual_checksum(m));
  for (const Vector3d& x : m.nodes) std::fprintf(f, "%a %a %a\n", x.x(), x.y(), x.z());
  std::fprintf(f, "modes\n");
  for (int r = 0; r < m.modes.rows(); ++r) {
    for (int j = 0; j < m.modes.cols(); ++j) std::fprintf(f, j ? " %a" : "%a", m.modes(r, j));
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "types\n");
  for (std::size_t c = 0; c < m.cell_types.size(); ++c) std::fprintf(f, "%d%s", m.cell_types[c], (c + 1) % 20 ? " " : "\n");
  std::fprintf(f, "\ncell_nodes\n");
  for (std::size_t c = 0; c < m.cell_nodes.size(); ++c) std::fprintf(f, "%d%s", m.cell_nodes[c], (c + 1) % 20 ? " " : "\n");
  std::fprintf(f, "\nend\n");
  if (std::fclose(f) != 0) throw std::invalid_argument("flexcond: writing visual file '" + path + "' failed");
}

}  // namespace flexcond::reduction
