// The beam model against analytic beam theory (theory brief section 9), 20 elements.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "support/dense_fe.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;
using namespace flexcond::fem;
using test::dense_modes;

namespace {
constexpr double kPi = std::numbers::pi;
// Rectangular 0.02 x 0.03 section so the two bending planes have distinct frequencies.
const Section kRect = Section::rectangle(0.02, 0.03);
const BeamOptions kEB{BeamTheory::euler_bernoulli, false};  // analytic EB has no rotary inertia

double bending_omega(double betaL, double EI, const Material& m, const Section& s, double L) {
  return betaL * betaL * std::sqrt(EI / (m.rho * s.A * std::pow(L, 4)));
}

// omega of the first n modes whose dominant DOF family is `family`.
std::vector<double> omegas_of_family(const test::DenseModes& dm, int family, int n, int skip_rigid = 0) {
  std::vector<double> out;
  for (Eigen::Index i = skip_rigid; i < dm.lambda.size() && static_cast<int>(out.size()) < n; ++i)
    if (test::dominant_family(dm.vectors.col(i)) == family) out.push_back(std::sqrt(dm.lambda[i]));
  return out;
}
}  // namespace

TEST_CASE("clamped-free bending: first three frequencies in both planes within 0.05 %") {
  // Cubic Hermite elements converge as h^4 in frequency; at 20 elements the third mode is
  // ~1e-5 off, so 5e-4 checks the element, not the mesh.
  const Material mat = test::steel();
  const FEModel fe = test::steel_link(20, 1.0, kRect, kEB);
  const test::DenseModes dm = dense_modes(fe, {0});
  const double beta[3] = {1.875104069, 4.694091133, 7.854757438};
  const std::vector<double> wy = omegas_of_family(dm, 1, 3), wz = omegas_of_family(dm, 2, 3);
  REQUIRE(wy.size() == 3);
  REQUIRE(wz.size() == 3);
  for (int i = 0; i < 3; ++i) {
    const double ey = bending_omega(beta[i], mat.E * kRect.I_z, mat, kRect, 1.0);
    const double ez = bending_omega(beta[i], mat.E * kRect.I_y, mat, kRect, 1.0);
    CHECK(std::abs(wy[i] / ey - 1.0) < 5e-4);
    CHECK(std::abs(wz[i] / ez - 1.0) < 5e-4);
  }
}

TEST_CASE("clamped-free axial and torsional first frequency") {
  // Linear elements with consistent mass overestimate omega by ~(k h)^2 / 24 = 2.6e-4 for the
  // first mode at 20 elements (k h = pi / 40): tolerance 5e-4.
  const Material mat = test::steel();
  const FEModel fe = test::steel_link(20, 1.0, kRect, {BeamTheory::euler_bernoulli, true});
  const test::DenseModes dm = dense_modes(fe, {0});
  const double w_axial = kPi / 2 * std::sqrt(mat.E / mat.rho);
  const double w_torsion = kPi / 2 * std::sqrt(mat.G * kRect.J / (mat.rho * kRect.polar()));
  const std::vector<double> wa = omegas_of_family(dm, 0, 1), wt = omegas_of_family(dm, 3, 1);
  REQUIRE(wa.size() == 1);
  REQUIRE(wt.size() == 1);
  CHECK(std::abs(wa[0] / w_axial - 1.0) < 5e-4);
  CHECK(std::abs(wt[0] / w_torsion - 1.0) < 5e-4);
}

TEST_CASE("clamped-free axial and torsional frequencies: the discrete dispersion relation, to round-off") {
  // The continuum check above has the mesh's own (k h)^2 / 24; against the exact eigenvalues of
  // the discrete rod nothing is left but rounding. Linear elements, consistent mass, fixed-free,
  // n elements of length h: node j's equation (EA/h)(-u_{j-1} + 2u_j - u_{j+1}) = omega^2 (rho A
  // h / 6)(u_{j-1} + 4u_j + u_{j+1}) is solved by u_j = sin(j theta) with
  //   omega^2 = (6 / h^2) (E / rho) (1 - cos theta) / (2 + cos theta);
  // u_0 = 0 holds, and the free end's half-row is the interior row with u_{n+1} = u_{n-1}, i.e.
  // cos(n theta) = 0: theta_k = (2k - 1) pi / (2n). Torsion is the same rod with G J / (rho I_p).
  // The axial and torsional DOFs of a straight beam decouple from bending, so the FE spectrum
  // contains these exactly. Bound 1e-11: the dense solve (inverse form for the low end) is
  // accurate to ~1e3 eps there (measured 2.0e-13 axial, 1.6e-14 torsion; a 1e-9 mass error fails).
  const Material mat = test::steel();
  const int n = 20;
  const double h = 1.0 / n;
  const FEModel fe = test::steel_link(n, 1.0, kRect, {BeamTheory::euler_bernoulli, true});
  const test::DenseModes dm = dense_modes(fe, {0});
  const auto discrete = [&](int k, double wave_speed_squared) {
    const double theta = (2 * k - 1) * kPi / (2 * n);
    return std::sqrt(6.0 / (h * h) * wave_speed_squared * (1 - std::cos(theta)) / (2 + std::cos(theta)));
  };
  const double axial_c2 = mat.E / mat.rho, torsion_c2 = mat.G * kRect.J / (mat.rho * kRect.polar());
  const std::vector<double> wa = omegas_of_family(dm, 0, 3), wt = omegas_of_family(dm, 3, 3);
  REQUIRE(wa.size() == 3);
  REQUIRE(wt.size() == 3);
  double worst_axial = 0.0, worst_torsion = 0.0;
  for (int k = 1; k <= 3; ++k) {
    worst_axial = std::max(worst_axial, std::abs(wa[k - 1] / discrete(k, axial_c2) - 1.0));
    worst_torsion = std::max(worst_torsion, std::abs(wt[k - 1] / discrete(k, torsion_c2) - 1.0));
  }
  MESSAGE("fixed-free rod, 20 linear elements: first three axial frequencies off the discrete dispersion relation by "
          << worst_axial << ", torsional by " << worst_torsion << " (first axial off the continuum by "
          << wa[0] / (kPi / 2 * std::sqrt(axial_c2)) - 1.0 << ")");
  CHECK(worst_axial < 1e-11);
  CHECK(worst_torsion < 1e-11);
  // And the mesh error the continuum check allows for is the dispersion relation's, not slack:
  // omega_1 / omega_cont - 1 = (k h)^2 / 24 + O((k h)^4), k h = pi / 40.
  const double kh = kPi / (2 * n);
  // (Explicit relative check: doctest::Approx's unit scale would make 1 % of 2.6e-4 absolute 1e-2.)
  CHECK(std::abs((wa[0] / (kPi / 2 * std::sqrt(axial_c2)) - 1.0) / (kh * kh / 24) - 1.0) < 0.01);
}

