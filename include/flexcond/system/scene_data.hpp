#pragma once
// Per-run workspace of a scene: one FlexibleBodyData per body, one JointBlocks per joint, the
// global constraint vectors, and every solver's scratch, all sized once here so the step never
// allocates.
#include <Eigen/Dense>
#include <vector>

#include "flexcond/body/flexible_body_data.hpp"
#include "flexcond/solvers/block_cholesky.hpp"
#include "flexcond/system/scene.hpp"

namespace flexcond::system {

/// One joint's rows as seen from one body: local rows inside the body's stack, global rows.
struct Attachment {
  int joint, local, global, rows;
};

template <class SceneT>
struct SceneData;

template <class... B, class... J, class... E>
struct SceneData<Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>>> {
  using SceneT = Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>>;
  static constexpr int N = SceneT::num_bodies, NJ = SceneT::num_joints;
  static constexpr int nv = SceneT::nv, nc = SceneT::nc;

  hana::tuple<body::FlexibleBodyData<B::nm, double>...> bodies;
  hana::tuple<joints::JointBlocks<J::rows, SceneT::nm_of(J::body_i), SceneT::nm_of(J::body_j)>...> joints;

  Eigen::VectorXd value, gamma, lambda;  ///< constraint values, J v_dot = gamma, multipliers (nc)
  Eigen::VectorXd v_dot;                 ///< generalized accelerations (nv)
  std::vector<std::vector<Attachment>> attached;  ///< per body, in joint order

  // Conventional solve: [M Phi_q^T; Phi_q 0], size nv + nc.
  Eigen::MatrixXd full_matrix;
  Eigen::VectorXd full_rhs, full_solution;
  Eigen::PartialPivLU<Eigen::MatrixXd> full_lu;
  // Condensed dense solve, Eq. (1): [M_bar Phi_bar^T; Phi_bar N_bar], size 6N + nc.
  Eigen::MatrixXd condensed_matrix;
  Eigen::VectorXd condensed_rhs, condensed_solution;
  Eigen::PartialPivLU<Eigen::MatrixXd> condensed_lu;
  // Condensed structured solve: Schur complement on lambda along the topology.
  solvers::BlockCholesky schur;
  Eigen::VectorXd schur_rhs;

  explicit SceneData(const SceneT&)
      : value(Eigen::VectorXd::Zero(nc)), gamma(Eigen::VectorXd::Zero(nc)), lambda(Eigen::VectorXd::Zero(nc)),
        v_dot(Eigen::VectorXd::Zero(nv)), attached(N),
        full_matrix(Eigen::MatrixXd::Zero(nv + nc, nv + nc)), full_rhs(Eigen::VectorXd::Zero(nv + nc)),
        full_solution(Eigen::VectorXd::Zero(nv + nc)), full_lu(nv + nc),
        condensed_matrix(Eigen::MatrixXd::Zero(6 * N + nc, 6 * N + nc)),
        condensed_rhs(Eigen::VectorXd::Zero(6 * N + nc)), condensed_solution(Eigen::VectorXd::Zero(6 * N + nc)),
        condensed_lu(6 * N + nc), schur_rhs(Eigen::VectorXd::Zero(nc)) {
    std::vector<solvers::BlockCholesky::JointInfo> info;
    for (int j = 0; j < NJ; ++j) {
      const int bi = SceneT::side_i[j], bj = SceneT::side_j[j];
      info.push_back({SceneT::rows[j], SceneT::row_offset(j), bi, bj});
      for (int b : {bi, bj})
        if (b >= 0) attached[b].push_back({j, SceneT::local_offset(j, b), SceneT::row_offset(j), SceneT::rows[j]});
    }
    static_for<N>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      hana::at_c<b>(bodies).resize_constraints(SceneT::body_rows(b));
    });
    schur.setup(N, info);
  }
};

}  // namespace flexcond::system
