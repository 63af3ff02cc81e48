#pragma once
// The default flexible link of the examples (1 m steel beam, 0.02 x 0.02 m, 20 elements, ECB
// modes, clamped at node 0, node 1 at the tip), for run-time code: a program that only steps a
// scene names the model without compiling any FE, eigen-solver or set-up header. Defined in
// flexcond::default_links (link it) for NM = 0, 1, 2, 4, 8, 16, 32 and 64: the bodies
// flexcond-reduce wrote at build time, compiled in as data, equal bit for bit to the set-up
// wing's scenes::make_link<NM>({}).
#include "flexcond/body/flexible_body_model.hpp"

namespace flexcond::scenes {

template <int NM>
body::FlexibleBodyModel<NM, double> default_link();

}  // namespace flexcond::scenes
