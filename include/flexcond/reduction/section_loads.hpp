#pragma once
// Set-up wing: modal section loads at the attachment nodes (body::ModalSectionLoads), from the
// element end forces of each mode, f = K_e T u_e in the element's local axes.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/fem/assembly.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"

namespace flexcond::reduction {

/// Section loads for the lowest nm modes of `basis` at `nodes`; `mesh`, `mat`, `sec`, `opt` must be
/// those the basis was computed from. At a node the load is taken from an element that starts
/// there (the cut on its -x face), or else one that ends there (its +x face).
body::ReducedSectionLoads reduced_section_loads(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                const fem::Section& sec, const fem::BeamOptions& opt,
                                                const ModalBasis& basis, const std::vector<AttachmentSpec>& nodes,
                                                int nm);

/// The same as ModalSectionLoads<NM> for the step's sensors.
template <int NM>
body::ModalSectionLoads<NM, double> modal_section_loads(const fem::BeamMesh& mesh, const fem::Material& mat,
                                                        const fem::Section& sec, const fem::BeamOptions& opt,
                                                        const ModalBasis& basis,
                                                        const std::vector<AttachmentSpec>& nodes) {
  return body::fixed_section_loads<NM>(reduced_section_loads(mesh, mat, sec, opt, basis, nodes, NM));
}

}  // namespace flexcond::reduction