TEST_CASE("free-free: six rigid modes, then the free-free bending constants") {
  const Material mat = test::steel();
  const FEModel fe = test::steel_link(20, 1.0, kRect, kEB);
  const test::DenseModes dm = dense_modes(fe, {});
  const double lmax = dm.lambda.cwiseAbs().maxCoeff();
  // Rigid eigenvalues are round-off of a matrix whose largest eigenvalue is lmax.
  for (int i = 0; i < 6; ++i) CHECK(std::abs(dm.lambda[i]) < 1e-10 * lmax);
  CHECK(dm.lambda[6] > 1e3);  // first elastic mode well clear of zero (it is ~ (2 pi 100 Hz)^2)
  const double beta[2] = {4.730040745, 7.853204624};
  const std::vector<double> wy = omegas_of_family(dm, 1, 2, 6), wz = omegas_of_family(dm, 2, 2, 6);
  REQUIRE(wy.size() == 2);
  REQUIRE(wz.size() == 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(std::abs(wy[i] / bending_omega(beta[i], mat.E * kRect.I_z, mat, kRect, 1.0) - 1.0) < 5e-4);
    CHECK(std::abs(wz[i] / bending_omega(beta[i], mat.E * kRect.I_y, mat, kRect, 1.0) - 1.0) < 5e-4);
  }
}

TEST_CASE("static cantilever: tip load and uniform load") {
  const Material mat = test::steel();
  const FEModel fe = test::steel_link(20, 1.0, kRect, kEB);
  const int tip = 20;
  const double EIz = mat.E * kRect.I_z, P = 100.0;
  {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(fe.num_dofs());
    f[6 * tip + 1] = P;
    const Eigen::VectorXd u = test::dense_static(fe, {0}, f);
    // Cubic elements are nodally exact for point loads: only round-off remains.
    CHECK(std::abs(u[6 * tip + 1] / (P / (3 * EIz)) - 1.0) < 1e-10);
  }
  {
    // Uniform q along y with consistent nodal loads (q h / 2 forces, +-q h^2 / 12 moments).
    const double q = 50.0, h = 1.0 / 20;
    Eigen::VectorXd f = Eigen::VectorXd::Zero(fe.num_dofs());
    for (int e = 0; e < 20; ++e) {
      f[6 * e + 1] += q * h / 2;
      f[6 * (e + 1) + 1] += q * h / 2;
      f[6 * e + 5] += q * h * h / 12;
      f[6 * (e + 1) + 5] -= q * h * h / 12;
    }
    const Eigen::VectorXd u = test::dense_static(fe, {0}, f);
    CHECK(std::abs(u[6 * tip + 1] / (q / (8 * EIz)) - 1.0) < 1e-10);
  }
}

TEST_CASE("Timoshenko: tip load adds P L / (kappa G A); tends to Euler-Bernoulli when slender") {
  const Material mat = test::steel();
  const double P = 100.0;
  for (double L : {0.1, 1.0, 10.0}) {
    const FEModel fe = test::steel_link(20, L, kRect, {BeamTheory::timoshenko, false});
    Eigen::VectorXd f = Eigen::VectorXd::Zero(fe.num_dofs());
    f[6 * 20 + 1] = P;
    const Eigen::VectorXd u = test::dense_static(fe, {0}, f);
    const double eb = P * L * L * L / (3 * mat.E * kRect.I_z);
    const double shear = P * L / (kRect.kappa_y * mat.G * kRect.A);
    // The shear-deformable element is also nodally exact for a tip load.
    CHECK(std::abs(u[6 * 20 + 1] / (eb + shear) - 1.0) < 1e-10);
    if (L >= 10.0) CHECK(std::abs(u[6 * 20 + 1] / eb - 1.0) < 1e-4);  // shear share ~ (r/L)^2
  }
  // Frequencies: the Timoshenko beam is softer, and the gap closes as the beam gets slender.
  double prev_gap = 1.0;
  for (double L : {0.2, 1.0, 5.0}) {
    const test::DenseModes eb = dense_modes(test::steel_link(20, L, kRect, {BeamTheory::euler_bernoulli, true}), {0});
    const test::DenseModes tb = dense_modes(test::steel_link(20, L, kRect, {BeamTheory::timoshenko, true}), {0});
    const double gap = 1.0 - std::sqrt(tb.lambda[0] / eb.lambda[0]);
    CHECK(gap > 0.0);
    CHECK(gap < prev_gap);
    prev_gap = gap;
  }
  CHECK(prev_gap < 1e-4);
}
