// CalculiX round trip: a solid link (C3D20) meshed here, its free-body matrices written by ccx,
// imported with interface points and reduced; against ccx's own eigenvalues of the same mesh,
// against the exact rigid-body inertia of the box, and against the beam link of the same section.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/work_dir.hpp"
#include "flexcond/import/calculix.hpp"
#include "flexcond/import/calculix_deck.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/reduction/fe_checks.hpp"
#include "flexcond/reduction/interface_coupling.hpp"
#include "flexcond/system/sensors.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/reduction/modal_basis.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"

using namespace flexcond;

namespace {
namespace fs = std::filesystem;

using test::work_dir;

/// The "rad/time" column of ccx's eigenvalue table in job.dat.
std::vector<double> ccx_omegas(const std::string& dat) {
  std::ifstream in(dat);
  REQUIRE_MESSAGE(in, "cannot open " << dat);
  std::string line;
  while (std::getline(in, line) && line.find("E I G E N V A L U E   O U T P U T") == std::string::npos) {
  }
  std::vector<double> w;
  while (std::getline(in, line)) {
    if (line.find("P A R T I C I P A T I O N") != std::string::npos) break;
    std::istringstream s(line);
    int mode;
    double lambda, omega;
    if (s >> mode >> lambda >> omega) w.push_back(omega);
  }
  return w;
}

/// A frequency run of the mesh: root face clamped, the tip face rigid (*RIGID BODY) or free.
std::vector<double> ccx_frequencies(const std::string& dir, const std::string& job, int nodes, double length,
                                    bool rigid_tip) {
  std::ofstream f(dir + "/" + job + ".inp");
  f << "*INCLUDE, INPUT=link_mesh.inp\n";
  if (rigid_tip)
    f << "*NODE\n" << nodes + 1 << ", " << length << ", 0, 0\n" << nodes + 2 << ", " << length << ", 0, 0\n"
      << "*RIGID BODY, NSET=TIP, REF NODE=" << nodes + 1 << ", ROT NODE=" << nodes + 2 << "\n";
  f << "*BOUNDARY\nROOT, 1, 3\n*STEP\n*FREQUENCY\n10\n*END STEP\n";
  f.close();
  import::run_calculix(FLEXCOND_CCX, dir, job);
  return ccx_omegas(dir + "/" + job + ".dat");
}

/// One CalculiX session for the file: the mesh, the matrix run and two frequency runs.
struct CcxLink {
  import::BrickLink link{1.0, 0.03, 0.02, 20, 2, 2, 2.0e11, 0.3, 7800.0};  // b != h: no double frequencies
  std::string dir;
  int nodes = 0;
  std::vector<double> omega_rigid_tip, omega_free_tip;
  CcxLink() : dir(work_dir("calculix_link")) {
    nodes = import::write_brick_link_mesh(dir + "/link_mesh.inp", link);
    import::write_matrix_run(dir + "/link.inp", "link_mesh.inp");
    import::run_calculix(FLEXCOND_CCX, dir, "link");
    omega_rigid_tip = ccx_frequencies(dir, "link_rigid_tip", nodes, link.length, true);
    omega_free_tip = ccx_frequencies(dir, "link_free_tip", nodes, link.length, false);
  }
};
const CcxLink& ccx_link() {
  static const CcxLink run;
  return run;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

TEST_CASE("a CalculiX matrix run imports as a solid body: 3 DOFs a node, node sets, a free body") {
  const CcxLink& c = ccx_link();
  const import::FEPart part = import::read_calculix(c.dir + "/link");
  // 41 x 5 x 5 grid points with at most one odd index: 189 corners + 432 mid-edge nodes.
  CHECK(c.nodes == 621);
  CHECK(part.fe.num_nodes() == 621);
  CHECK(part.fe.num_dofs() == 3 * 621);
  for (int k = 0; k < part.fe.num_nodes(); ++k) REQUIRE(part.fe.dofs_at(k) == 3);
  CHECK(part.nodes_of("root").size() == 21);
  CHECK(part.nodes_of("TIP").size() == 21);
  for (int k : part.nodes_of("tip")) CHECK(part.fe.nodes[k].x() == doctest::Approx(1.0).epsilon(1e-15));
  CHECK_THROWS_WITH_AS(part.nodes_of("FLANGE"), doctest::Contains("no node set 'FLANGE' (sets: MID, ROOT, TIP)"),
                       std::invalid_argument);
  // A set may name a node twice (NSET= on *NODE and *NSET, overlapping GENERATE): it counts once.
  import::FEPart twice = part;
  twice.node_sets["TWICE"] = {1, 2, 1};
  CHECK(twice.nodes_of("twice").size() == 2);
  CHECK(part.undrawn_elements == 0);
  CHECK(part.cell_types.size() == 80);
}

TEST_CASE("mass, first moment and inertia of the imported body are the box's exactly") {
  // C3D20's consistent mass integrates rho x x^T exactly (27 Gauss points, x in the element
  // space): the rigid-body properties of the box to round-off.
  const CcxLink& c = ccx_link();
  const import::FEPart part = import::read_calculix(c.dir + "/link");
  const body::ReducedBody rb = reduction::reduced_body(part.fe, reduction::ModalBasis{}, {}, 0);
  const double L = c.link.length, b = c.link.width, h = c.link.height, m = c.link.rho * L * b * h;
  CHECK(rel(rb.mass, m) < 1e-12);
  CHECK(rel(rb.first_moment.x(), m * L / 2) < 1e-12);
  CHECK(std::abs(rb.first_moment.y()) < 1e-12 * m * L);
  CHECK(std::abs(rb.first_moment.z()) < 1e-12 * m * L);
  Matrix3d J = Matrix3d::Zero();  // about the origin (the root face's centre)
  J(0, 0) = m * (b * b + h * h) / 12;
  J(1, 1) = m * (L * L / 3 + h * h / 12);
  J(2, 2) = m * (L * L / 3 + b * b / 12);
  CHECK((rb.J0 - J).norm() < 1e-12 * J.norm());
}

TEST_CASE("ECB with interface points at the end faces: the clamped link's frequencies are ccx's") {
  const CcxLink& c = ccx_link();
  const import::FEPart part = import::read_calculix(c.dir + "/link");
  REQUIRE(c.omega_rigid_tip.size() >= 4);
  REQUIRE(c.omega_free_tip.size() >= 4);
  // Root clamped through a rigid root point (= the root face clamped, as ccx's *BOUNDARY), tip
  // face rigid as ccx's *RIGID BODY, the tip point the Craig-Bampton boundary.
  const std::vector<fem::InterfacePoint> points = {part.point("ROOT"), part.point("TIP")};
  reduction::ReductionSpec spec;
  spec.reference_node = 0;
  spec.boundary_nodes = {1};
  spec.kept_modes = 8;
  const reduction::ModalBasis ecb = reduction::reduce(part.fe, points, spec);
  REQUIRE(ecb.num_modes() == 14);
  for (int i = 0; i < 4; ++i) {
    MESSAGE("mode " << i + 1 << ": flexcond " << ecb.omega()[i] << " rad/s, ccx " << c.omega_rigid_tip[i]
                    << ", relative difference " << rel(ecb.omega()[i], c.omega_rigid_tip[i]));
    CHECK(rel(ecb.omega()[i], c.omega_rigid_tip[i]) <= 1e-4);
  }
  // The points sit at the face centres and carry the modes' motion of their faces.
  CHECK(ecb.points[1].position.isApprox(Vector3d(1.0, 0, 0), 1e-15));
  CHECK(ecb.points[0].rows.norm() == 0.0);  // the reference point is clamped

  // A distributing tip adds no stiffness: the exact clamped-free eigenvalues (normal modes of the
  // coupled coordinates) are ccx's with the tip face free, to its 7 printed digits.
  std::vector<fem::InterfacePoint> free_tip = {part.point("ROOT"), part.point("TIP", fem::Coupling::distributing)};
  reduction::ReductionSpec nspec;
  nspec.method = reduction::Method::normal_modes;
  nspec.reference_node = 0;
  nspec.kept_modes = 6;
  const reduction::ModalBasis nm = reduction::reduce(part.fe, free_tip, nspec);
  for (int i = 0; i < 4; ++i) CHECK(rel(nm.omega()[i], c.omega_free_tip[i]) <= 1e-6);
  // Its motion is the mean of its face's (equal weights, at the centroid): translations.
  const std::vector<int> tip = part.nodes_of("TIP");
  Eigen::Matrix<double, 3, Eigen::Dynamic> mean = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, nm.num_modes());
  for (int k : tip) mean += nm.Phi.middleRows(part.fe.first_dof(k), 3) / static_cast<double>(tip.size());
  CHECK((nm.points[1].rows.topRows<3>() - mean).norm() < 1e-12 * mean.norm());
  // ECB with the distributing tip as the boundary: ccx's free-tip frequencies to 1e-4.
  spec.kept_modes = 8;
  const reduction::ModalBasis ecb_free = reduction::reduce(part.fe, free_tip, spec);
  for (int i = 0; i < 4; ++i) CHECK(rel(ecb_free.omega()[i], c.omega_free_tip[i]) <= 1e-4);
}

TEST_CASE("CalculiX import names the file, the line and what is wrong") {
  const CcxLink& c = ccx_link();
  const std::string dir = work_dir("calculix_bad");
  const auto copy = [&](const std::string& ext) { fs::copy_file(c.dir + "/link." + ext, dir + "/bad." + ext, fs::copy_options::overwrite_existing); };
  fs::copy_file(c.dir + "/link_mesh.inp", dir + "/link_mesh.inp", fs::copy_options::overwrite_existing);
  for (const char* e : {"inp", "sti", "mas", "dof"}) copy(e);
  CHECK_NOTHROW(import::read_calculix(dir + "/bad"));
  {  // a damaged line of the stiffness file
    std::ofstream f(dir + "/bad.sti", std::ios::app);
    f << "12 7x 1.0\n";
  }
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/bad"), doctest::Contains("bad.sti:"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/bad"), doctest::Contains("column '7x' is not an integer"),
                       std::invalid_argument);
  copy("sti");
  {  // a lower-triangle entry
    std::ofstream f(dir + "/bad.mas", std::ios::app);
    f << "9 2 0.5\n";
  }
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/bad"), doctest::Contains("below the diagonal"), std::invalid_argument);
  copy("mas");
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/nothing"), doctest::Contains("cannot open"), std::invalid_argument);

  // The matrices of a clamped body (a matrix run with *BOUNDARY): not a free body.
  {
    std::ofstream f(dir + "/clamped.inp");
    f << "*INCLUDE, INPUT=link_mesh.inp\n*BOUNDARY\nROOT, 1, 3\n*STEP\n*FREQUENCY, SOLVER=MATRIXSTORAGE\n*END STEP\n";
  }
  import::run_calculix(FLEXCOND_CCX, dir, "clamped");
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/clamped"), doctest::Contains("not those of a free body"),
                       std::invalid_argument);
  // A node with some of its DOFs constrained.
  {
    std::ofstream f(dir + "/partial.inp");
    f << "*INCLUDE, INPUT=link_mesh.inp\n*BOUNDARY\n1, 1, 2\n*STEP\n*FREQUENCY, SOLVER=MATRIXSTORAGE\n*END STEP\n";
  }
  import::run_calculix(FLEXCOND_CCX, dir, "partial");
  CHECK_THROWS_WITH_AS(import::read_calculix(dir + "/partial"), doctest::Contains("node 1 has DOFs 3"),
                       std::invalid_argument);
}

