// The flexible link of the examples (declared in flexcond/scenes/link_spec.hpp, flexible_link.hpp
// and link_derived.hpp).
#include "flexcond/scenes/flexible_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "flexcond/reduction/geometric_stiffening.hpp"
#include "flexcond/reduction/section_loads.hpp"
#include "flexcond/scenes/link_derived.hpp"

namespace flexcond::scenes {

namespace detail {
fem::BeamMesh link_mesh(const LinkSpec& spec) {
  if (!(spec.length > 0.0) || !std::isfinite(spec.length))
    throw std::invalid_argument("flexcond: a link's length must be positive and finite, got " + std::to_string(spec.length));
  return fem::straight_beam(Vector3d::Zero(), Vector3d(spec.length, 0, 0), spec.elements);
}
fem::FEModel link_fe(const LinkSpec& spec) { return fem::assemble(link_mesh(spec), spec.material, spec.section, spec.beam); }
std::vector<reduction::AttachmentSpec> link_nodes(const LinkSpec& spec) {
  std::vector<reduction::AttachmentSpec> nodes = {{0}, {spec.elements}};
  for (double x : spec.sensors) {
    if (!(x >= 0.0 && x <= spec.length))
      throw std::invalid_argument("flexcond: a link's sensor at " + std::to_string(x) + " m is not on the link (0 .. " +
                                  std::to_string(spec.length) + " m)");
    nodes.push_back({static_cast<int>(std::lround(x / spec.length * spec.elements))});
  }
  return nodes;
}

reduction::ModalBasis link_basis(const LinkSpec& spec, const fem::FEModel& fe, int nm) {
  if (nm < 0) throw std::invalid_argument("flexcond: a link's mode count must be >= 0, got " + std::to_string(nm));
  if (nm == 0) return reduction::ModalBasis{};
  reduction::ReductionSpec rs;
  rs.method = spec.method;
  rs.reference_node = 0;
  rs.boundary_nodes = {spec.elements};
  // CB/ECB deliver k + 6 modes: keep k >= nm - 6, and at least nm / 2 + 2 so the truncated
  // orthonormal basis is still accurate in its highest kept mode, but no more than the link's
  // interior DOFs (6 per node between the clamped root and the tip).
  const int interior = 6 * (spec.elements - 1);
  const int most = interior + 6;  // CB/ECB: k + 6; normal modes: the interior and tip DOFs
  if (nm > most)
    throw std::invalid_argument("flexcond: a link of " + std::to_string(spec.elements) + " element(s) has at most " +
                                std::to_string(most) + " modes; " + std::to_string(nm) +
                                " asked (make_link<NM>: NM, or more elements)");
  const int k = spec.fixed_interface_modes >= 0 ? spec.fixed_interface_modes : std::min(std::max(nm / 2 + 2, nm - 6), interior);
  rs.kept_modes = spec.method == reduction::Method::normal_modes ? nm : k;
  return reduction::reduce(fe, rs);
}
}  // namespace detail

body::ReducedBody reduce_link(const LinkSpec& spec, int nm) {
  const fem::FEModel fe = detail::link_fe(spec);
  return reduction::reduced_body(fe, detail::link_basis(spec, fe, nm), detail::link_nodes(spec), nm,
                                 {spec.damping_ratio});
}

body::ReducedGeometricStiffness reduce_link_geometric_stiffness(const LinkSpec& spec, int nm) {
  const fem::FEModel fe = detail::link_fe(spec);
  return reduction::reduced_geometric_stiffness(detail::link_mesh(spec), spec.material, spec.section, fe,
                                                detail::link_basis(spec, fe, nm), 0, detail::link_nodes(spec), nm);
}

body::ReducedSectionLoads reduce_link_section_loads(const LinkSpec& spec, int nm) {
  const fem::FEModel fe = detail::link_fe(spec);
  return reduction::reduced_section_loads(detail::link_mesh(spec), spec.material, spec.section, spec.beam,
                                          detail::link_basis(spec, fe, nm), detail::link_nodes(spec), nm);
}

}  // namespace flexcond::scenes
