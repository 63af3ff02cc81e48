#pragma once
// Input decks for CalculiX: a structured 20-node brick (C3D20) mesh of a prismatic link and the
// matrix run flexcond imports (import/calculix.hpp). Used by the solid-link example and the
// suite's round trip; a template for a user's own deck.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <string>

namespace flexcond::import {

/// A link along x from 0 to length, section width (y) x height (z) centred on the x axis.
struct BrickLink {
  double length = 1.0, width = 0.02, height = 0.02;
  int nx = 20, ny = 2, nz = 2;  ///< elements along x, y, z
  double E = 2.0e11, nu = 0.3, rho = 7800.0;
};

/// *NODE, *ELEMENT (C3D20, ELSET=EALL), *MATERIAL and *SOLID SECTION, and the node sets of the
/// faces ROOT (x = 0), TIP (x = length) and MID (the section at the node plane nearest
/// length / 2). Returns the number of nodes.
int write_brick_link_mesh(const std::string& path, const BrickLink& link);

/// A deck that *INCLUDEs `mesh` and asks for the free body's matrices (job.sti, .mas, .dof).
void write_matrix_run(const std::string& path, const std::string& mesh);

/// Runs `ccx -i job` in `dir` (output to job.log); throws std::runtime_error naming the log when
/// ccx is missing or fails.
void run_calculix(const std::string& ccx, const std::string& dir, const std::string& job);

}  // namespace flexcond::import
