#pragma once
// A reduced body with its mode count chosen at run time: what the set-up wing (compiled once in
// flexcond::setup) produces, and what becomes the fixed-size model of the step by one copy,
// fixed_model<NM>(). The set-up wing computes every invariant once, in double, with dynamic
// sizes, so a program compiles the FE and eigen-solver code nowhere; only this copy is
// instantiated per mode count. Set-up code: allocates, reports errors through setup_error.
#include <string>
#include <vector>

#include "flexcond/body/flexible_body_model.hpp"
#include "flexcond/body/geometric_stiffness.hpp"
#include "flexcond/body/section_loads.hpp"
#include "flexcond/core/setup_error.hpp"

namespace flexcond::body {

using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix9Xd = Eigen::Matrix<double, 9, Eigen::Dynamic>;

/// The fields of FlexibleBodyModel<NM> (same names, same meaning) with nm = NM columns.
struct ReducedBody {
  struct Node {
    Vector3d s = Vector3d::Zero();
    Matrix3Xd Phi, Psi;  ///< 3 x nm translational and rotational mode rows
    Matrix3d frame = Matrix3d::Identity();
  };
  int nm = 0;
  double mass = 0.0;
  Vector3d first_moment = Vector3d::Zero();
  Matrix3d C0 = Matrix3d::Zero(), J0 = Matrix3d::Zero();
  std::vector<Matrix3d> C, J1;  ///< nm each
  std::vector<Matrix9Xd> J2;    ///< nm, each 9 x nm
  Matrix3Xd M_ua, H0;           ///< 3 x nm
  std::vector<Matrix3Xd> H;     ///< nm, each 3 x nm
  Eigen::VectorXd omega2, damping;
  double max_frequency = 0.0;
  std::vector<Node> nodes;
};

/// The modal geometric stiffness of the unit load cases (ModalGeometricStiffness<NM>), nm x nm each.
struct ReducedGeometricStiffness {
  struct Case {
    int load = 0;
    Eigen::MatrixXd K;
  };
  int nm = 0;
  std::vector<Case> cases;
};

/// Modal section loads at the attachment nodes (ModalSectionLoads<NM>), 6 x nm each.
struct ReducedSectionLoads {
  int nm = 0;
  std::vector<Matrix6Xd> at_node;
};

namespace detail {
inline void require_mode_count(int have, int want, const char* what) {
  if (have != want)
    setup_error(("flexcond: " + std::string(what) + " has " + std::to_string(have) + " modes, the type asks for " +
                 std::to_string(want))
                    .c_str());
}
inline void require_node_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(max_attachment_nodes))
    setup_error(("flexcond: " + std::string(what) + " has " + std::to_string(n) +
                 " attachment nodes, more than FLEXCOND_MAX_ATTACHMENT_NODES (" + std::to_string(max_attachment_nodes) +
                 "); define it higher")
                    .c_str());
}
}  // namespace detail

/// The step's fixed-size model of r, in scalar S (rounded from double as cast_model does).
template <int NM, class S = double>
FlexibleBodyModel<NM, S> fixed_model(const ReducedBody& r) {
  detail::require_mode_count(r.nm, NM, "reduced body");
  detail::require_node_count(r.nodes.size(), "reduced body");
  FlexibleBodyModel<NM, double> m;
  m.mass = r.mass;
  m.first_moment = r.first_moment;
  m.C0 = r.C0;
  m.J0 = r.J0;
  if constexpr (NM > 0) {
    m.M_ua = r.M_ua;
    m.H0 = r.H0;
    m.omega2 = r.omega2;
    m.damping = r.damping;
  }
  for (int j = 0; j < NM; ++j) {
    m.C[j] = r.C[j];
    m.J1[j] = r.J1[j];
    m.J2[j] = r.J2[j];
    m.H[j] = r.H[j];
  }
  m.max_frequency = r.max_frequency;
  for (const ReducedBody::Node& n : r.nodes) {
    typename FlexibleBodyModel<NM, double>::Node node;
    node.s = n.s;
    if constexpr (NM > 0) {
      node.Phi = n.Phi;
      node.Psi = n.Psi;
    }
    node.frame = n.frame;
    m.nodes.push_back(node);
  }
  if constexpr (std::is_same_v<S, double>) return m;
  else return cast_model<S>(m);
}

template <int NM>
ModalGeometricStiffness<NM, double> fixed_geometric_stiffness(const ReducedGeometricStiffness& r) {
  ModalGeometricStiffness<NM, double> out;
  if constexpr (NM > 0) {
    detail::require_mode_count(r.nm, NM, "reduced geometric stiffness");
    for (const ReducedGeometricStiffness::Case& c : r.cases)
      if (!out.cases.push_back({c.load, typename ModalGeometricStiffness<NM, double>::ModalMatrix(c.K)}))
        setup_error("flexcond: more geometric stiffness load cases than ModalGeometricStiffness holds");
  }
  return out;
}

template <int NM>
ModalSectionLoads<NM, double> fixed_section_loads(const ReducedSectionLoads& r) {
  if (NM > 0) detail::require_mode_count(r.nm, NM, "reduced section loads");
  detail::require_node_count(r.at_node.size(), "reduced section loads");
  ModalSectionLoads<NM, double> out;
  for (const Matrix6Xd& rows : r.at_node) {
    if constexpr (NM > 0) out.at_node.push_back(typename ModalSectionLoads<NM, double>::Rows(rows));
    else out.at_node.push_back(ModalSectionLoads<NM, double>::Rows::Zero());
  }
  return out;
}

}  // namespace flexcond::body
