// What a person looks at: the visual part of an imported solid link (every FE node with its mode
// shapes) shipped as a file, a chain drawn as a VTK series and read back by a real reader
// (meshio), sensor channels as CSV.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "flexcond/import/calculix.hpp"
#include "flexcond/import/calculix_deck.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/output/csv.hpp"
#include "flexcond/output/visual_file.hpp"
#include "flexcond/output/vtk.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/reduction/modal_basis.hpp"
#include "flexcond/reduction/visual_export.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/sensors.hpp"
#include "support/work_dir.hpp"

using namespace flexcond;

namespace {
struct SolidLink {
  import::FEPart part;
  reduction::ModalBasis basis;
  body::FlexibleBodyModel<8, double> model;
  output::VisualMesh visual;
};

/// The 1 m, 0.02 x 0.02 m steel link as 10 x 2 x 2 C3D20 solids, 8 modes.
const SolidLink& solid_link() {
  static const SolidLink s = [] {
    const std::string dir = test::work_dir("vtk_link");
    import::write_brick_link_mesh(dir + "/link_mesh.inp", {1.0, 0.02, 0.02, 10, 2, 2, 2.0e11, 0.3, 7800.0});
    import::write_matrix_run(dir + "/link.inp", "link_mesh.inp");
    import::run_calculix(FLEXCOND_CCX, dir, "link");
    SolidLink out;
    out.part = import::read_calculix(dir + "/link");
    reduction::ReductionSpec spec;
    spec.boundary_nodes = {1};
    spec.kept_modes = 6;
    out.basis = reduction::reduce(out.part.fe, {out.part.point("ROOT"), out.part.point("TIP")}, spec);
    out.model = reduction::make_body_model<8>(out.part.fe, out.basis,
                                             {reduction::AttachmentSpec::at_point(0), reduction::AttachmentSpec::at_point(1)});
    out.visual = reduction::visual_mesh(out.part.fe, out.basis, 8, out.part.cell_types, out.part.cell_nodes);
    return out;
  }();
  return s;
}

std::string run_command(const std::string& cmd) {
  std::string out;
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE_MESSAGE(p, "cannot run " << cmd);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = pclose(p);
  REQUIRE_MESSAGE(rc == 0, cmd << " failed:\n" << out);
  return out;
}
}  // namespace

TEST_CASE("the visual part: every FE node and cell of the deck, shipped as a file bit for bit") {
  const SolidLink& s = solid_link();
  CHECK(s.visual.num_nodes() == s.part.fe.num_nodes());
  CHECK(s.visual.num_cells() == 40);
  CHECK(s.part.undrawn_elements == 0);
  CHECK(s.visual.cell_types[0] == static_cast<std::uint8_t>(output::CellType::quadratic_hexahedron));
  // The mode shapes at every node are the basis' translation rows (u = T q spread to the set).
  for (int k = 0; k < s.part.fe.num_nodes(); ++k)
    REQUIRE((s.visual.modes.middleRows<3>(3 * k) - s.basis.Phi.block(s.part.fe.first_dof(k), 0, 3, 8)).norm() == 0.0);

  const std::string path = test::work_dir("vtk_link") + "/link.fcvis";
  reduction::save_visual_file(path, s.visual);
  output::VisualMesh back;
  const body::BodyFileStatus st = output::load_visual_file(path.c_str(), back);
  REQUIRE_MESSAGE(st.ok, st.message);
  CHECK(back.nodes == s.visual.nodes);
  CHECK(back.modes == s.visual.modes);
  CHECK(back.cell_types == s.visual.cell_types);
  CHECK(back.cell_nodes == s.visual.cell_nodes);
  // One digit changed: the checksum says so, and the mesh passed in stays as it was.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = text.find("modes\n") + 6;
  text[text.find('1', at)] = '3';
  std::ofstream(path + ".bad") << text;
  const body::BodyFileStatus bad = output::load_visual_file((path + ".bad").c_str(), back);
  CHECK_FALSE(bad.ok);
  CHECK(std::string(bad.message).find("checksum mismatch") != std::string::npos);
  CHECK(back.modes == s.visual.modes);
  // A damaged size is refused before anything is allocated.
  std::string huge = text;
  huge.replace(huge.find("nodes "), huge.find('\n', huge.find("nodes ")) - huge.find("nodes "), "nodes 99999999");
  std::ofstream(path + ".huge") << huge;
  const body::BodyFileStatus too_big = output::load_visual_file((path + ".huge").c_str(), back);
  CHECK(std::string(too_big.message).find("sizes larger than the file can hold") != std::string::npos);
  CHECK(back.modes == s.visual.modes);
  const body::BodyFileStatus missing = output::load_visual_file((path + ".none").c_str(), back);
  CHECK(std::string(missing.message).find("cannot open visual file") != std::string::npos);
}

