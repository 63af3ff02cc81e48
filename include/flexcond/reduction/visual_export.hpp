#pragma once
// Set-up wing -> output: the visual part of a reduced body (output/visual_mesh.hpp), the whole
// FE mesh with the mode shapes at every node, and its file (output/visual_file.hpp).
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <cstdint>
#include <string>
#include <vector>

#include "flexcond/fem/beam_mesh.hpp"
#include "flexcond/fem/fe_model.hpp"
#include "flexcond/output/visual_mesh.hpp"
#include "flexcond/reduction/modal_basis.hpp"

namespace flexcond::reduction {

/// The visual part of the body of the lowest nm modes of `basis`: the nodes of `fe` with the
/// translation rows of Phi, and the cells given (no cells: every node a vertex). Throws
/// std::invalid_argument for a basis of another size or inconsistent cells.
output::VisualMesh visual_mesh(const fem::FEModel& fe, const ModalBasis& basis, int nm,
                               std::vector<std::uint8_t> cell_types = {}, std::vector<int> cell_nodes = {});

/// The same for a beam mesh: one line cell an element.
output::VisualMesh visual_mesh(const fem::BeamMesh& mesh, const fem::FEModel& fe, const ModalBasis& basis, int nm);

/// Writes `m` as a visual file (exact hexadecimal floats, checksum); throws std::invalid_argument
/// for an inconsistent mesh or a failed write.
void save_visual_file(const std::string& path, const output::VisualMesh& m);

}  // namespace flexcond::reduction
