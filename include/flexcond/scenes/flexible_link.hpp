#pragma once
// Set-up wing: the FE model of a link and its modal basis, the steps make_link<NM> (link_spec.hpp)
// goes through, for code that needs them on their own (tests, derived data). Compiled in
// flexcond::setup.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/fem/assembly.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/scenes/link_spec.hpp"

namespace flexcond::scenes::detail {

/// spec.elements equal elements along the body x axis, node 0 at the origin.
fem::BeamMesh link_mesh(const LinkSpec& spec);
fem::FEModel link_fe(const LinkSpec& spec);
/// Attachment node 0 at the root (the reference node), 1 at the tip, then one per sensor.
std::vector<reduction::AttachmentSpec> link_nodes(const LinkSpec& spec);
/// The modal basis make_link uses for nm modes (empty for nm = 0).
reduction::ModalBasis link_basis(const LinkSpec& spec, const fem::FEModel& fe, int nm);

template <int NM>
reduction::ModalBasis link_basis(const LinkSpec& spec, const fem::FEModel& fe) {
  return link_basis(spec, fe, NM);
}

}  // namespace flexcond::scenes::detail
