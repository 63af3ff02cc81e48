#pragma once
// What a flexible link is made of, and the declaration of the set-up function that turns it
// into a body model. Light on purpose: run-time code can name a link without compiling any FE
// or eigen-solver code; the definition is in flexible_link.hpp (set-up wing), compiled once
// in a translation unit that instantiates make_link<NM> for the mode counts in use.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/fem/beam_options.hpp"
#include "flexcond/fem/material.hpp"
#include "flexcond/reduction/method.hpp"

namespace flexcond::scenes {

/// A straight link along its body x axis, frame clamped at the root node (attachment node 0),
/// the tip node (attachment node 1) as the CB/ECB boundary. Defaults: theory brief section 10.
struct LinkSpec {
  double length = 1.0;
  int elements = 20;
  fem::Material material = fem::Material::from_poisson(2.0e11, 0.3, 7800.0);
  fem::Section section = fem::Section::rectangle(0.02, 0.02);
  fem::BeamOptions beam{};
  reduction::Method method = reduction::Method::enhanced_craig_bampton;
  int fixed_interface_modes = -1;  ///< kept CB/ECB fixed-interface modes; -1: chosen from NM
  double damping_ratio = 0.0;      ///< modal damping zeta
};

template <int NM>
body::FlexibleBodyModel<NM, double> make_link(const LinkSpec& spec);

}  // namespace flexcond::scenes
