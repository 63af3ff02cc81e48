// Matrix Market import: the beam link's FE model written out and read back (6 DOFs a node),
// reduced through interface points, against the built-in beam path; and the files it refuses.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/work_dir.hpp"
#include "flexcond/import/matrix_market.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/reduction/modal_basis.hpp"
#include "flexcond/scenes/flexible_link.hpp"

using namespace flexcond;

namespace {
namespace fs = std::filesystem;

using test::work_dir;

/// The beam link as an FE code would export it: labels 101, 102, ..., rows in reverse node order.
import::MatrixMarketFiles write_beam(const std::string& dir, const fem::FEModel& fe) {
  import::MatrixMarketFiles files{dir + "/K.mtx", dir + "/M.mtx", dir + "/nodes.txt", dir + "/dofs.txt", {}};
  const int n = fe.num_dofs();
  Eigen::VectorXi order(n);  // file row i holds flexcond DOF order[i]
  for (int k = 0, i = 0; k < fe.num_nodes(); ++k)
    for (int d = 0; d < 6; ++d) order[i++] = 6 * (fe.num_nodes() - 1 - k) + d;
  Eigen::VectorXi to_file(n);
  for (int i = 0; i < n; ++i) to_file[order[i]] = i;
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P(to_file);
  import::write_matrix_market(files.stiffness, P * fe.K * P.transpose());
  import::write_matrix_market(files.mass, P * fe.M * P.transpose());
  std::ofstream nodes(files.nodes), dofs(files.dof_map);
  nodes << "# label x y z\n";
  for (int k = 0; k < fe.num_nodes(); ++k)
    nodes << 101 + k << " " << fe.nodes[k].x() << " " << fe.nodes[k].y() << " " << fe.nodes[k].z() << "\n";
  for (int i = 0; i < n; ++i) dofs << 101 + order[i] / 6 << "." << order[i] % 6 + 1 << "\n";
  files.node_sets = {{"root", {101}}, {"tip", {101 + fe.num_nodes() - 1}}};
  return files;
}
}  // namespace

TEST_CASE("Matrix Market: the beam link round-trips and reduces as the built-in beam path") {
  const scenes::LinkSpec spec{};
  const fem::FEModel fe = scenes::detail::link_fe(spec);
  const import::FEPart part = import::read_matrix_market(write_beam(work_dir("mm_beam"), fe));
  REQUIRE(part.fe.num_nodes() == fe.num_nodes());
  for (int k = 0; k < fe.num_nodes(); ++k) REQUIRE(part.fe.dofs_at(k) == 6);
  // 17 significant digits: the same doubles.
  CHECK((part.fe.K - fe.K).norm() == 0.0);
  CHECK((part.fe.M - fe.M).norm() == 0.0);
  CHECK(part.labels.front() == 101);

  // Rigid single-node points at the root and the tip are the beam path's reference and boundary.
  const reduction::ModalBasis direct = scenes::detail::link_basis(spec, fe, 8);
  reduction::ReductionSpec rs;
  rs.reference_node = 0;
  rs.boundary_nodes = {1};
  rs.kept_modes = 6;
  const reduction::ModalBasis via_points = reduction::reduce(part.fe, {part.point("root"), part.point("tip")}, rs);
  REQUIRE(via_points.num_modes() == direct.num_modes());
  CHECK((via_points.omega2 - direct.omega2).norm() <= 1e-12 * direct.omega2.norm());
  CHECK((via_points.Phi - direct.Phi).norm() <= 1e-10 * direct.Phi.norm());
  const body::ReducedBody a = reduction::reduced_body(part.fe, via_points,
                                                      {reduction::AttachmentSpec::at_point(0), reduction::AttachmentSpec::at_point(1)}, 8);
  const body::ReducedBody b = scenes::reduce_link(spec, 8);
  CHECK(std::abs(a.mass - b.mass) <= 1e-14 * b.mass);
  CHECK((a.J0 - b.J0).norm() <= 1e-12 * b.J0.norm());
  CHECK((a.nodes[1].Phi - b.nodes[1].Phi).norm() <= 1e-10 * b.nodes[1].Phi.norm());
  CHECK((a.nodes[1].Psi - b.nodes[1].Psi).norm() <= 1e-10 * b.nodes[1].Psi.norm());
  CHECK(a.nodes[1].s.isApprox(b.nodes[1].s, 1e-15));
}