TEST_CASE("a chain of two solid links as a VTK series, read back by meshio") {
  const SolidLink& s = solid_link();
  const auto scene = scenes::make_pendulum_chain<2, 8>(s.model);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State st = scenes::chain_initial_state(scene);
  integrators::GeneralizedAlpha<SceneT> ga(scene);
  const std::string dir = test::work_dir("vtk_chain");
  output::VtkSeries<SceneT> vtk(dir, "chain", {&s.visual, &s.visual});
  REQUIRE(vtk.write(st, 0.0));
  for (int i = 1; i <= 300; ++i) {
    REQUIRE(ga.step(scene, data, st, 1e-3).status == Status::ok);
    if (i % 100 == 0) REQUIRE_MESSAGE(vtk.write(st, i * 1e-3), vtk.message());
  }
  CHECK(vtk.frames() == 4);

  // Body 1's node at the middle of its tip face, and a corner node of its root face.
  const std::vector<int> tip = s.part.nodes_of("TIP");
  int centre = -1;
  for (int k : tip)
    if (s.part.fe.nodes[k].tail<2>().norm() < 1e-12) centre = k;
  REQUIRE(centre >= 0);
  const int corner = s.part.nodes_of("ROOT").front();
  const int n = s.visual.num_nodes();
  const std::string out = run_command("/usr/bin/python3 " FLEXCOND_SOURCE_DIR "/tests/tools/read_vtk_series.py " +
                                      vtk.pvd_path() + " " + std::to_string(n + centre) + " " + std::to_string(n + corner));
  MESSAGE(out);
  CHECK(out.find("frames 4") != std::string::npos);
  CHECK(out.find("frame 0.29999999999999999 chain_000003.vtu") != std::string::npos);
  CHECK(out.find("points " + std::to_string(2 * n)) != std::string::npos);
  CHECK(out.find("cells hexahedron20 80") != std::string::npos);

  std::map<int, std::pair<Vector3d, Vector3d>> read;  // node -> position, elastic displacement
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream l(line);
    std::string key;
    int node;
    Vector3d x, u;
    if (l >> key >> node >> x[0] >> x[1] >> x[2] >> u[0] >> u[1] >> u[2] && key == "node") read[node] = {x, u};
  }
  REQUIRE(read.size() == 2);
  // Against the state by another path: body 1's frame and modal coordinates with the basis' rows.
  const Matrix3d A = st.rotation(1).toRotationMatrix();
  const Eigen::Matrix<double, 8, 1> a = st.modes<1>();
  for (int k : {centre, corner}) {
    const Vector3d e = A * (s.basis.Phi.block(s.part.fe.first_dof(k), 0, 3, 8) * a);
    const Vector3d x = st.position(1) + A * s.part.fe.nodes[k] + e;
    CHECK((read[n + k].first - x).norm() < 1e-12);
    CHECK((read[n + k].second - e).norm() < 1e-15 + 1e-12 * e.norm());
  }
  // The tip face is rigid with the tip point: its centre node is where the runtime puts node 1.
  const Vector3d tip_point = system::read_node<1>(scene, st, ga.accelerations_at_end(), 1).position;
  CHECK((read[n + centre].first - tip_point).norm() < 1e-12);
  // Positions need no accelerations: the same reading, its acceleration NaN.
  const system::NodeReading<double> kinematic = system::read_node<1>(scene, st, 1);
  CHECK(kinematic.position == tip_point);
  CHECK(std::isnan(kinematic.acceleration.x()));
  CHECK(a.norm() > 0.0);
}

TEST_CASE("sensor channels as CSV") {
  const std::string path = test::work_dir("csv") + "/tip.csv";
  {
    output::CsvWriter csv(path, {"t", "tip_x", "tip_y"});
    REQUIRE(csv.ok());
    CHECK(csv.row({0.0, 1.0, -0.5}));
    CHECK(csv.row({1e-3, 0.1 + 0.2, 1.0 / 3.0}));
    CHECK_FALSE(csv.row({1.0}));
    CHECK(csv.message() == "a row of 1 values for 3 columns");
  }
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "t,tip_x,tip_y\n0,1,-0.5\n0.001,0.30000000000000004,0.33333333333333331\n");
  output::CsvWriter nowhere("/nonexistent/dir/x.csv", {"t"});
  CHECK_FALSE(nowhere.ok());
  CHECK(nowhere.message() == "cannot write /nonexistent/dir/x.csv");
}
