#pragma once
// Interface points as coordinates: u = T q, where q holds the FE DOFs the couplings leave free
// (ascending) followed by six DOFs per point (u_x, u_y, u_z, th_x, th_y, th_z). A rigid point
// removes all DOFs of its set; a distributing point replaces six translations of its set (the
// best-conditioned ones, by column-pivoted QR), so it reparametrises without constraining.
#ifdef FLEXCOND_RUNTIME_ONLY
#error "flexcond: a set-up header (FE, reduction, link building) is included in a run-time-only build"
#endif
#include <vector>

#include "flexcond/fem/fe_model.hpp"
#include "flexcond/fem/interface_point.hpp"

namespace flexcond::reduction {

struct CoupledCoordinates {
  fem::SparseMatrix T;             ///< num_dofs x num_coordinates: u = T q
  std::vector<int> point_first;    ///< index in q of each point's u_x
  std::vector<Vector3d> positions; ///< each point's position (body frame)
  int num_coordinates() const noexcept { return static_cast<int>(T.cols()); }
};

/// The coordinates of `fe` with `points`. Throws std::invalid_argument naming the point for an
/// empty or unknown node set, a node in two sets, bad weights, or a set whose motion does not
/// define the point's rotation (collinear translation-only nodes).
CoupledCoordinates couple(const fem::FEModel& fe, const std::vector<fem::InterfacePoint>& points);

}  // namespace flexcond::reduction
