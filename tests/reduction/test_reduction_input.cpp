// Bad input to the reduction: each case throws with a message naming the problem, no result.
#include <doctest/doctest.h>

#include <limits>

#include "flexcond/reduction/modal_basis.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;
using namespace flexcond::reduction;

namespace {
ReductionSpec spec_for(std::vector<int> boundary, int k = 4, int ref = 0) {
  ReductionSpec s;
  s.reference_node = ref;
  s.boundary_nodes = std::move(boundary);
  s.kept_modes = k;
  return s;
}
fem::SparseMatrix from_dense(const Eigen::MatrixXd& A) { return A.sparseView(); }
}  // namespace

TEST_CASE("interface definition errors") {
  const fem::FEModel fe = test::steel_link(4);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({0})), doctest::Contains("also the reference node"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4, 4})), doctest::Contains("listed twice"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({9})), doctest::Contains("boundary node 9 is unknown"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({-1})), doctest::Contains("unknown"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4}, 4, 5)), doctest::Contains("reference node 5"), std::invalid_argument);
  // 5 nodes: 6 reference + 6 boundary DOFs leave 18 interior DOFs.
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4}, 19)), doctest::Contains("exceeds the 18 interior DOFs"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4}, -1)), doctest::Contains("kept_modes"), std::invalid_argument);
  CHECK_NOTHROW(reduce(fe, spec_for({4}, 18)));
}

TEST_CASE("matrix errors: non-square, non-symmetric, indefinite, NaN") {
  const fem::FEModel good = test::steel_link(4);
  const Eigen::MatrixXd M(good.M), K(good.K);
  {
    fem::FEModel fe = good;
    fe.M = from_dense(M.leftCols(M.cols() - 1));
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("mass matrix M is not square"), std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    fe.K = from_dense(K.topLeftCorner(12, 12));
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K has 12 rows"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Kb = K;
    Kb(7, 13) += 1e3 * K.cwiseAbs().maxCoeff() * 1e-6;
    fe.K = from_dense(Kb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K is not symmetric"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Mb = M;
    Mb(8, 8) = -Mb(8, 8);
    fe.M = from_dense(Mb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("mass matrix M is not positive definite"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Kb = K;
    Kb(9, 9) = -Kb(9, 9);  // an interior DOF with negative stiffness
    fe.K = from_dense(Kb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K is indefinite"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Kb = K;
    Kb(25, 25) = -Kb(25, 25);  // a boundary DOF: caught on the boundary stiffness, not only K_ss
    fe.K = from_dense(Kb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K is indefinite"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Kb = K;
    Kb(2, 2) = -Kb(2, 2);  // a reference DOF: only the condensed rigid-motion energy sees it
    fe.K = from_dense(Kb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K is indefinite"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Mb = M;
    Mb(3, 3) = std::numeric_limits<double>::quiet_NaN();
    fe.M = from_dense(Mb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("mass matrix M contains NaN"), std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    Eigen::MatrixXd Kb = K;
    Kb(20, 21) = Kb(21, 20) = std::numeric_limits<double>::infinity();
    fe.K = from_dense(Kb);
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("stiffness matrix K contains NaN or Inf"),
                         std::invalid_argument);
  }
  {
    fem::FEModel fe = good;
    fe.nodes[2].y() = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH_AS(reduce(fe, spec_for({4})), doctest::Contains("node coordinates"), std::invalid_argument);
  }
}

TEST_CASE("a beam link: sensor points become attachment nodes; a length that is not positive is refused") {
  scenes::LinkSpec spec;
  spec.sensors = {0.5, 0.26};
  const body::ReducedBody r = scenes::reduce_link(spec, 4);
  REQUIRE(r.nodes.size() == 4);
  CHECK(r.nodes[2].s.isApprox(Vector3d(0.5, 0, 0), 1e-15));
  CHECK(r.nodes[3].s.isApprox(Vector3d(0.25, 0, 0), 1e-15));  // the nearest of the 21 FE nodes
  CHECK(r.nodes[2].Phi.norm() > 0.0);                          // mid-span moves with the modes
  // The root and tip stay nodes 0 and 1: the body is the same otherwise.
  const body::ReducedBody plain = scenes::reduce_link(scenes::LinkSpec{}, 4);
  CHECK(r.mass == plain.mass);
  CHECK((r.nodes[1].Phi - plain.nodes[1].Phi).norm() == 0.0);
  spec.sensors = {1.5};
  CHECK_THROWS_WITH_AS(scenes::reduce_link(spec, 4), doctest::Contains("is not on the link"), std::invalid_argument);
  scenes::LinkSpec negative;
  negative.length = -0.8;
  CHECK_THROWS_WITH_AS(scenes::reduce_link(negative, 4), doctest::Contains("length must be positive"),
                       std::invalid_argument);
  // One element: the mode count asked for is what the message names, not an internal count.
  scenes::LinkSpec one;
  one.elements = 1;
  const body::ReducedBody four = scenes::reduce_link(one, 4);  // the tip's 6 static modes, 4 kept
  CHECK(four.nm == 4);
  CHECK(four.omega2.allFinite());
  CHECK_THROWS_WITH_AS(scenes::reduce_link(one, 8),
                       "flexcond: a link of 1 element(s) has at most 6 modes; 8 asked (make_link<NM>: NM, or more elements)",
                       std::invalid_argument);
}
