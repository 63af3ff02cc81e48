// Bad input to the FE layer: a clear message naming the parameter, and nothing built.
#include <doctest/doctest.h>

#include <limits>

#include "flexcond/fem/assembly.hpp"

using namespace flexcond;
using namespace flexcond::fem;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("material and section reject non-physical values, naming them") {
  CHECK_THROWS_WITH_AS(Material::from_poisson(0.0, 0.3, 7800), doctest::Contains("Young's modulus E"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(-1.0, 0.3, 7800), doctest::Contains("Young's modulus E"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(2e11, 0.3, 0.0), doctest::Contains("density rho"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(2e11, 0.5, 7800), doctest::Contains("Poisson ratio nu"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(2e11, -1.0, 7800), doctest::Contains("Poisson ratio nu"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(kNaN, 0.3, 7800), doctest::Contains("Young's modulus E"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_poisson(2e11, kNaN, 7800), doctest::Contains("Poisson ratio nu"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Material::from_shear_modulus(2e11, -3.0, 7800), doctest::Contains("shear modulus G"), std::invalid_argument);
  CHECK_NOTHROW(Material::from_poisson(2e11, -0.5, 7800));
  CHECK_THROWS_WITH_AS(Section::make(0.0, 1, 1, 1), doctest::Contains("section area A"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Section::make(1, -1, 1, 1), doctest::Contains("I_y"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Section::make(1, 1, 0, 1), doctest::Contains("I_z"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Section::make(1, 1, 1, 0), doctest::Contains("torsion constant J"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Section::make(1, 1, 1, kNaN), doctest::Contains("torsion constant J"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Section::rectangle(0.0, 0.1), doctest::Contains("width b"), std::invalid_argument);
}

TEST_CASE("zero-length elements and degenerate orientations are rejected") {
  const Material mat = Material::from_poisson(2e11, 0.3, 7800);
  const Section sec = Section::rectangle(0.02, 0.02);
  CHECK_THROWS_WITH_AS(local_beam_matrices(mat, sec, 0.0), doctest::Contains("zero-length"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(global_beam_matrices(mat, sec, Vector3d(1, 2, 3), Vector3d(1, 2, 3), Vector3d::UnitY()),
                       doctest::Contains("zero-length"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(global_beam_matrices(mat, sec, Vector3d::Zero(), Vector3d::UnitX(), Vector3d(2, 0, 0)),
                       doctest::Contains("parallel"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(straight_beam(Vector3d::Zero(), Vector3d::Zero(), 4), doctest::Contains("zero-length"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(straight_beam(Vector3d::Zero(), Vector3d::UnitX(), 0), doctest::Contains("n_elements"),
                       std::invalid_argument);
  BeamMesh mesh = straight_beam(Vector3d::Zero(), Vector3d::UnitX(), 2);
  mesh.nodes[1] = mesh.nodes[0];
  CHECK_THROWS_WITH_AS(assemble(mesh, mat, sec), doctest::Contains("zero-length"), std::invalid_argument);
  mesh = straight_beam(Vector3d::Zero(), Vector3d::UnitX(), 2);
  mesh.elements[1].node_b = 7;
  CHECK_THROWS_WITH_AS(assemble(mesh, mat, sec), doctest::Contains("unknown node"), std::invalid_argument);
}

TEST_CASE("assembly: global matrices are symmetric and sized 6 per node") {
  const FEModel fe = assemble(straight_beam(Vector3d::Zero(), Vector3d(0.3, 0.4, 0.0), 5, Vector3d::UnitZ()),
                              Material::from_poisson(2e11, 0.3, 7800), Section::rectangle(0.02, 0.03));
  CHECK(fe.num_dofs() == 36);
  CHECK(fe.K.rows() == 36);
  CHECK((Eigen::MatrixXd(fe.K) - Eigen::MatrixXd(fe.K).transpose()).norm() == 0.0);
  CHECK((Eigen::MatrixXd(fe.M) - Eigen::MatrixXd(fe.M).transpose()).norm() == 0.0);
}
