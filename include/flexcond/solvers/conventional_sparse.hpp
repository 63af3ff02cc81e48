#pragma once
// The conventional solve with a sparse LU: the augmented system of solvers/conventional.hpp,
//   [M + diag(shift)  Phi_q^T] [x     ]   [rhs_v]
//   [Phi_q                 0 ] [lambda] = [rhs_c],
// stored as a sparse matrix whose pattern (the bodies' mass blocks and the joints' Jacobian
// blocks) is fixed by the scene type. The ordering (COLAMD) is computed once, on construction;
// each factor() refreshes the values in place and runs Eigen's SparseLU numeric factorisation.
// It is the strong baseline a user would reach for, kept for comparison (issue 10): Eigen's
// SparseLU allocates in its factorisation, so this solver is not for the real-time path (it is
// noexcept: an allocation failure would terminate). SparseLU reports only an exactly zero pivot:
// unlike the dense solvers' relative pivot test, a numerically singular system (redundant
// constraints) is not reported as singular_matrix here.
#include <Eigen/SparseLU>
#include <vector>

#include "flexcond/solvers/body_condensation.hpp"

namespace flexcond::solvers {

template <class SceneT>
class ConventionalSparse : public SolverBase<SceneT, ConventionalSparse<SceneT>> {
 public:
  static constexpr const char* name = "conventional_sparse";
  using Scalar = typename SceneT::Scalar;
  using SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  static constexpr int nv = SceneT::nv, nc = SceneT::nc, n = nv + nc;

  explicit ConventionalSparse(const SceneT&) : matrix_(n, n), rhs_(VectorX<Scalar>::Zero(n)), solution_(VectorX<Scalar>::Zero(n)) {
    std::vector<Eigen::Triplet<Scalar, int>> t;
    const auto block = [&](int r0, int c0, int rows, int cols) {
      for (int c = 0; c < cols; ++c)
        for (int r = 0; r < rows; ++r) t.emplace_back(r0 + r, c0 + c, Scalar(1));
    };
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
      block(o, o, 6 + NM, 6 + NM);  // M_yy, M_ya and its transpose, the (shifted) identity
      for_each_attached<SceneT, b>([&](auto jc, auto, auto) {
        constexpr int j = decltype(jc)::value, R = SceneT::rows[j], g = nv + SceneT::row_offset(j);
        block(g, o, R, 6 + NM);
        block(o, g, 6 + NM, R);
      });
    });
    // The multiplier diagonal: zero, or -1 for a removed row (for_each_removed_row).
    for (int g = nv; g < n; ++g) t.emplace_back(g, g, Scalar(1));
    matrix_.setFromTriplets(t.begin(), t.end());
    matrix_.makeCompressed();
    lu_.analyzePattern(matrix_);
  }

  Status factor(const SceneT& scene, const system::SceneData<SceneT>& data,
                const ShiftVector<SceneT>* shift = nullptr, const ModalFactors<SceneT>* modal = nullptr) noexcept {
    matrix_.coeffs().setZero();
    system::for_each_removed_row(scene, [&](int g, auto, int) { matrix_.coeffRef(nv + g, nv + g) = Scalar(-1); });
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value, NM = SceneT::nm[b], o = SceneT::v_offset(b);
      const auto& d = system::hana::at_c<b>(data.bodies);
      put(o, o, d.M_yy);
      put(o, o + 6, d.M_ya);
      put(o + 6, o, d.M_ya.transpose());
      if (modal && modal->factor[b]) {  // a full modal block L L^T (ModalFactors)
        put(o + 6, o + 6, modal_block<NM>(modal->factor[b]));
      } else {
        for (int i = 0; i < NM; ++i)
          matrix_.coeffRef(o + 6 + i, o + 6 + i) = Scalar(1) + (shift ? (*shift)[o + 6 + i] : Scalar(0));
      }
      for_each_attached<SceneT, b>([&](auto jc, auto, auto is_i) {
        constexpr int j = decltype(jc)::value, g = nv + SceneT::row_offset(j);
        const auto& jb = system::hana::at_c<j>(data.joints);
        const auto& Jy = [&]() -> const auto& { if constexpr (decltype(is_i)::value) return jb.Jy_i; else return jb.Jy_j; }();
        const auto& Ja = [&]() -> const auto& { if constexpr (decltype(is_i)::value) return jb.Ja_i; else return jb.Ja_j; }();
        put(g, o, Jy);
        put(g, o + 6, Ja);
        put(o, g, Jy.transpose());
        put(o + 6, g, Ja.transpose());
      });
    });
    lu_.factorize(matrix_);
    return lu_.info() == Eigen::Success ? Status::ok : Status::singular_matrix;
  }

  Status substitute(const SceneT&, const Eigen::Ref<const VectorX<Scalar>>& rhs_v, const Eigen::Ref<const VectorX<Scalar>>& rhs_c,
                    Eigen::Ref<VectorX<Scalar>> x, Eigen::Ref<VectorX<Scalar>> lambda) noexcept {
    rhs_.template head<nv>() = rhs_v;
    rhs_.template tail<nc>() = rhs_c;
    solution_ = lu_.solve(rhs_);
    if (lu_.info() != Eigen::Success || !solution_.allFinite()) return Status::non_finite;
    x = solution_.template head<nv>();
    lambda = solution_.template tail<nc>();
    return Status::ok;
  }

  /// Stored entries of the augmented matrix (the fill the LU starts from).
  Eigen::Index nonzeros() const noexcept { return matrix_.nonZeros(); }
  /// The augmented matrix and its factorisation after factor(), for fill and flop counts.
  const SparseMatrix& matrix() const noexcept { return matrix_; }
  const Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>>& factorization() const noexcept { return lu_; }

 private:
  template <class Block>
  void put(int r0, int c0, const Block& m) noexcept {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r) matrix_.coeffRef(r0 + int(r), c0 + int(c)) += m(r, c);
  }

  SparseMatrix matrix_;
  VectorX<Scalar> rhs_, solution_;
  Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>> lu_;
};

}  // namespace flexcond::solvers
