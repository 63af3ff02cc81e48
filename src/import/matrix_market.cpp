// Matrix Market import (declared in flexcond/import/matrix_market.hpp).
#include "flexcond/import/matrix_market.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "line_reader.hpp"

namespace flexcond::import {

namespace {
using detail::LineReader;

fem::SparseMatrix read_market(const std::string& path) {
  LineReader r(path);
  std::string line;
  if (!r.next(line)) r.fail("empty file");
  const std::vector<std::string> h = detail::fields(detail::upper(line), false);
  if (h.size() != 5 || h[0] != "%%MATRIXMARKET" || h[1] != "MATRIX")
    r.fail("not a Matrix Market file (the first line must be '%%MatrixMarket matrix coordinate real symmetric|general')");
  if (h[2] != "COORDINATE") r.fail("'" + h[2] + "' storage: only coordinate matrices are read");
  if (h[3] != "REAL" && h[3] != "INTEGER") r.fail("'" + h[3] + "' entries: only real matrices are read");
  if (h[4] != "SYMMETRIC" && h[4] != "GENERAL") r.fail("'" + h[4] + "' symmetry: symmetric or general");
  const bool symmetric = h[4] == "SYMMETRIC";
  int rows = -1, cols = -1, nnz = -1, read = 0;
  std::vector<Eigen::Triplet<double>> t;
  while (r.next(line)) {
    if (line.empty() || line[0] == '%') continue;
    const std::vector<std::string> f = detail::fields(line, false);
    if (f.empty()) continue;
    if (rows < 0) {
      if (f.size() != 3) r.fail("the size line is 'rows cols entries'");
      rows = detail::to_int(r, f[0], "rows");
      cols = detail::to_int(r, f[1], "columns");
      nnz = detail::to_int(r, f[2], "entries");
      if (rows <= 0 || cols <= 0 || nnz < 0) r.fail("sizes must be positive");
      if (rows != cols) r.fail("the matrix is " + f[0] + "x" + f[1] + ", not square");
      // The size line is the file's word, not a fact: check it against the matrix before it
      // sizes anything (a fuzzed "18 18 400000007" asked for 13 GB), and reserve what entries
      // the file is likely to hold, growing from there.
      const long long most = symmetric ? static_cast<long long>(rows) * (rows + 1) / 2 : static_cast<long long>(rows) * cols;
      if (nnz > most)
        r.fail(f[2] + " entries: a " + f[0] + "x" + f[1] + (symmetric ? " symmetric" : "") + " matrix holds at most " +
               std::to_string(most));
      t.reserve(static_cast<std::size_t>(std::min(symmetric ? 2 * static_cast<long long>(nnz) : nnz, 1LL << 20)));
      continue;
    }
    if (f.size() != 3) r.fail("an entry line is 'row col value'");
    const int i = detail::to_int(r, f[0], "row"), j = detail::to_int(r, f[1], "column");
    const double v = detail::to_double(r, f[2], "value");
    if (i < 1 || j < 1 || i > rows || j > cols) r.fail("entry (" + f[0] + ", " + f[1] + ") is outside the matrix");
    if (++read > nnz) r.fail("more entries than the " + std::to_string(nnz) + " the size line gives");
    t.emplace_back(i - 1, j - 1, v);
    if (symmetric && i != j) t.emplace_back(j - 1, i - 1, v);
  }
  if (rows < 0) r.fail("no size line");
  if (read != nnz) r.fail(std::to_string(read) + " entries, the size line gives " + std::to_string(nnz));
  fem::SparseMatrix A(rows, cols);
  bool repeated = false;
  A.setFromTriplets(t.begin(), t.end(), [&repeated](double a, double b) {
    repeated = true;
    return a + b;
  });
  if (repeated)
    throw std::invalid_argument("flexcond: " + path + ": an entry is given twice" +
                                (symmetric ? std::string(" (symmetric storage holds one triangle)") : std::string()));
  if (!symmetric) {
    // General storage of a symmetric matrix: name the likely mistake, one triangle stored.
    const fem::SparseMatrix diff = A - fem::SparseMatrix(A.transpose());
    double amax = 0.0, dmax = 0.0;
    for (int k = 0; k < A.outerSize(); ++k)
      for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it) amax = std::max(amax, std::abs(it.value()));
    for (int k = 0; k < diff.outerSize(); ++k)
      for (fem::SparseMatrix::InnerIterator it(diff, k); it; ++it) dmax = std::max(dmax, std::abs(it.value()));
    if (dmax > 1e-12 * amax)
      throw std::invalid_argument("flexcond: " + path +
                                  ": 'general' storage of a matrix that is not symmetric (max |A - A^T| / max |A| = " +
                                  std::to_string(dmax / amax) +
                                  "); a file that stores one triangle must say 'symmetric' in its header");
  }
  return A;
}
}  // namespace

