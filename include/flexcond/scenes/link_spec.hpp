#pragma once
// What a flexible link is made of, and the set-up function that turns it into a body model.
// Light on purpose: the FE model and its reduction are compiled once in flexcond::setup
// (reduce_link); make_link<NM> only copies that result into the step's fixed-size model.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>
#include "flexcond/body/reduced_body.hpp"
#include "flexcond/fem/beam_options.hpp"
#include "flexcond/fem/material.hpp"
#include "flexcond/reduction/method.hpp"

namespace flexcond::scenes {

/// A straight link along its body x axis, frame clamped at the root node (attachment node 0),
/// the tip node (attachment node 1) as the CB/ECB boundary. Defaults: the seed's ten-link pendulum.
struct LinkSpec {
  double length = 1.0;
  int elements = 20;
  fem::Material material = fem::Material::from_poisson(2.0e11, 0.3, 7800.0);
  fem::Section section = fem::Section::rectangle(0.02, 0.02);
  fem::BeamOptions beam{};
  reduction::Method method = reduction::Method::enhanced_craig_bampton;
  int fixed_interface_modes = -1;  ///< kept CB/ECB fixed-interface modes; -1: chosen from NM
  double damping_ratio = 0.0;      ///< modal damping zeta
  /// Sensor points: distances from the root (m); each becomes an attachment node (2, 3, ... in
  /// this order) at the FE node nearest to it, for sensors (and loads) without being a boundary.
  std::vector<double> sensors{};
};

/// The link's reduced body with nm modes: FE model (flexible_link.hpp), reduction by spec.method,
/// attachment nodes 0 (root) and 1 (tip). Throws std::invalid_argument for an invalid spec.
body::ReducedBody reduce_link(const LinkSpec& spec, int nm);

/// The link as the step's body model with NM modes.
template <int NM>
body::FlexibleBodyModel<NM, double> make_link(const LinkSpec& spec) {
  return body::fixed_model<NM>(reduce_link(spec, NM));
}

}  // namespace flexcond::scenes
