#pragma once
// Set-up wing: data derived from a link's FE model and modal basis beyond its body model, for the
// run-time effects and sensors that need it: the modal geometric stiffness of the unit load cases
// (effects::GeometricStiffening) and the modal section loads at the attachment nodes (strain and
// bending-moment sensors). Same FE model and basis as make_link<NM>(spec), so both match its modes.
// Computed in flexcond::setup; the templates only copy into fixed sizes.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include "flexcond/body/reduced_body.hpp"
#include "flexcond/scenes/link_spec.hpp"

namespace flexcond::scenes {

body::ReducedGeometricStiffness reduce_link_geometric_stiffness(const LinkSpec& spec, int nm);
body::ReducedSectionLoads reduce_link_section_loads(const LinkSpec& spec, int nm);

template <int NM>
body::ModalGeometricStiffness<NM, double> make_link_geometric_stiffness(const LinkSpec& spec) {
  return body::fixed_geometric_stiffness<NM>(reduce_link_geometric_stiffness(spec, NM));
}

template <int NM>
body::ModalSectionLoads<NM, double> make_link_section_loads(const LinkSpec& spec) {
  return body::fixed_section_loads<NM>(reduce_link_section_loads(spec, NM));
}

}  // namespace flexcond::scenes
