#pragma once
// Matrix Market import, for FE codes that export coordinate matrices: K and M as
// "%%MatrixMarket matrix coordinate real symmetric|general" (symmetric storage is mirrored;
// general storage must hold a symmetric matrix), a node table ("label x y z" a line) and a DOF
// map (one "node.dof" or "node dof" a matrix row, DOF 1..6).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <map>
#include <string>
#include <vector>

#include "flexcond/import/fe_part.hpp"

namespace flexcond::import {

struct MatrixMarketFiles {
  std::string stiffness, mass, nodes, dof_map;
  std::map<std::string, std::vector<int>> node_sets;  ///< optional: name -> labels
};

FEPart read_matrix_market(const MatrixMarketFiles& files);

/// Writes a symmetric matrix as Matrix Market symmetric coordinate (lower triangle, 17 digits).
void write_matrix_market(const std::string& path, const fem::SparseMatrix& A);

}  // namespace flexcond::import
