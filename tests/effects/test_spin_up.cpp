// The spin-up beam (theory brief section 9, scenes/spin_up_beam.hpp), Omega_s = 6 rad/s,
// T_s = 15 s, 20 s simulated, generalized-alpha at 1 ms.
// - With geometric stiffening the in-plane tip deflection stays bounded: its minimum is
//   -0.5744 m at t = 6.762 s (converged: 8 or 16 modes, 20 or 40 elements agree with 32 modes /
//   80 elements / 0.25 ms to 1e-4 m and 1 ms; checked to 3e-4 m and 5 ms), and
//   after the spin-up it rings down to millimetres. The axial tip displacement at Omega_s is the
//   spinning bar's stretch rho A Omega^2 L^3 / (3 EA) = 5.14e-4 m (needs the axial mode: 16 modes).
// - Without it the linear FFR model diverges once Omega passes omega_1 = 3.80 rad/s: the
//   deflection grows by orders of magnitude past any physical bound (the run measures 1e6 m by
//   12.6 s, where the iteration matrix turns singular).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "flexcond/scenes/spin_up_beam.hpp"

using namespace flexcond;

namespace {
double max_abs_between(const scenes::SpinUpRun& r, double t0, double t1) {
  double m = 0.0;
  for (const scenes::SpinUpSample& s : r.samples)
    if (s.t >= t0 && s.t < t1) m = std::max(m, std::abs(s.deflection));
  return m;
}
}  // namespace

TEST_CASE("spin-up beam: bounded with geometric stiffening, converged in modes and mesh") {
  scenes::SpinUpOptions o;
  const scenes::SpinUpRun r8 = scenes::run_spin_up<8>(o);
  REQUIRE(r8.status == Status::ok);
  MESSAGE("8 modes, 20 elements: minimum deflection " << r8.min_deflection << " m at t = " << r8.t_min << " s");
  // The converged minimum (docs/effects.md: 32 modes, 80 elements, 0.25 ms) is -0.5744 m at
  // 6.762 s; the coarser runs differ from it by at most 1e-4 m and 1e-3 s (the table's last digit:
  // -0.5743 at 6.761 s for 8 modes / 20 elements). Bounds: 3e-4 m (three times that, below the
  // 1e-3 m mode / mesh change the 4-mode row shows) and 5 ms (five samples of the 1 ms step).
  constexpr double converged_min = -0.5744, converged_t = 6.762, min_tol = 3e-4, t_tol = 5e-3;
  CHECK(std::abs(r8.min_deflection - converged_min) < min_tol);
  CHECK(std::abs(r8.t_min - converged_t) < t_tol);
  CHECK(r8.max_abs_deflection < std::abs(converged_min) + min_tol);  // the minimum is the largest excursion
  // Rings down after T_s = 15 s: at most 3.6 mm measured (docs/effects.md); bound 5 mm.
  MESSAGE("largest deflection after 15 s: " << max_abs_between(r8, 15.0, 20.1) << " m");
  CHECK(max_abs_between(r8, 15.0, 20.1) < 5e-3);
  CHECK(max_abs_between(r8, 17.0, 20.1) < 0.01);
  CHECK(r8.final_rate == doctest::Approx(6.0).epsilon(1e-6));

  o.elements = 40;
  const scenes::SpinUpRun r16 = scenes::run_spin_up<16>(o);
  REQUIRE(r16.status == Status::ok);
  MESSAGE("16 modes, 40 elements: minimum deflection " << r16.min_deflection << " m at t = " << r16.t_min << " s");
  CHECK(std::abs(r16.min_deflection - r8.min_deflection) < 1e-3);
  CHECK(std::abs(r16.t_min - r8.t_min) < 0.01);
  CHECK(std::abs(r16.min_deflection - converged_min) < min_tol);
  CHECK(std::abs(r16.t_min - converged_t) < t_tol);
  // Stretch of the spinning bar at Omega_s (mean over the last 2 s: the axial mode rings at 760 rad/s).
  double axial = 0.0;
  int n = 0;
  for (const scenes::SpinUpSample& s : r16.samples)
    if (s.t >= 18.0) axial += s.axial, ++n;
  axial /= n;
  const double stretch = 1.2 * 36.0 * 1000.0 / (3.0 * 2.8e7);
  MESSAGE("axial tip displacement " << axial << " m against rho A Omega^2 L^3 / (3 EA) = " << stretch << " m");
  // Relative, explicitly: doctest::Approx's unit scale made epsilon(1e-3) an absolute 1e-3 m, twice
  // the stretch itself. Measured 1.3e-4 (the axial mode's ringing left in the 2 s mean).
  CHECK(std::abs(axial / stretch - 1.0) < 1e-3);
}

TEST_CASE("spin-up beam: without geometric stiffening the response grows without bound") {
  scenes::SpinUpOptions o;
  o.stiffening = false;
  const scenes::SpinUpRun r = scenes::run_spin_up<8>(o);
  MESSAGE("no stiffening: largest deflection " << r.max_abs_deflection << " m, run status "
                                              << std::string(to_string(r.status)));
  CHECK(r.max_abs_deflection > 100.0);
  // Exponential growth: each second past the critical speed multiplies the envelope.
  const double e9 = max_abs_between(r, 9.0, 10.0), e11 = max_abs_between(r, 11.0, 12.0);
  MESSAGE("envelope 9-10 s " << e9 << " m, 11-12 s " << e11 << " m");
  CHECK(e11 > 10.0 * e9);
  CHECK(e9 > 0.6);
}

TEST_CASE("spin-up beam at 30 and 100 rad/s: generalized-alpha at 1 ms converges without substeps") {
  // At these rates the stiffening dominates the beam's bending stiffness. With K_G in the
  // iteration matrix (the default) and without it (the matrix's modal block diagonal, Newton
  // converging on the residual alone), 16 modes, every step taken whole. Iterations a step are
  // printed; the matrix with K_G must need fewer at 100 rad/s, where the part it adds is largest.
  for (const double omega : {30.0, 100.0}) {
    double means[2] = {0.0, 0.0};
    for (const bool in_matrix : {true, false}) {
      CAPTURE(omega);
      CAPTURE(in_matrix);
      scenes::SpinUpOptions o;
      o.omega_s = omega;
      o.stiffness_in_matrix = in_matrix;
      const scenes::SpinUpRun r = scenes::run_spin_up<16>(o);
      REQUIRE(r.status == Status::ok);
      const double mean = static_cast<double>(r.iterations) / r.steps;
      means[in_matrix ? 0 : 1] = mean;
      MESSAGE("Omega_s " << omega << " rad/s, K_G " << std::string(in_matrix ? "in" : "not in") << " the matrix: " << mean
                         << " Newton iterations a step (at most " << r.max_iterations << "), at most " << r.max_substeps
                         << " substeps, root rate " << r.final_rate << " rad/s");
      CHECK(r.steps == 20000);
      CHECK(r.max_substeps == 1);
      CHECK(mean <= 4.0);
      CHECK(r.max_iterations <= 8);
      CHECK(r.final_rate == doctest::Approx(omega).epsilon(1e-6));
    }
    // Measured: 1.16 iterations either way at 30 rad/s; 1.85 (at most 3) with K_G against 2.83 (at
    // most 5) without at 100 rad/s. Bound: at most 0.8 times.
    if (omega == 100.0) CHECK(means[0] < 0.8 * means[1]);
  }
}
