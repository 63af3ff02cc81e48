#pragma once
// Set-up wing: FE model -> ECB (or CB, normal modes) reduction -> body model of a link.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <algorithm>

#include "flexcond/fem/assembly.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/scenes/link_spec.hpp"

namespace flexcond::scenes {

template <int NM>
body::FlexibleBodyModel<NM, double> make_link(const LinkSpec& spec) {
  const fem::FEModel fe = fem::assemble(
      fem::straight_beam(Vector3d::Zero(), Vector3d(spec.length, 0, 0), spec.elements), spec.material, spec.section,
      spec.beam);
  const std::vector<reduction::AttachmentSpec> nodes{{0}, {spec.elements}};
  if constexpr (NM == 0) {
    return reduction::make_body_model<0>(fe, reduction::ModalBasis{}, nodes);
  } else {
    reduction::ReductionSpec rs;
    rs.method = spec.method;
    rs.reference_node = 0;
    rs.boundary_nodes = {spec.elements};
    // CB/ECB deliver k + 6 modes: keep k >= NM - 6, and at least NM / 2 + 2 so the truncated
    // orthonormal basis is still accurate in its highest kept mode.
    const int k = spec.fixed_interface_modes >= 0 ? spec.fixed_interface_modes : std::max(NM / 2 + 2, NM - 6);
    rs.kept_modes = spec.method == reduction::Method::normal_modes ? NM : k;
    const reduction::ModalBasis basis = reduction::reduce(fe, rs);
    return reduction::make_body_model<NM>(fe, basis, nodes, {spec.damping_ratio});
  }
}

}  // namespace flexcond::scenes
