// Modal section loads (declared in flexcond/reduction/section_loads.hpp).
#include "flexcond/reduction/section_loads.hpp"

#include <stdexcept>
#include <string>

namespace flexcond::reduction {

body::ReducedSectionLoads reduced_section_loads(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                const fem::Section& sec, const fem::BeamOptions& opt,
                                                const ModalBasis& basis, const std::vector<AttachmentSpec>& nodes,
                                                int nm) {
  body::ReducedSectionLoads out;
  out.nm = nm;
  if (nm > 0 && (basis.num_modes() < nm || basis.Phi.rows() != mesh.num_dofs()))
    throw std::invalid_argument("flexcond: modal_section_loads: the basis has too few modes or the wrong DOF count");
  if (nodes.size() > static_cast<std::size_t>(body::max_attachment_nodes))
    throw std::invalid_argument("flexcond: modal_section_loads: more attachment nodes than FLEXCOND_MAX_ATTACHMENT_NODES");
  for (const AttachmentSpec& n : nodes) {
    if (n.interface_point >= 0)
      throw std::invalid_argument("flexcond: modal_section_loads: section loads are read at beam nodes, not at interface points");
    const fem::BeamElementDef* start = nullptr;
    const fem::BeamElementDef* end = nullptr;
    for (const fem::BeamElementDef& e : mesh.elements) {
      if (e.node_a == n.fe_node && !start) start = &e;
      if (e.node_b == n.fe_node && !end) end = &e;
    }
    const fem::BeamElementDef* e = start ? start : end;
    if (!e)
      throw std::invalid_argument("flexcond: modal_section_loads: node " + std::to_string(n.fe_node) +
                                  " belongs to no element");
    body::Matrix6Xd rows = body::Matrix6Xd::Zero(6, nm);
    if (nm > 0) {
      const Vector3d& p1 = mesh.nodes[e->node_a];
      const Vector3d& p2 = mesh.nodes[e->node_b];
      const Matrix3d R = fem::element_rotation(p1, p2, e->ref);
      fem::ElementMatrix T = fem::ElementMatrix::Zero();
      for (int b = 0; b < 4; ++b) T.block<3, 3>(3 * b, 3 * b) = R;
      Eigen::Matrix<double, 12, Eigen::Dynamic> u(12, nm);
      u.topRows<6>() = basis.Phi.block(6 * e->node_a, 0, 6, nm);
      u.bottomRows<6>() = basis.Phi.block(6 * e->node_b, 0, 6, nm);
      const Eigen::Matrix<double, 12, Eigen::Dynamic> f = fem::local_beam_matrices(mat, sec, (p2 - p1).norm(), opt).K * (T * u);
      rows = start ? body::Matrix6Xd(-f.topRows<6>()) : body::Matrix6Xd(f.bottomRows<6>());
    }
    out.at_node.push_back(rows);
  }
  return out;
}

}  // namespace flexcond::reduction
