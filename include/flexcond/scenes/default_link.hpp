#pragma once
// The default flexible link of the examples (theory brief section 10: 1 m steel beam, 20 elements,
// ECB modes, clamped at node 0, node 1 at the tip), declared for run-time code: a program that
// only steps a scene names the model without compiling any FE, eigen-solver or set-up header.
// Defined in a set-up translation unit (support/link_models.cpp) as scenes::make_link<NM>({}).
#include "flexcond/body/flexible_body_model.hpp"

namespace flexcond::scenes {

template <int NM>
body::FlexibleBodyModel<NM, double> default_link();

}  // namespace flexcond::scenes
