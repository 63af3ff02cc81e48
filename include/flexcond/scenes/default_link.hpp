#pragma once
// The default flexible link of the examples (theory brief section 10: 1 m steel beam, 20 elements,
// ECB modes, clamped at node 0, node 1 at the tip), declared for run-time code: a program that
// only steps a scene names the model without compiling any FE, eigen-solver or set-up header.
// Defined in flexcond::setup as scenes::make_link<NM>({}) for NM = 0, 1, 2, 4, 8, 16, 32 and 64.
#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/body/geometric_stiffness.hpp"

namespace flexcond::scenes {

template <int NM>
body::FlexibleBodyModel<NM, double> default_link();

/// The default link's modal geometric stiffness (scenes::make_link_geometric_stiffness<NM>({})),
/// for effects::GeometricStiffening in run-time code; defined for NM = 8 in flexcond::setup.
template <int NM>
body::ModalGeometricStiffness<NM, double> default_link_geometric_stiffness();

}  // namespace flexcond::scenes
