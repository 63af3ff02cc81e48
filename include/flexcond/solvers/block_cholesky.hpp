#pragma once
// Block-sparse Cholesky of the Schur complement S = Phi_bar M_bar^-1 Phi_bar^T - N_bar on the
// multipliers, one block per joint. Two joints couple only through a body they share, so S
// follows the topology. Elimination order: tree joints from the leaves towards the ground,
// then the loop-closure joints (those that close a cycle), whose fill forms a small dense
// complement at the end. The symbolic pattern is computed once in setup(); factor() and
// solve() then touch only preallocated blocks of at most 6 x 6 (no heap, no exceptions).
#include <Eigen/Dense>
#include <algorithm>
#include <numeric>
#include <vector>

namespace flexcond::solvers {

class BlockCholesky {
 public:
  using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;
  using BlockVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 6, 1>;
  struct JointInfo {
    int rows, offset, body_i, body_j;  ///< body -1: ground
  };

  void setup(int num_bodies, const std::vector<JointInfo>& joints) {
    joints_ = joints;
    const int m = static_cast<int>(joints.size());
    m_ = m;
    order_.clear();
    closure_.assign(m, 0);
    // Union-find over {ground = num_bodies, bodies}: a joint joining two connected parts closes a loop.
    std::vector<int> parent(num_bodies + 1);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    auto node = [&](int b) { return b < 0 ? num_bodies : b; };
    for (int j = 0; j < m; ++j) {
      const int a = find(node(joints[j].body_i)), b = find(node(joints[j].body_j));
      if (a == b) closure_[j] = 1;
      else parent[a] = b;
    }
    // Depth of every body along the tree joints, from the ground (or a component's first body).
    std::vector<int> depth(num_bodies + 1, -1);
    std::vector<int> frontier{num_bodies};
    depth[num_bodies] = 0;
    auto spread = [&]() {
      while (!frontier.empty()) {
        std::vector<int> next;
        for (int x : frontier)
          for (int j = 0; j < m; ++j) {
            if (closure_[j]) continue;
            const int a = node(joints[j].body_i), b = node(joints[j].body_j);
            const int y = a == x ? b : b == x ? a : -1;
            if (y >= 0 && depth[y] < 0) {
              depth[y] = depth[x] + 1;
              next.push_back(y);
            }
          }
        frontier.swap(next);
      }
    };
    spread();
    for (int b = 0; b < num_bodies; ++b)
      if (depth[b] < 0) {
        depth[b] = 0;
        frontier = {b};
        spread();
      }
    std::vector<int> tree;
    for (int j = 0; j < m; ++j)
      if (!closure_[j]) tree.push_back(j);
    std::stable_sort(tree.begin(), tree.end(), [&](int a, int b) {
      const int da = std::max(depth[node(joints[a].body_i)], depth[node(joints[a].body_j)]);
      const int db = std::max(depth[node(joints[b].body_i)], depth[node(joints[b].body_j)]);
      return da > db;
    });
    order_ = tree;
    for (int j = 0; j < m; ++j)
      if (closure_[j]) order_.push_back(j);
    pos_.assign(m, 0);
    for (int k = 0; k < m; ++k) pos_[order_[k]] = k;

    // Symbolic elimination on positions: adjacency from shared bodies, then fill.
    std::vector<std::vector<char>> adj(m, std::vector<char>(m, 0));
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        if (a == b) continue;
        const JointInfo &ja = joints[order_[a]], &jb = joints[order_[b]];
        auto shares = [](int x, int y) { return x >= 0 && x == y; };
        if (shares(ja.body_i, jb.body_i) || shares(ja.body_i, jb.body_j) || shares(ja.body_j, jb.body_i) ||
            shares(ja.body_j, jb.body_j))
          adj[a][b] = 1;
      }
    later_.assign(m, {});
    for (int k = 0; k < m; ++k) {
      for (int i = k + 1; i < m; ++i)
        if (adj[k][i]) later_[k].push_back(i);
      for (int x : later_[k])
        for (int y : later_[k])
          if (x != y) adj[x][y] = 1;
    }
    // Storage: diagonal blocks and one block (i, k), i later than k, per fill entry.
    index_.assign(static_cast<std::size_t>(m) * m, -1);
    blocks_.clear();
    for (int k = 0; k < m; ++k) {
      index_[k * m + k] = static_cast<int>(blocks_.size());
      blocks_.push_back(Block::Zero(rows_at(k), rows_at(k)));
      for (int i : later_[k]) {
        index_[i * m + k] = static_cast<int>(blocks_.size());
        blocks_.push_back(Block::Zero(rows_at(i), rows_at(k)));
      }
    }
    llt_.clear();
    llt_.resize(m);  // constructed in place: copying an unfactored LLT reads its unset fields
    work_.assign(m, BlockVector::Zero(6));
  }