TEST_CASE("input decks: *NODE with NSET, *NSET lists, GENERATE and set names, *INCLUDE, comments") {
  const std::string dir = work_dir("inp_syntax");
  {
    std::ofstream f(dir + "/nodes.inp");
    f << "** nodes of the part\n*node, nset=all\n1, 0, 0, 0\n2, 1.5\n3, 1, 2, 3\n10, 4, 5, 6\n";
  }
  {
    std::ofstream f(dir + "/deck.inp");
    f << "*HEADING\nsomething\n*INCLUDE, INPUT=nodes.inp\n*NSET, NSET=Gen, GENERATE\n1, 3\n"
      << "*NSET,NSET=both\nGEN, 10\n*ELEMENT, TYPE=C3D8\n1, 1, 2, 3, 10\n";
  }
  const import::InpMesh mesh = import::read_inp_mesh(dir + "/deck.inp");
  CHECK(mesh.nodes.size() == 4);
  CHECK(mesh.nodes.at(2).isApprox(Vector3d(1.5, 0, 0)));
  CHECK(mesh.nodes.at(10).isApprox(Vector3d(4, 5, 6)));
  CHECK(mesh.node_sets.at("ALL") == std::vector<int>{1, 2, 3, 10});
  CHECK(mesh.node_sets.at("GEN") == std::vector<int>{1, 2, 3});
  CHECK(mesh.node_sets.at("BOTH") == std::vector<int>{1, 2, 3, 10});
  {
    // A C3D20 over two lines with no trailing comma: one element, by its node count.
    std::ofstream f(dir + "/element.inp");
    f << "*ELEMENT, TYPE=C3D20, ELSET=E\n1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15\n16, 17, 18, 19, 20\n"
      << "2, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15,\n16, 17, 18, 19, 20\n";
  }
  const import::InpMesh elements = import::read_inp_mesh(dir + "/element.inp");
  REQUIRE(elements.elements.size() == 2);
  CHECK(elements.elements[0].nodes.size() == 20);
  CHECK(elements.elements[1].nodes.size() == 20);
  {
    std::ofstream f(dir + "/element_long.inp");
    f << "*ELEMENT, TYPE=C3D8\n1, 1, 2, 3, 4, 5, 6, 7, 8, 9\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/element_long.inp"),
                       doctest::Contains("element 1 of type C3D8 has 9 nodes, 8 expected"), std::invalid_argument);
  {
    std::ofstream f(dir + "/broken.inp");
    f << "*NODE\n1, 0, 0, 0\n2, 0, zero, 0\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/broken.inp"), doctest::Contains("broken.inp:3: coordinate 'zero'"),
                       std::invalid_argument);
  {
    std::ofstream f(dir + "/twice.inp");
    f << "*NODE\n1, 0, 0, 0\n1, 1, 0, 0\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/twice.inp"), doctest::Contains("twice.inp:3: node 1 is defined twice"),
                       std::invalid_argument);
  {
    std::ofstream f(dir + "/unknown_set.inp");
    f << "*NSET, NSET=A\nB\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/unknown_set.inp"), doctest::Contains("node set 'B' is not defined"),
                       std::invalid_argument);
  // A mistyped last label (found by fuzz_calculix: 26 s and gigabytes before the cap), a set
  // doubled into itself line by line, and many sets each under the cap: refused at the line that
  // would make the sets hold more than 10 million labels in all.
  {
    std::ofstream f(dir + "/huge_range.inp");
    f << "*NODE\n1, 0, 0, 0\n*NSET, NSET=ALL2, GENERATE\n1, 647619048\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/huge_range.inp"),
                       doctest::Contains("huge_range.inp:4: node set 'ALL2' would make the node sets hold more than 10000000 labels"),
                       std::invalid_argument);
  {
    std::ofstream f(dir + "/doubling.inp");
    f << "*NODE\n1, 0, 0, 0\n*NSET, NSET=A, GENERATE\n1, 1000000\n*NSET, NSET=A\n";
    for (int i = 0; i < 5; ++i) f << "A, A\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/doubling.inp"),
                       doctest::Contains("doubling.inp:7: node set 'A' would make the node sets hold more than 10000000 labels"),
                       std::invalid_argument);
  {
    std::ofstream f(dir + "/many_sets.inp");
    f << "*NODE\n1, 0, 0, 0\n";
    for (int i = 0; i < 3; ++i) f << "*NSET, NSET=S" << i << ", GENERATE\n1, 4000000\n";
  }
  CHECK_THROWS_WITH_AS(import::read_inp_mesh(dir + "/many_sets.inp"),
                       doctest::Contains("many_sets.inp:8: node set 'S2' would make the node sets hold more than"),
                       std::invalid_argument);
}