FEPart read_matrix_market(const MatrixMarketFiles& files) {
  std::map<int, Vector3d> coordinates;
  {
    LineReader r(files.nodes);
    std::string line;
    while (r.next(line)) {
      if (line.empty() || line[0] == '#' || line[0] == '%') continue;
      const std::vector<std::string> f = detail::fields(line, true);
      if (f.empty()) continue;
      if (f.size() != 4) r.fail("a node line is 'label x y z'");
      const int label = detail::to_int(r, f[0], "node label");
      const Vector3d x(detail::to_double(r, f[1], "x"), detail::to_double(r, f[2], "y"), detail::to_double(r, f[3], "z"));
      if (!coordinates.emplace(label, x).second) r.fail("node " + f[0] + " is listed twice");
    }
  }
  std::vector<std::pair<int, int>> rows;
  {
    LineReader r(files.dof_map);
    std::string line;
    while (r.next(line)) {
      if (line.empty() || line[0] == '#' || line[0] == '%') continue;
      std::vector<std::string> f = detail::fields(line, true);
      if (f.size() == 1 && f[0].find('.') != std::string::npos) {
        const auto dot = f[0].find('.');
        f = {f[0].substr(0, dot), f[0].substr(dot + 1)};
      }
      if (f.size() != 2) r.fail("a DOF map line is 'node.dof' or 'node dof'");
      const int node = detail::to_int(r, f[0], "node"), dof = detail::to_int(r, f[1], "DOF");
      if (!coordinates.count(node)) r.fail("node " + f[0] + " is not in the node table " + files.nodes);
      rows.emplace_back(node, dof);
    }
  }
  const fem::SparseMatrix K = read_market(files.stiffness), M = read_market(files.mass);
  std::map<std::string, std::vector<int>> sets;
  for (const auto& [name, labels] : files.node_sets) sets[detail::upper(name)] = labels;
  return make_part(M, K, rows, coordinates, std::move(sets), files.stiffness + ", " + files.mass);
}

void write_matrix_market(const std::string& path, const fem::SparseMatrix& A) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::invalid_argument("flexcond: cannot write '" + path + "'");
  long nnz = 0;
  for (int k = 0; k < A.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it) nnz += it.row() >= it.col();
  std::fprintf(f, "%%%%MatrixMarket matrix coordinate real symmetric\n%ld %ld %ld\n", static_cast<long>(A.rows()),
               static_cast<long>(A.cols()), nnz);
  for (int k = 0; k < A.outerSize(); ++k)
    for (fem::SparseMatrix::InnerIterator it(A, k); it; ++it)
      if (it.row() >= it.col())
        std::fprintf(f, "%ld %ld %.17g\n", static_cast<long>(it.row()) + 1, static_cast<long>(it.col()) + 1, it.value());
  if (std::fclose(f) != 0) throw std::invalid_argument("flexcond: writing '" + path + "' failed");
}

}  // namespace flexcond::import