  /// Zero every stored block before assembly.
  void clear() noexcept {
    for (Block& b : blocks_) b.setZero();
  }
  /// Adds X (rows of joint a x rows of joint b) into S(a, b); joints by their scene index.
  /// Only pairs that share a body exist; call with (a, b) or (b, a), both are fine.
  template <class Derived>
  void add(int a, int b, const Eigen::MatrixBase<Derived>& X) noexcept {
    const int pa = pos_[a], pb = pos_[b];
    if (pa >= pb) blocks_[index_[pa * m_ + pb]] += X;
    else blocks_[index_[pb * m_ + pa]] += X.transpose();
  }

  /// Right-looking block Cholesky. False: a pivot block is not positive definite.
  bool factor() noexcept {
    for (int k = 0; k < m_; ++k) {
      Block& Skk = at(k, k);
      const double dmax = Skk.diagonal().cwiseAbs().maxCoeff();
      llt_[k].compute(Skk);
      if (llt_[k].info() != Eigen::Success) return false;
      // Near-dependent rows leave a tiny positive pivot: reject it relative to the block's scale,
      // as the dense solvers do with their LU pivots.
      if (!(llt_[k].matrixLLT().diagonal().array().square().minCoeff() > 1e-14 * dmax)) return false;
      // L_ik = S_ik L_kk^-T, i.e. X U = S_ik with U = L_kk^T.
      for (int i : later_[k]) llt_[k].matrixU().template solveInPlace<Eigen::OnTheRight>(at(i, k));
      for (int i : later_[k])
        for (int j : later_[k])
          if (i >= j) at(i, j).noalias() -= at(i, k) * at(j, k).transpose();
    }
    return true;
  }

  /// Solves S x = b in place; b holds the multipliers in scene row order.
  void solve(Eigen::Ref<Eigen::VectorXd> b) noexcept {
    for (int k = 0; k < m_; ++k) {
      BlockVector& y = work_[k];
      y = b.segment(offset_at(k), rows_at(k));
      llt_[k].matrixL().solveInPlace(y);
      for (int i : later_[k]) b.segment(offset_at(i), rows_at(i)).noalias() -= at(i, k) * y;
    }
    for (int k = m_ - 1; k >= 0; --k) {
      BlockVector& x = work_[k];
      for (int i : later_[k]) x.noalias() -= at(i, k).transpose() * b.segment(offset_at(i), rows_at(i));
      llt_[k].matrixU().solveInPlace(x);
      b.segment(offset_at(k), rows_at(k)) = x;
    }
  }

  const std::vector<int>& elimination_order() const noexcept { return order_; }
  int num_closure_joints() const noexcept { return static_cast<int>(std::count(closure_.begin(), closure_.end(), 1)); }
  int num_blocks() const noexcept { return static_cast<int>(blocks_.size()); }

 private:
  Block& at(int i, int k) noexcept { return blocks_[index_[i * m_ + k]]; }
  int rows_at(int k) const noexcept { return joints_[order_[k]].rows; }
  int offset_at(int k) const noexcept { return joints_[order_[k]].offset; }

  std::vector<JointInfo> joints_;
  int m_ = 0;
  std::vector<int> order_, pos_, index_;
  std::vector<char> closure_;
  std::vector<std::vector<int>> later_;
  std::vector<Block> blocks_;
  std::vector<Eigen::LLT<Block>> llt_;
  std::vector<BlockVector> work_;
};

}  // namespace flexcond::solvers
