#pragma once
// CalculiX import. `*FREQUENCY, SOLVER=MATRIXSTORAGE` makes ccx write job.sti and job.mas (the
// upper triangle, one "row col value" a line, 1-based) and job.dof (one "node.dof" a row); the
// node coordinates and node sets come from the input deck (*NODE, *NSET, *INCLUDE). Run it on the
// free body: no *BOUNDARY, no couplings (interface points add those here).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <map>
#include <string>
#include <vector>

#include "flexcond/import/fe_part.hpp"

namespace flexcond::import {

/// An element of a deck: its upper-case type (C3D20R, S4, B31, ...) and node labels.
struct InpElement {
  int label = 0;
  std::string type;
  std::vector<int> nodes;
};

/// Nodes, node sets and elements of an Abaqus/CalculiX input deck.
struct InpMesh {
  std::map<int, Vector3d> nodes;                      ///< label -> coordinates
  std::map<std::string, std::vector<int>> node_sets;  ///< upper-case name -> labels
  std::vector<InpElement> elements;                   ///< for drawing only
};

/// Reads *NODE (with NSET=), *NSET (lists of labels and set names, GENERATE), *ELEMENT and
/// *INCLUDE, skipping every other keyword. Errors name the file and line.
InpMesh read_inp_mesh(const std::string& path);

/// The body of a CalculiX matrix run: `job`.inp (or `inp` when given), `job`.sti, .mas, .dof.
/// The deck's elements become the part's cells (for drawing) where VTK has the type: C3D4,
/// C3D10, C3D8, C3D20, S3, S4, S6, S8, B31, B32, T3D2 and their R, I, H, M variants.
FEPart read_calculix(const std::string& job, const std::string& inp = "");

}  // namespace flexcond::import