TEST_CASE("Matrix Market: storage, sizes and DOF maps it refuses, by file and line") {
  const std::string dir = work_dir("mm_bad");
  const fem::FEModel fe = scenes::detail::link_fe(scenes::LinkSpec{1.0, 2});
  import::MatrixMarketFiles files = write_beam(dir, fe);
  CHECK_NOTHROW(import::read_matrix_market(files));
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  // General storage of both triangles is accepted; of one triangle it is refused, with the hint.
  {
    std::ofstream f(dir + "/general.mtx");
    f << "%%MatrixMarket matrix coordinate real general\n" << fe.num_dofs() << " " << fe.num_dofs() << " "
      << fe.K.nonZeros() << "\n";
    for (int k = 0; k < fe.K.outerSize(); ++k)
      for (fem::SparseMatrix::InnerIterator it(fe.K, k); it; ++it)
        f << it.row() + 1 << " " << it.col() + 1 << " " << it.value() << "\n";
  }
  import::MatrixMarketFiles g = files;
  g.stiffness = dir + "/general.mtx";
  {
    // Same node order as the file's rows: the reverse of write_beam's, so give it its own map.
    std::ofstream d(dir + "/dofs_forward.txt");
    for (int i = 0; i < fe.num_dofs(); ++i) d << 101 + i / 6 << " " << i % 6 + 1 << "\n";
    g.dof_map = dir + "/dofs_forward.txt";
    import::write_matrix_market(dir + "/M_forward.mtx", fe.M);
    g.mass = dir + "/M_forward.mtx";
  }
  CHECK_NOTHROW(import::read_matrix_market(g));
  {
    std::ifstream in(dir + "/K.mtx");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    text.replace(text.find("symmetric"), 9, "general");
    g.stiffness = write(("one_triangle.mtx"), text);
    g.dof_map = files.dof_map;
    g.mass = files.mass;
  }
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g),
                       doctest::Contains("one_triangle.mtx: 'general' storage of a matrix that is not symmetric"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("must say 'symmetric'"), std::invalid_argument);

  g = files;
  g.stiffness = write("short.mtx", "%%MatrixMarket matrix coordinate real symmetric\n% comment\n18 18 2\n1 1 1.0\n2 x 1\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("short.mtx:5: column 'x' is not an integer"),
                       std::invalid_argument);
  g.stiffness = write("array.mtx", "%%MatrixMarket matrix array real general\n18 18\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("array.mtx:1: 'ARRAY' storage"),
                       std::invalid_argument);
  g.stiffness = write("count.mtx", "%%MatrixMarket matrix coordinate real symmetric\n18 18 3\n1 1 1.0\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("1 entries, the size line gives 3"),
                       std::invalid_argument);
  // The fuzzer's find: an entry count beyond what the matrix holds, refused before it sizes
  // anything (it reserved 13 GB).
  g.stiffness = write("huge_count.mtx", "%%MatrixMarket matrix coordinate real symmetric\n18 18 400000007\n1 1 1.0\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g),
                       doctest::Contains("huge_count.mtx:2: 400000007 entries: a 18x18 symmetric matrix holds at most 171"),
                       std::invalid_argument);
  g.stiffness = write("twice.mtx", "%%MatrixMarket matrix coordinate real symmetric\n18 18 2\n2 1 1.0\n1 2 1.0\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("an entry is given twice (symmetric storage"),
                       std::invalid_argument);
  // A DOF map that leaves out a rotation of the last node.
  g = files;
  {
    std::ifstream in(files.dof_map);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    g.dof_map = write("dofs_short.txt", text.substr(0, text.rfind('\n', text.size() - 2) + 1));
  }
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("but the DOF map has 17 rows"),
                       std::invalid_argument);
  g.dof_map = write("dofs_unknown.txt", "999.1\n");
  CHECK_THROWS_WITH_AS(import::read_matrix_market(g), doctest::Contains("dofs_unknown.txt:1: node 999 is not in the node table"),
                       std::invalid_argument);
}
