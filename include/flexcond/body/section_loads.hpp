#pragma once
// Modal section loads: the internal force and moment of a body at its attachment nodes per unit
// modal coordinate, produced by the set-up wing (reduction/section_loads.hpp). A strain or
// bending-moment sensor is then one 6 x NM product with the modal coordinates, no evaluation.
#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/core/fixed_vector.hpp"

namespace flexcond::body {

/// Per attachment node k (in the order of the body model's nodes): S_k with the section load
/// [N, V_y, V_z, T, M_y, M_z] = S_k a in the local axes of the element that carries it (x along
/// the element; for a straight link, the body axes): the force and moment that the part of the
/// body beyond the node (+x side) exerts on the part before it, about the node. N > 0 is tension;
/// the axial strain at a fibre (y, z) of the section is N / (E A) - M_z y / (E I_z) + M_y z / (E I_y).
template <int NM, class S = double>
struct ModalSectionLoads {
  using Rows = Eigen::Matrix<S, 6, NM>;
  FixedVector<Rows, max_attachment_nodes> at_node;

  /// Section load at attachment node k for the modal coordinates a.
  template <class DA>
  Vector6<S> at(int k, const Eigen::MatrixBase<DA>& a) const noexcept {
    return modal_product(at_node[static_cast<std::size_t>(k)], a);
  }
};

}  // namespace flexcond::body
