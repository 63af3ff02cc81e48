#pragma once
// The elimination order and fill pattern of the Schur complement on the multipliers, computed at
// compile time from the scene's topology. One block per joint; two joints couple only through a
// body they share. Order: tree joints from the leaves towards the ground (deepest first), then
// the loop-closure joints (those joining parts already connected), whose fill forms a small dense
// complement at the end. Chains and trees factor without fill.
#include <array>

namespace flexcond::solvers {

template <int NB, int NJ>
struct SchurPattern {
  static constexpr int M = NJ > 0 ? NJ : 1;
  std::array<int, M> order{};    ///< joint eliminated at position k
  std::array<int, M> pos{};      ///< position of joint j
  std::array<bool, M> closure{}; ///< joint j closes a loop
  std::array<int, M * M> block{};      ///< storage index of block (i, k), positions i >= k; -1: structurally zero
  std::array<int, M> num_later{};      ///< positions i > k with a block (i, k)
  std::array<int, M * M> later{};      ///< ... listed at [k * M + t], ascending
  int num_blocks = 0;
  int num_closures = 0;
};

/// side_i / side_j: the joints' two bodies (-1: ground).
template <int NB, int NJ>
constexpr SchurPattern<NB, NJ> make_schur_pattern(const std::array<int, (NJ > 0 ? NJ : 1)>& side_i,
                                                  const std::array<int, (NJ > 0 ? NJ : 1)>& side_j) {
  SchurPattern<NB, NJ> p{};
  constexpr int M = SchurPattern<NB, NJ>::M;
  if constexpr (NJ == 0) {
    return p;
  } else {
    auto node = [](int b) { return b < 0 ? NB : b; };
    // Union-find over {bodies, ground = NB}: a joint joining two connected parts closes a loop.
    std::array<int, NB + 1> parent{};
    for (int i = 0; i <= NB; ++i) parent[i] = i;
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x];
      return x;
    };
    for (int j = 0; j < NJ; ++j) {
      const int a = find(node(side_i[j])), b = find(node(side_j[j]));
      if (a == b) {
        p.closure[j] = true;
        ++p.num_closures;
      } else {
        parent[a] = b;
      }
    }
    // Depth of every body along the tree joints from the ground (or a free component's first body).
    std::array<int, NB + 1> depth{};
    for (int i = 0; i <= NB; ++i) depth[i] = -1;
    std::array<int, NB + 1> frontier{}, next{};
    auto spread = [&](int root) {
      int nf = 1;
      frontier[0] = root;
      while (nf > 0) {
        int nn = 0;
        for (int f = 0; f < nf; ++f) {
          const int x = frontier[f];
          for (int j = 0; j < NJ; ++j) {
            if (p.closure[j]) continue;
            const int a = node(side_i[j]), b = node(side_j[j]);
            const int y = a == x ? b : b == x ? a : -1;
            if (y >= 0 && depth[y] < 0) {
              depth[y] = depth[x] + 1;
              next[nn++] = y;
            }
          }
        }
        for (int i = 0; i < nn; ++i) frontier[i] = next[i];
        nf = nn;
      }
    };
    depth[NB] = 0;
    spread(NB);
    for (int b = 0; b < NB; ++b)
      if (depth[b] < 0) {
        depth[b] = 0;
        spread(b);
      }
    // Tree joints by decreasing depth (stable), then the closures in joint order.
    auto joint_depth = [&](int j) {
      const int a = depth[node(side_i[j])], b = depth[node(side_j[j])];
      return a > b ? a : b;
    };
    int n = 0;
    for (int d = NB + 1; d >= 0; --d)
      for (int j = 0; j < NJ; ++j)
        if (!p.closure[j] && joint_depth(j) == d) p.order[n++] = j;
    for (int j = 0; j < NJ; ++j)
      if (p.closure[j]) p.order[n++] = j;
    for (int k = 0; k < NJ; ++k) p.pos[p.order[k]] = k;
    // Symbolic elimination on positions: adjacency from shared bodies, then fill.
    std::array<bool, M * M> adj{};
    auto shares = [](int x, int y) { return x >= 0 && x == y; };
    for (int a = 0; a < NJ; ++a)
      for (int b = 0; b < NJ; ++b) {
        if (a == b) continue;
        const int ja = p.order[a], jb = p.order[b];
        if (shares(side_i[ja], side_i[jb]) || shares(side_i[ja], side_j[jb]) || shares(side_j[ja], side_i[jb]) ||
            shares(side_j[ja], side_j[jb]))
          adj[a * M + b] = true;
      }
    for (int k = 0; k < NJ; ++k) {
      for (int i = k + 1; i < NJ; ++i)
        if (adj[k * M + i]) p.later[k * M + p.num_later[k]++] = i;
      for (int x = 0; x < p.num_later[k]; ++x)
        for (int y = 0; y < p.num_later[k]; ++y)
          if (x != y) adj[p.later[k * M + x] * M + p.later[k * M + y]] = true;
    }
    for (int i = 0; i < M * M; ++i) p.block[i] = -1;
    for (int k = 0; k < NJ; ++k) {
      p.block[k * M + k] = p.num_blocks++;
      for (int t = 0; t < p.num_later[k]; ++t) p.block[p.later[k * M + t] * M + k] = p.num_blocks++;
    }
    return p;
  }
}

}  // namespace flexcond::solvers
