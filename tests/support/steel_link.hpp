#pragma once
// The test beam used across the suite: the theory brief's 1 m steel link (section 10),
// 0.02 m square section, E = 200 GPa, nu = 0.3, rho = 7800 kg/m^3, along body x.
#include "flexcond/fem/assembly.hpp"

namespace flexcond::test {

inline fem::Material steel() { return fem::Material::from_poisson(2.0e11, 0.3, 7800.0); }
inline fem::Section square_section(double a = 0.02) { return fem::Section::rectangle(a, a); }

inline fem::FEModel steel_link(int n_elements = 20, double length = 1.0, const fem::Section& sec = square_section(),
                               const fem::BeamOptions& opt = {}) {
  return fem::assemble(fem::straight_beam(Vector3d::Zero(), Vector3d(length, 0, 0), n_elements), steel(), sec, opt);
}

}  // namespace flexcond::test