TEST_CASE("interface points refuse what they cannot define") {
  const CcxLink& c = ccx_link();
  const import::FEPart part = import::read_calculix(c.dir + "/link");
  const std::vector<int> tip = part.nodes_of("TIP");
  fem::InterfacePoint line{"line", {}, fem::Coupling::rigid, {}, {}};
  for (int k : tip)
    if (std::abs(part.fe.nodes[k].z()) < 1e-12 && std::abs(part.fe.nodes[k].y()) < 1e-12) line.nodes.push_back(k);
  REQUIRE(line.nodes.size() == 1);
  CHECK_THROWS_WITH_AS(reduction::couple(part.fe, {line}), doctest::Contains("do not fix the point's rotation"),
                       std::invalid_argument);
  fem::InterfacePoint a = part.point("TIP"), b = part.point("TIP");
  CHECK_THROWS_WITH_AS(reduction::couple(part.fe, {a, b}), doctest::Contains("is also in the set of point 0"),
                       std::invalid_argument);
  fem::InterfacePoint w = part.point("TIP", fem::Coupling::distributing);
  w.weights.assign(tip.size(), 1.0);
  w.weights[3] = -1.0;
  CHECK_THROWS_WITH_AS(reduction::couple(part.fe, {w}), doctest::Contains("weights must be finite and > 0"),
                       std::invalid_argument);
  reduction::ReductionSpec spec;
  spec.reference_node = 0;
  spec.boundary_nodes = {0};
  CHECK_THROWS_WITH_AS(reduction::reduce(part.fe, {part.point("ROOT")}, spec),
                       doctest::Contains("is also the reference point"), std::invalid_argument);
  spec.reference_node = 2;
  CHECK_THROWS_WITH_AS(reduction::reduce(part.fe, {part.point("ROOT")}, spec),
                       doctest::Contains("reference point 2 is not one of the 1 interface points"), std::invalid_argument);
}

