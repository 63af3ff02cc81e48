// The sparse path (sparse LDL^T of K_ss, Spectra shift-invert Lanczos) against the dense one,
// and on a large body.
#include <doctest/doctest.h>

#include "flexcond/reduction/modal_basis.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;
using namespace flexcond::reduction;

TEST_CASE("sparse and dense eigen-solves give the same ECB basis") {
  // Rectangular section: no repeated eigenvalues, so the two bases must agree mode by mode.
  const fem::FEModel fe = test::steel_link(300, 1.0, fem::Section::rectangle(0.02, 0.03));
  ReductionSpec spec;
  spec.boundary_nodes = {150, 300};
  spec.kept_modes = 8;
  spec.solver = EigenSolver::dense;
  const ModalBasis dense = reduce(fe, spec);
  spec.solver = EigenSolver::sparse;
  const ModalBasis sparse = reduce(fe, spec);
  REQUIRE(dense.num_modes() == sparse.num_modes());
  // At 300 elements cond(K_ss) ~ (L/h)^4 ~ 1e10 limits both solves to ~1e-7 relative on the
  // low eigenvalues; the bases agree to that level (mode shapes to its square root).
  for (int i = 0; i < dense.num_modes(); ++i)
    CHECK(std::abs(sparse.omega2[i] / dense.omega2[i] - 1.0) < 1e-6);
  CHECK((dense.Phi - sparse.Phi).cwiseAbs().maxCoeff() < 1e-3 * dense.Phi.cwiseAbs().maxCoeff());
}

TEST_CASE("large body: a 2000-element beam reduces on the sparse path") {
  const fem::FEModel fe = test::steel_link(2000);
  ReductionSpec spec;
  spec.boundary_nodes = {2000};
  spec.kept_modes = 8;
  const ModalBasis mb = reduce(fe, spec);
  REQUIRE(mb.num_modes() == 14);
  // Clamped-free first bending frequency of the 1 m link (mesh error at 2000 elements ~1e-12).
  const fem::Material mat = test::steel();
  const fem::Section sec = test::square_section();
  const double w1 = 1.875104069 * 1.875104069 * std::sqrt(mat.E * sec.I_z / (mat.rho * sec.A));
  // Rotary inertia lowers it by ~8e-5 (seen at 20 elements, where round-off is negligible);
  // round-off of the equilibrated factorisation at h = L/2000 adds ~1.5e-5.
  CHECK(std::abs(mb.omega()[0] / w1 - 1.0) < 2e-4);
  CHECK((mb.Phi.transpose() * (fe.M * mb.Phi) - Eigen::MatrixXd::Identity(14, 14)).norm() < 1e-10);
}
