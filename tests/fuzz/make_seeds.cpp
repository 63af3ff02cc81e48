// Writes the fuzz targets' seed corpus (tests/fuzz/corpus): a free three-node beam (two elements of
// the examples' link, 6 DOFs a node) as a CalculiX matrix run and as Matrix Market files, and the
// two-mode body file of a four-element link. Run once when a format changes:
//   cmake --build build/test --target flexcond_fuzz_seeds && build/test/tests/flexcond_fuzz_seeds tests/fuzz/corpus
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "flexcond/reduction/body_export.hpp"
#include "flexcond/scenes/flexible_link.hpp"
#include "flexcond/scenes/link_spec.hpp"

using namespace flexcond;

namespace {

/// Upper triangle, 1-based "row col value" lines, 17 digits (ccx's matrix-storage output).
std::string ccx_matrix(const fem::SparseMatrix& A) {
  std::ostringstream o;
  o.precision(17);
  for (int k = 0; k < A.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() <= it.col()) o << it.row() + 1 << " " << it.col() + 1 << " " << it.value() << "\n";
  return o.str();
}

std::string market(const fem::SparseMatrix& A) {
  std::ostringstream o;
  o.precision(17);
  long nnz = 0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it) nnz += it.row() >= it.col();
  o << "%%MatrixMarket matrix coordinate real symmetric\n" << A.rows() << " " << A.cols() << " " << nnz << "\n";
  for (int k = 0; k < A.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() >= it.col()) o << it.row() + 1 << " " << it.col() + 1 << " " << it.value() << "\n";
  return o.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <corpus directory>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  scenes::LinkSpec spec;
  spec.elements = 2;
  const fem::FEModel fe = scenes::detail::link_fe(spec);
  const std::string sep = "=====\n";

  std::ostringstream inp, nodes, dofs;
  inp.precision(17);
  nodes.precision(17);
  inp << "** a free three-node beam\n*NODE, NSET=NALL\n";
  for (int k = 0; k < fe.num_nodes(); ++k) {
    inp << k + 1 << ", " << fe.nodes[k].x() << ", " << fe.nodes[k].y() << ", " << fe.nodes[k].z() << "\n";
    nodes << k + 1 << " " << fe.nodes[k].x() << " " << fe.nodes[k].y() << " " << fe.nodes[k].z() << "\n";
  }
  inp << "*NSET, NSET=ROOT\n1\n*NSET, NSET=ENDS\n1, 3\n*NSET, NSET=ALL2, GENERATE\n1, 3, 1\n"
      << "*ELEMENT, TYPE=B31, ELSET=BEAM\n1, 1, 2\n2, 2, 3\n";
  for (int k = 0; k < fe.num_nodes(); ++k)
    for (int d = 1; d <= 6; ++d) dofs << k + 1 << "." << d << "\n";
  write(dir + "/calculix/beam", inp.str() + sep + dofs.str() + sep + ccx_matrix(fe.K) + sep + ccx_matrix(fe.M));
  write(dir + "/matrix_market/beam", market(fe.K) + sep + market(fe.M) + sep + nodes.str() + sep + dofs.str());

  scenes::LinkSpec link;
  link.elements = 4;
  reduction::save_body_file(dir + "/body_file/link_2_modes.fcbody", reduction::to_reduced_body(scenes::make_link<2>(link)));
  std::printf("seeds written to %s\n", dir.c_str());
  return 0;
}