TEST_CASE("the solid link's pendulum next to the beam link's of the same section") {
  // The beam link of the examples (1 m, 0.02 x 0.02 m steel, 20 Euler-Bernoulli elements with
  // rotary inertia) and the same link as 20 x 2 x 2 C3D20 solids, both 8 modes (6 fixed-interface
  // ECB modes and the tip point's 6 static modes, the lowest 8 kept), released horizontally.
  const std::string dir = work_dir("calculix_square");
  const import::BrickLink solid{1.0, 0.02, 0.02, 20, 2, 2, 2.0e11, 0.3, 7800.0};
  import::write_brick_link_mesh(dir + "/link_mesh.inp", solid);
  import::write_matrix_run(dir + "/link.inp", "link_mesh.inp");
  import::run_calculix(FLEXCOND_CCX, dir, "link");
  const import::FEPart part = import::read_calculix(dir + "/link");
  reduction::ReductionSpec spec;
  spec.reference_node = 0;
  spec.boundary_nodes = {1};
  spec.kept_modes = 6;
  const reduction::ModalBasis basis = reduction::reduce(part.fe, {part.point("ROOT"), part.point("TIP")}, spec);
  const body::FlexibleBodyModel<8, double> solid_link = reduction::make_body_model<8>(
      part.fe, basis, {reduction::AttachmentSpec::at_point(0), reduction::AttachmentSpec::at_point(1)});
  const body::FlexibleBodyModel<8, double> beam_link = scenes::make_link<8>(scenes::LinkSpec{});

  // The same mass (the box and the beam integrate rho A exactly).
  CHECK(rel(solid_link.mass, beam_link.mass) < 1e-12);
  // First bending frequency (root clamped, tip free but rigid): the solid is 0.42 % stiffer than
  // the Euler-Bernoulli beam (103.21 against 102.78 rad/s, the analytic 102.79). ccx runs of the
  // same link split it: 40 x 4 x 4 elements give +0.19 % (so +0.23 % is this mesh's
  // discretisation), and with nu = 0 -0.02 % (so +0.20 % is the clamped root face stopping the
  // Poisson contraction, a 3D effect a beam has not; shear and rotary inertia are of order
  // (h/L)^2 = 4e-4 and soften).
  const double w_solid = std::sqrt(solid_link.omega2[0]), w_beam = std::sqrt(beam_link.omega2[0]);
  MESSAGE("first frequency: solid " << w_solid << " rad/s, beam " << w_beam << " rad/s, ratio - 1 = " << w_solid / w_beam - 1);
  CHECK(w_solid / w_beam - 1 > 0.0);
  CHECK(w_solid / w_beam - 1 < 6e-3);

  const auto run = [](const body::FlexibleBodyModel<8, double>& link) {
    const auto scene = scenes::make_pendulum_chain<1, 8>(link);
    using SceneT = std::decay_t<decltype(scene)>;
    system::SceneData<SceneT> data(scene);
    system::State s = scenes::chain_initial_state(scene);
    integrators::GeneralizedAlpha<SceneT> ga(scene);
    std::vector<Vector3d> tip;
    for (int i = 0; i < 1000; ++i) {
      REQUIRE(ga.step(scene, data, s, 1e-3).status == Status::ok);
      if ((i + 1) % 100 == 0) tip.push_back(system::read_node<0>(scene, s, ga.accelerations_at_end(), 1).position);
    }
    return tip;
  };
  const std::vector<Vector3d> a = run(solid_link), b = run(beam_link);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
  // The swing is rigid-body dominated (same mass and inertia) and the link barely bends at 1 g:
  // 1.3e-6 m measured; bound 1e-5 m.
  MESSAGE("tip difference over 1 s, every 0.1 s: max " << worst << " m");
  CHECK(worst < 1e-5);
}
