#pragma once
// Block-sparse Cholesky of the Schur complement S = Phi_bar M_bar^-1 Phi_bar^T - N_bar on the
// multipliers, one block per joint, on the compile-time pattern of schur_pattern.hpp. Every
// block has the fixed size of its joints' rows (stored in 6 x 6 slots), and every loop over the
// pattern is unrolled at compile time: no heap, no exceptions, no run-time sizes.
#include <Eigen/Core>
#include <array>

#include "flexcond/core/static_for.hpp"
#include "flexcond/core/types.hpp"
#include "flexcond/solvers/schur_pattern.hpp"
#include "flexcond/solvers/small_cholesky.hpp"

namespace flexcond::solvers {


template <class SceneT>
class BlockCholesky {
 public:
  using Scalar = typename SceneT::Scalar;
  static constexpr int NJ = SceneT::num_joints;
  static constexpr SchurPattern<SceneT::num_bodies, NJ> pattern =
      make_schur_pattern<SceneT::num_bodies, NJ>(SceneT::side_i, SceneT::side_j);
  static constexpr int M = decltype(pattern)::M;

  /// Zero every stored block before assembly.
  void clear() noexcept {
    for (Matrix6<Scalar>& b : blocks_) b.setZero();
  }

  /// Adds X (rows of joint A x rows of joint B) into S(A, B); joints by their scene index, sharing a body.
  template <int A, int B, class Derived>
  void add(const Eigen::MatrixBase<Derived>& X) noexcept {
    constexpr int pa = pattern.pos[A], pb = pattern.pos[B];
    constexpr int RA = SceneT::rows[A], RB = SceneT::rows[B];
    if constexpr (pa >= pb) {
      static_assert(pattern.block[pa * M + pb] >= 0, "flexcond: joints that share no body do not couple");
      blocks_[pattern.block[pa * M + pb]].template topLeftCorner<RA, RB>() += X;
    } else {
      static_assert(pattern.block[pb * M + pa] >= 0, "flexcond: joints that share no body do not couple");
      blocks_[pattern.block[pb * M + pa]].template topLeftCorner<RB, RA>() += X.transpose();
    }
  }

  /// Right-looking block Cholesky. False: a pivot block is not positive definite; failed_joint()
  /// and failed_row() then name the joint (scene index) and its row where the pivot failed. In
  /// elimination order that is the first row dependent on the rows before it, e.g. the second
  /// of two joints that hold the same motion.
  bool factor() noexcept {
    bool ok = true;
    failed_joint_ = failed_row_ = -1;
    static_for<NJ>([&](auto kc) {
      constexpr int k = decltype(kc)::value, Rk = rows_at(k);
      if (!ok) return;
      auto Lkk = block<k, k>();
      if (!detail::cholesky_in_place<Rk>(Lkk, &failed_row_, inverse_diagonal_[k].data())) {
        failed_joint_ = pattern.order[k];
        ok = false;
        return;
      }
      // L_ik = S_ik L_kk^-T, then S_ij -= L_ik L_jk^T for the later pairs (i >= j).
      static_for<pattern.num_later[k]>([&](auto tc) {
        constexpr int i = pattern.later[k * M + decltype(tc)::value];
        detail::solve_right_transpose<rows_at(i), Rk>(Lkk, inverse_diagonal_[k], block<i, k>());
      });
      static_for<pattern.num_later[k]>([&](auto tc) {
        constexpr int i = pattern.later[k * M + decltype(tc)::value];
        static_for<pattern.num_later[k]>([&](auto uc) {
          constexpr int j = pattern.later[k * M + decltype(uc)::value];
          if constexpr (i >= j) block<i, j>().noalias() -= block<i, k>() * block<j, k>().transpose();
        });
      });
    });
    return ok;
  }

  /// Solves S x = b in place; b holds the multipliers in scene row order.
  void solve(Eigen::Ref<VectorX<typename SceneT::Scalar>> b) noexcept {
    static_for<NJ>([&](auto kc) {
      constexpr int k = decltype(kc)::value, Rk = rows_at(k);
      auto y = b.template segment<Rk>(offset_at(k));
      detail::forward_substitute<Rk>(block<k, k>(), inverse_diagonal_[k], y);
      static_for<pattern.num_later[k]>([&](auto tc) {
        constexpr int i = pattern.later[k * M + decltype(tc)::value];
        b.template segment<rows_at(i)>(offset_at(i)).noalias() -= block<i, k>() * y;
      });
    });
    static_for<NJ>([&](auto kc) {
      constexpr int k = NJ - 1 - decltype(kc)::value, Rk = rows_at(k);
      auto x = b.template segment<Rk>(offset_at(k));
      static_for<pattern.num_later[k]>([&](auto tc) {
        constexpr int i = pattern.later[k * M + decltype(tc)::value];
        x.noalias() -= block<i, k>().transpose() * b.template segment<rows_at(i)>(offset_at(i));
      });
      detail::backward_substitute<Rk>(block<k, k>(), inverse_diagonal_[k], x);
    });
  }

  /// Where the last factor() failed: the joint's scene index and its row (-1: it did not fail).
  int failed_joint() const noexcept { return failed_joint_; }
  int failed_row() const noexcept { return failed_row_; }

  static constexpr int num_blocks() noexcept { return pattern.num_blocks; }
  static constexpr int num_closure_joints() noexcept { return pattern.num_closures; }
  static constexpr std::array<int, M> elimination_order() noexcept { return pattern.order; }

 private:
  static constexpr int rows_at(int k) { return SceneT::rows[pattern.order[k]]; }
  static constexpr int offset_at(int k) { return SceneT::row_offset(pattern.order[k]); }
  template <int I, int K>
  auto block() noexcept {
    static_assert(pattern.block[I * M + K] >= 0, "flexcond: block outside the Schur pattern");
    return blocks_[pattern.block[I * M + K]].template topLeftCorner<rows_at(I), rows_at(K)>();
  }

  std::array<Matrix6<Scalar>, (pattern.num_blocks > 0 ? pattern.num_blocks : 1)> blocks_{};
  /// 1 / diag of each pivot block's factor, in elimination order.
  std::array<Vector6<Scalar>, (NJ > 0 ? NJ : 1)> inverse_diagonal_{};
  int failed_joint_ = -1, failed_row_ = -1;
};

}  // namespace flexcond::solvers
