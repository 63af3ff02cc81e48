#pragma once
// Set-up wing -> run-time wing: turns an FE model and its orthonormal modal basis into a
// FlexibleBodyModel<NM>. The inertia invariants are the coefficients of T = 1/2 w^T M_FE w
// expanded in the modal coordinates (theory brief section 5), computed once here.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/body/reduced_body.hpp"
#include "flexcond/reduction/modal_basis.hpp"

namespace flexcond::reduction {

/// A node of the reduced body: an FE node, or an interface point of the basis (interface_point
/// >= 0, fe_node unused). A translation-only FE node's frame turns with the body frame only.
struct AttachmentSpec {
  int fe_node = -1;                             ///< FE node index
  Matrix3d frame = Matrix3d::Identity();        ///< node frame C_k (columns: axes in the body frame)
  int interface_point = -1;                     ///< index into ModalBasis::points

  static AttachmentSpec at_point(int point, const Matrix3d& frame = Matrix3d::Identity()) {
    return {-1, frame, point};
  }
};

struct BodyModelOptions {
  double damping_ratio = 0.0;  ///< modal damping zeta: D_aa = diag(2 zeta omega)
};

/// The reduced body of the lowest nm modes of `basis` (nm = 0: the rigid body). The FE coordinates
/// are the body frame. Throws std::invalid_argument when the basis has fewer modes, another DOF
/// count or is not mass-orthonormal, or a node or frame is invalid.
body::ReducedBody reduced_body(const fem::FEModel& fe, const ModalBasis& basis, const std::vector<AttachmentSpec>& nodes,
                               int nm, const BodyModelOptions& opt = {});

/// The same as the step's fixed-size model: FlexibleBodyModel<NM> of the lowest NM modes.
template <int NM>
body::FlexibleBodyModel<NM, double> make_body_model(const fem::FEModel& fe, const ModalBasis& basis,
                                                    const std::vector<AttachmentSpec>& nodes,
                                                    const BodyModelOptions& opt = {}) {
  return body::fixed_model<NM>(reduced_body(fe, basis, nodes, NM, opt));
}

}  // namespace flexcond::reduction
