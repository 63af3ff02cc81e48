#pragma once
// Linear-elastic isotropic material and beam cross-section, validated on construction.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <cmath>
#include <stdexcept>
#include <string>

namespace flexcond::fem {

namespace detail {
inline void require_positive(double value, const char* name) {
  if (!(std::isfinite(value) && value > 0.0))
    throw std::invalid_argument(std::string("flexcond: ") + name + " must be finite and > 0, got " +
                                std::to_string(value));
}
}  // namespace detail

/// Isotropic material: Young's modulus E, shear modulus G, density rho (SI units).
struct Material {
  double E, G, rho;

  /// From E, Poisson's ratio nu in (-1, 0.5) and density; G = E / (2 (1 + nu)).
  static Material from_poisson(double E, double nu, double rho) {
    if (!(std::isfinite(nu) && nu > -1.0 && nu < 0.5))
      throw std::invalid_argument("flexcond: Poisson ratio nu must lie in (-1, 0.5), got " +
                                  std::to_string(nu));
    return from_shear_modulus(E, E / (2.0 * (1.0 + nu)), rho);
  }
  static Material from_shear_modulus(double E, double G, double rho) {
    detail::require_positive(E, "Young's modulus E");
    detail::require_positive(G, "shear modulus G");
    detail::require_positive(rho, "density rho");
    return Material{E, G, rho};
  }
};

/// Beam cross-section in its principal axes (local y, z). I_y, I_z: second moments of area about
/// y and z; J: torsion constant; kappa_y, kappa_z: shear correction factors for shear along y, z.
struct Section {
  double A, I_y, I_z, J;
  double kappa_y = 5.0 / 6.0, kappa_z = 5.0 / 6.0;

  static Section make(double A, double I_y, double I_z, double J, double kappa_y = 5.0 / 6.0,
                      double kappa_z = 5.0 / 6.0) {
    detail::require_positive(A, "section area A");
    detail::require_positive(I_y, "second moment of area I_y");
    detail::require_positive(I_z, "second moment of area I_z");
    detail::require_positive(J, "torsion constant J");
    detail::require_positive(kappa_y, "shear correction factor kappa_y");
    detail::require_positive(kappa_z, "shear correction factor kappa_z");
    return Section{A, I_y, I_z, J, kappa_y, kappa_z};
  }
  /// Solid rectangle b (along y) x h (along z); torsion constant from the series for rectangles.
  static Section rectangle(double b, double h) {
    detail::require_positive(b, "rectangle width b");
    detail::require_positive(h, "rectangle height h");
    const double a = std::max(b, h), c = std::min(b, h);
    const double J = a * c * c * c * (1.0 / 3.0 - 0.21 * (c / a) * (1.0 - std::pow(c / a, 4) / 12.0));
    return make(b * h, b * h * h * h / 12.0, h * b * b * b / 12.0, J);
  }
  /// Polar second moment used for the torsional (polar) inertia of the mass matrix.
  double polar() const noexcept { return I_y + I_z; }
};

}  // namespace flexcond::fem
