// Element-level invariants of the 3D beam: symmetry, definiteness, rigid-body null space, mass.
#include <doctest/doctest.h>

#include <Eigen/Dense>

#include "flexcond/fem/beam_element.hpp"

using namespace flexcond;
using namespace flexcond::fem;

namespace {
// Rigid motions of a two-node element in global axes: 3 translations, 3 rotations about p1.
Eigen::Matrix<double, 12, 6> rigid_modes(const Vector3d& p1, const Vector3d& p2) {
  Eigen::Matrix<double, 12, 6> R = Eigen::Matrix<double, 12, 6>::Zero();
  const Vector3d p[2] = {Vector3d::Zero(), p2 - p1};
  for (int n = 0; n < 2; ++n) {
    R.block<3, 3>(6 * n, 0).setIdentity();
    R.block<3, 3>(6 * n, 3) = -skew(p[n]);  // u = theta x p
    R.block<3, 3>(6 * n + 3, 3).setIdentity();
  }
  return R;
}
}  // namespace

TEST_CASE("beam element: K symmetric PSD with exactly six zero modes, M SPD, mass rho A L") {
  const Material mat = Material::from_poisson(2.0e11, 0.3, 7800.0);
  const Section sec = Section::make(3e-4, 2.5e-9, 4.0e-9, 5.0e-9);
  const Vector3d p1(0.1, -0.2, 0.3);
  // Arbitrary orientations, including one that is nearly vertical with an oblique reference.
  const Vector3d dirs[3] = {Vector3d(0.7, 0.2, -0.1), Vector3d(0.0, 0.05, 1.2), Vector3d(-0.3, 0.9, 0.4)};
  for (BeamTheory theory : {BeamTheory::euler_bernoulli, BeamTheory::timoshenko}) {
    for (const Vector3d& d : dirs) {
      const Vector3d p2 = p1 + d;
      const LocalBeamMatrices g = global_beam_matrices(mat, sec, p1, p2, Vector3d(1, 1, 0.3), {theory, true});
      CHECK((g.K - g.K.transpose()).norm() == 0.0);
      CHECK((g.M - g.M.transpose()).norm() == 0.0);
      const Eigen::SelfAdjointEigenSolver<ElementMatrix> ks(g.K);
      const double kmax = ks.eigenvalues().cwiseAbs().maxCoeff();
      // Round-off of an O(kmax) matrix: zero modes sit at ~1e-16 kmax; the smallest elastic
      // eigenvalue (axial/torsion vs bending stiffness ratio) is far above 1e-12 kmax.
      int zeros = 0;
      for (int i = 0; i < 12; ++i) {
        CHECK(ks.eigenvalues()[i] > -1e-12 * kmax);
        if (std::abs(ks.eigenvalues()[i]) < 1e-12 * kmax) ++zeros;
      }
      CHECK(zeros == 6);
      // Rigid motions produce no elastic force.
      const Eigen::Matrix<double, 12, 6> R = rigid_modes(p1, p2);
      CHECK((g.K * R).norm() <= 1e-12 * kmax * R.norm());
      const Eigen::SelfAdjointEigenSolver<ElementMatrix> ms(g.M);
      CHECK(ms.eigenvalues().minCoeff() > 0.0);
      // Total mass: the kinetic energy of a unit rigid translation in any direction is rho A L / 2.
      const double m = mat.rho * sec.A * d.norm();
      for (int k = 0; k < 3; ++k) CHECK(R.col(k).dot(g.M * R.col(k)) == doctest::Approx(m).epsilon(1e-14));
    }
  }
}

TEST_CASE("beam element: rotary inertia of a rigid rotation equals the section's polar moment") {
  // A rigid spin about the element axis carries rho I_p L of inertia: the polar (torsional) mass.
  const Material mat = Material::from_poisson(2.0e11, 0.3, 7800.0);
  const Section sec = Section::rectangle(0.02, 0.03);
  const LocalBeamMatrices loc = local_beam_matrices(mat, sec, 0.5);
  Eigen::Matrix<double, 12, 1> spin = Eigen::Matrix<double, 12, 1>::Zero();
  spin[3] = spin[9] = 1.0;
  CHECK(spin.dot(loc.M * spin) == doctest::Approx(mat.rho * sec.polar() * 0.5).epsilon(1e-14));
}

TEST_CASE("beam element: the reference vector fixes the section axes") {
  const Material mat = Material::from_poisson(2.0e11, 0.3, 7800.0);
  const Section sec = Section::rectangle(0.01, 0.04);  // stiff about y (deflection along z)
  // Element along global x with ref along y: local y = global y, so a tip load along global z
  // bends about I_y. Turning the ref to z swaps the axes.
  const Vector3d p1 = Vector3d::Zero(), p2(1, 0, 0);
  const LocalBeamMatrices a = global_beam_matrices(mat, sec, p1, p2, Vector3d::UnitY());
  const LocalBeamMatrices b = global_beam_matrices(mat, sec, p1, p2, Vector3d::UnitZ());
  CHECK(a.K(8, 8) == doctest::Approx(12 * mat.E * sec.I_y));
  CHECK(a.K(7, 7) == doctest::Approx(12 * mat.E * sec.I_z));
  CHECK(b.K(7, 7) == doctest::Approx(12 * mat.E * sec.I_y));
  CHECK(b.K(8, 8) == doctest::Approx(12 * mat.E * sec.I_z));
}
