#pragma once
// The second dynamic condensation of one body (seed Eq. 1-2, theory brief section 7). With the
// modal block D = I + diag(shift) (D = I from the orthonormal reduction; generalized-alpha adds
// its K_e) and S = D^-1/2, the modal columns are scaled, M_ya_s = M_ya S, Phi_a_s = Phi_a S, so
//   M_i = M_yy - M_ya_s M_ya_s^T,  Phi_bar_i = Phi_y - Phi_a_s M_ya_s^T,  N_bar_i = Phi_a_s Phi_a_s^T,
// and for a right-hand side [r_y; r_a; r_c]:  f_i = r_y - M_ya_s (S r_a)               (Eq. 1 rhs)
//   a_ddot_i = S (S r_a - M_ya_s^T alpha_i - Phi_a_s^T lambda_i)                        (Eq. 2).
// A full modal block D = L L^T (solvers::ModalFactors: generalized-alpha's geometric stiffness)
// takes the same formulas with S r_a -> L^-1 r_a, the scaled columns X S -> X L^-T and the
// final S -> L^-T: D^-1 = L^-T L^-1 as D^-1 = S S.
// The joint rows of the body are gathered from the joint blocks at compile-time offsets; the
// arithmetic after that depends on the body's scalar, modes, attachment pattern and form only
// (CondensationBlocks), never on its index in the scene.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <type_traits>

#include "flexcond/core/precompiled_kernels.hpp"
#include "flexcond/solvers/small_cholesky.hpp"
#include "flexcond/solvers/solver_base.hpp"

namespace flexcond::solvers {

/// How a body's constraint rows on its modes enter the condensation.
///  direct:    Phi_a S (R x NM) is formed from the joint blocks, and N_bar = Phi_a_s Phi_a_s^T,
///             Phi_a_s M_ya_s^T and M_ya_s M_ya_s^T are the blocks of one product over the modes,
///             T T^T with T = [M_ya_s; Phi_a_s]: O((6 + R)^2 NM), its blocks above the
///             diagonal formed and not read.
///  gram:      the joint rows are factored through the mode rows of their nodes, Ja = Ca [Phi_k; Psi_k]
///             (joints/joint.hpp), so with G = N N^T, N the stacked [Phi_k; Psi_k] S of the attached
///             nodes, N_bar = Ca G Ca^T costs the same at any NM; G (and N M_ua^T) change only with S,
///             and are kept for the last two scalings (Newton and projection), formed again for a new one or
///             another scene (Scene::instance_id). What
///             stays O(NM) is the a-dependent coupling M_wa(a).
///  automatic: gram from gram_min_modes modes on, direct below (where the 6 x 6 node blocks cost
///             more than the products they replace).
enum class CondensationForm { direct, gram, automatic };

/// Mode count from which `automatic` takes the Gram form: the two forms' crossover in the ten-link
/// real-time step, between 16 modes (direct 4 % faster) and 20 (Gram 4 % faster) on the
/// development machine (docs/performance.md).
inline constexpr int gram_min_modes = 18;

/// Whether a body with nm modes and `attached` joints takes the Gram form under F.
constexpr bool takes_gram(int nm, int attached, CondensationForm F) {
  return nm > 0 && attached > 0 &&
         (F == CondensationForm::gram || (F == CondensationForm::automatic && nm >= gram_min_modes));
}
template <class SceneT, int B, CondensationForm F>
inline constexpr bool uses_gram = takes_gram(SceneT::nm[B], SceneT::num_attached(B), F);

namespace detail {
/// The substitutions against a full modal block's factor L (ModalFactors): multiplying by its
/// inverse diagonal when the caller keeps one, else dividing by L's diagonal.
template <class S, int NM>
struct ModalFactorView {
  Eigen::Map<const Eigen::Matrix<S, NM, NM>> L;
  const S* inverse_diagonal;
  ModalFactorView(const S* l, const S* inv) noexcept : L(l), inverse_diagonal(inv) {}
  template <class Vec>
  void forward(Vec&& y) const noexcept {  // y <- L^-1 y
    if (inverse_diagonal) forward_substitute<NM>(L, inverse_diagonal, y);
    else forward_substitute<NM>(L, y);
  }
  template <class Vec>
  void backward(Vec&& x) const noexcept {  // x <- L^-T x
    if (inverse_diagonal) backward_substitute<NM>(L, inverse_diagonal, x);
    else backward_substitute<NM>(L, x);
  }
  template <int C, class X>
  void right_transpose(X&& x) const noexcept {  // X <- X L^-T
    if (inverse_diagonal) solve_right_transpose<C, NM>(L, inverse_diagonal, x);
    else solve_right_transpose<C, NM>(L, x);
  }
};
}  // namespace detail

/// Position of joint j in body b's list of attached joints.
template <class SceneT>
constexpr int attachment_index(int j, int b) {
  int n = 0;
  for (int i = 0; i < j; ++i)
    if (SceneT::side_i[i] == b || SceneT::side_j[i] == b) ++n;
  return n;
}

/// A body's attachment pattern: the row counts of the joints acting on it, in joint order. With
/// the scalar, the mode count and the form it is all the condensation arithmetic depends on, so
/// the bodies of a chain share two instantiations (inner links and the tip) at any length.
template <int... R>
struct AttachedRows {
  static constexpr int count = sizeof...(R);
  static constexpr int total = (0 + ... + R);
  static constexpr std::array<int, (count > 0 ? count : 1)> rows{R...};
  /// First row of attachment k inside the body's stacked rows.
  static constexpr int offset(int k) {
    int o = 0;
    for (int i = 0; i < k; ++i) o += rows[static_cast<std::size_t>(i)];
    return o;
  }
};

namespace detail {
template <class SceneT, int B, class K>
struct AttachedRowsOf;
template <class SceneT, int B, int... K>
struct AttachedRowsOf<SceneT, B, std::integer_sequence<int, K...>> {
  using type = AttachedRows<SceneT::rows[SceneT::attached_joints(B)[K]]...>;
};
}  // namespace detail
/// Body B's attachment pattern in its scene.
template <class SceneT, int B>
using AttachedRowsOf =
    typename detail::AttachedRowsOf<SceneT, B, std::make_integer_sequence<int, SceneT::num_attached(B)>>::type;

namespace detail {
/// Direct form: the body's joint rows on its modes.
template <class S, int R, int NM, int NA, bool Gram>
struct ModalRows {
  Eigen::Matrix<S, R, NM> Phi_a = Eigen::Matrix<S, R, NM>::Zero();  ///< joint rows on a, times S
};
/// The node-pair Gram blocks of one scaling S, and what they were formed for.
template <class S, int NM, int P>
struct GramBlocks {
  /// N^T: columns 6m..6m+5 are ([Phi_k; Psi_k] S)^T of joint m's node. Stored transposed so every
  /// product over the modes is a contiguous (vectorised) inner product or column update.
  Eigen::Matrix<S, NM, P> modes_t = Eigen::Matrix<S, NM, P>::Zero();
  Eigen::Matrix<S, P, P> gram = Eigen::Matrix<S, P, P>::Zero();    ///< G = N N^T
  Eigen::Matrix<S, P, 3> gram_u = Eigen::Matrix<S, P, 3>::Zero();  ///< N (M_ua S)^T
  Matrix3<S> mass_uu = Matrix3<S>::Zero();                         ///< M_ua S^2 M_ua^T
  /// The scaling and the scene the blocks were formed for (NaN: not yet).
  Eigen::Matrix<S, NM, 1> formed_scale = Eigen::Matrix<S, NM, 1>::Constant(std::numeric_limits<S>::quiet_NaN());
  std::uint64_t formed_scene = 0;  ///< Scene::instance_id (ids start at 1)
};
/// Gram form: the rows' factors, and the Gram blocks of the last two scalings the solver
/// factored with. Generalized-alpha factors with two every step (the shifted Newton matrix and
/// the unshifted projection); one slot would form the blocks twice per step.
template <class S, int R, int NM, int NA>
struct ModalRows<S, R, NM, NA, true> {
  static constexpr int P = 6 * NA;
  Eigen::Matrix<S, R, 6> Ca = Eigen::Matrix<S, R, 6>::Zero();      ///< rows of joint m on its node's [Phi_k; Psi_k]
  Eigen::Matrix<S, P, 6> Z = Eigen::Matrix<S, P, 6>::Zero();       ///< N M_ya_s^T
  Eigen::Matrix<S, NM, 3> Mw_t = Eigen::Matrix<S, NM, 3>::Zero();  ///< (M_wa S)^T
  GramBlocks<S, NM, P> slots[2];
  int current = 0;  ///< the slot of the last factorisation, which its substitutions read
  const GramBlocks<S, NM, P>& blocks() const noexcept { return slots[current]; }
};
}  // namespace detail

/// Condensed blocks of one body: scalar S, NM modes, the attachment pattern Rows (R rows in all)
/// and the form (Gram or direct). Solvers hold one per body (BodyCondensation below).
template <class S, int NM_, class Rows, bool Gram>
struct CondensationBlocks {
  static constexpr int NM = NM_;
  static constexpr int R = Rows::total;
  static constexpr int NA = Rows::count;
  static constexpr bool gram = Gram;
  using Scalar = S;
  using Attachments = Rows;
  using ModalVector = Eigen::Matrix<Scalar, NM, 1>;
  using RowVector = Eigen::Matrix<Scalar, R, 1>;

  ModalVector scale = ModalVector::Ones();                           ///< S = (1 + shift)^-1/2
  /// The lower factor L (NM x NM, column-major) of a full modal block D = L L^T that replaces
  /// I + diag(shift), or null (ModalFactors; the caller's storage, unchanged until the next factor).
  const Scalar* modal_L = nullptr;
  const Scalar* modal_inverse_diagonal = nullptr;  ///< 1 / L(j, j), or null (then the substitutions divide)
  Eigen::Matrix<Scalar, 6, NM> M_ya = Eigen::Matrix<Scalar, 6, NM>::Zero();   ///< M_ya S
  detail::ModalRows<Scalar, R, NM, NA, gram> modal_rows;                        ///< joint rows on a (form)
  Matrix6<Scalar> condensed_mass_L = Matrix6<Scalar>::Identity();                  ///< Cholesky factor (lower) of M_i
  Vector6<Scalar> condensed_mass_inverse_diagonal = Vector6<Scalar>::Ones();       ///< 1 / diag(condensed_mass_L)
  /// Y = L_i^-1 Phi_bar^T with M_i = L_i L_i^T, so Phi_bar M_i^-1 Phi_bar^T = Y^T Y.
  Eigen::Matrix<Scalar, 6, R> Y = Eigen::Matrix<Scalar, 6, R>::Zero();
  // Substitution scratch.
  Vector6<Scalar> f = Vector6<Scalar>::Zero();            ///< f_i
  Vector6<Scalar> g = Vector6<Scalar>::Zero();            ///< L_i^-1 f_i
  ModalVector f_a = ModalVector::Zero();    ///< S r_a
  RowVector rhs = RowVector::Zero();        ///< Y^T L_i^-1 f_i + Phi_a_s S r_a = Phi_bar M_i^-1 f_i + ...
  RowVector lambda = RowVector::Zero();     ///< multipliers of the attached rows
  Vector6<Scalar> alpha = Vector6<Scalar>::Zero();        ///< [r_ddot; omega_dot']
};

/// What one body's factorisation forms and its solver reads right after, into the Schur
/// complement or the bordered matrix. No substitution reads them, so the solver holds one body's
/// at a time (ProductsStorage), not one per body in the per-body blocks: the step's workspace is
/// smaller by their size per body (2 kB of a chain link's 4.3).
template <class S, int NM, class Rows>
struct CondensationProducts {
  Matrix6<S> condensed_mass;  ///< M_i
  /// The joint rows on y (Phi_y) as condense_body gathers them, Phi_bar = Phi_y - Phi_a_s M_ya_s^T
  /// in place once condense_blocks has run.
  Eigen::Matrix<S, Rows::total, 6> Phi_bar;
  /// Y^T Y + N_bar with N_bar = Phi_a_s Phi_a_s^T, its attachment blocks (p, q) with p >= q only
  /// (what the solvers read; the blocks above are not formed).
  Eigen::Matrix<S, Rows::total, Rows::total> local_schur;
};
/// The factorisation products of a body's condensation blocks C.
template <class C>
using ProductsOf = CondensationProducts<typename C::Scalar, C::NM, typename C::Attachments>;

/// Condensed blocks of body B of a scene: R = rows of the joints acting on it, NM its modes.
template <class SceneT, int B, CondensationForm F = CondensationForm::automatic>
using BodyCondensation =
    CondensationBlocks<typename SceneT::Scalar, SceneT::nm[B], AttachedRowsOf<SceneT, B>, uses_gram<SceneT, B, F>>;

template <class SceneT, CondensationForm F, class Idx>
struct BodyCondensations;
template <class SceneT, CondensationForm F, int... B>
struct BodyCondensations<SceneT, F, std::integer_sequence<int, B...>> {
  using type = system::hana::tuple<BodyCondensation<SceneT, B, F>...>;
};
template <class SceneT, CondensationForm F = CondensationForm::automatic>
using BodyCondensationTuple =
    typename BodyCondensations<SceneT, F, std::make_integer_sequence<int, SceneT::num_bodies>>::type;

/// Storage of one body's factorisation products at a time (CondensationProducts), sized for the
/// scene's largest: the solvers form a body's products and read them before the next body's.
template <class SceneT, CondensationForm F = CondensationForm::automatic>
class ProductsStorage {
  template <int B>
  using Products = ProductsOf<BodyCondensation<SceneT, B, F>>;
  template <int... B>
  static constexpr std::size_t largest(std::integer_sequence<int, B...>) {
    std::size_t m = 1;
    ((m = sizeof(Products<B>) > m ? sizeof(Products<B>) : m), ...);
    return m;
  }

 public:
  /// Body B's products, their coefficients not set (condense_body sets every one it reads).
  template <int B>
  Products<B>& start() noexcept {
    return *::new (static_cast<void*>(bytes_)) Products<B>;
  }

 private:
  alignas(64) unsigned char bytes_[largest(std::make_integer_sequence<int, SceneT::num_bodies>{})];
};

/// Calls f(j_constant, local_offset_constant, is_side_i) for every joint acting on body B.
template <class SceneT, int B, class F>
constexpr void for_each_attached(F&& f) {
  static_for<SceneT::num_attached(B)>([&](auto kc) {
    constexpr int j = SceneT::attached_joints(B)[decltype(kc)::value];
    f(std::integral_constant<int, j>{}, std::integral_constant<int, SceneT::local_offset(j, B)>{},
      std::bool_constant<SceneT::side_i[j] == B>{});
  });
}

/// What the Gram form reads from the body model: the attached joints' nodes (in attachment
/// order), M_ua, and the scene the blocks are formed for.
template <class S, int NM, int NA>
struct GramSource {
  std::array<const body::AttachmentNode<NM, S>*, (NA > 0 ? NA : 1)> nodes{};
  const Eigen::Matrix<S, 3, NM>* M_ua = nullptr;
  std::uint64_t scene = 0;
};

namespace detail {
/// Gram form: N = [Phi_k; Psi_k] S of every attached joint's node, G = N N^T, N (M_ua S)^T and
/// M_ua S^2 M_ua^T, formed again only when S or the scene changed (O(NM) per node pair). A full
/// modal block (c.modal_L: S -> L^-T) changes with every factorisation: its blocks are formed
/// each time, in the slot of the last full block or else the one the last scaling did not use,
/// and match no later scaling.
template <class S, int NM, class Rows>
void form_gram_blocks(CondensationBlocks<S, NM, Rows, true>& c, const GramSource<S, NM, Rows::count>& src) noexcept {
  auto& mr = c.modal_rows;
  const bool full = c.modal_L != nullptr;
  const auto formed = [&](int k) { return mr.slots[k].formed_scene == src.scene && mr.slots[k].formed_scale == c.scale; };
  if (full) {
    // Into the slot of the last full block (or an unused one), keeping the other slot's scaling.
    if (!std::isnan(mr.slots[mr.current].formed_scale[0])) mr.current = 1 - mr.current;
  } else {
    if (formed(mr.current)) return;
    mr.current = 1 - mr.current;  // the other slot: the scaling used before, or the older one to replace
    if (formed(mr.current)) return;
  }
  auto& g = mr.slots[mr.current];
  for (int m = 0; m < Rows::count; ++m) {
    const body::AttachmentNode<NM, S>& node = *src.nodes[static_cast<std::size_t>(m)];
    g.modes_t.template middleCols<3>(6 * m) = node.Phi.transpose();
    g.modes_t.template middleCols<3>(6 * m + 3) = node.Psi.transpose();
  }
  Eigen::Matrix<S, NM, 3> M_ua_st = src.M_ua->transpose();
  if (full) {  // S^T X -> L^-1 X, column by column
    const ModalFactorView<S, NM> L(c.modal_L, c.modal_inverse_diagonal);
    for (int k = 0; k < 6 * Rows::count; ++k) L.forward(g.modes_t.col(k));
    for (int k = 0; k < 3; ++k) L.forward(M_ua_st.col(k));
  } else {
    g.modes_t = c.scale.asDiagonal() * g.modes_t;
    M_ua_st = c.scale.asDiagonal() * M_ua_st;
  }
  g.gram.noalias() = g.modes_t.transpose().lazyProduct(g.modes_t);
  g.gram_u.noalias() = g.modes_t.transpose().lazyProduct(M_ua_st);
  g.mass_uu.noalias() = M_ua_st.transpose().lazyProduct(M_ua_st);
  if (full) g.formed_scale.setConstant(std::numeric_limits<S>::quiet_NaN());
  else g.formed_scale = c.scale;
  g.formed_scene = src.scene;
}
}  // namespace detail

/// Forms the condensed blocks c and the factorisation products w from the gathered joint rows
/// (Phi_y in w.Phi_bar, and Phi_a or Ca) and the body's evaluated mass blocks d; modal_shift: NM entries of the modal shift, or null;
/// modal_L: the lower factor of a full modal block D = L L^T in place of I + diag(shift), or
/// null, with its inverse diagonal modal_inverse_diagonal (or null: divide). singular_matrix if
/// M_i is not positive definite.
template <class S, int NM, class Rows, bool Gram>
Status condense_blocks(CondensationBlocks<S, NM, Rows, Gram>& c, CondensationProducts<S, NM, Rows>& w,
                       const body::FlexibleBodyData<NM, S>& d, const S* modal_shift, const S* modal_L,
                       const S* modal_inverse_diagonal, const GramSource<S, NM, Rows::count>& src) noexcept {
  constexpr int R = Rows::total;
  auto& mr = c.modal_rows;
  c.modal_L = NM > 0 ? modal_L : nullptr;
  c.modal_inverse_diagonal = NM > 0 && modal_L ? modal_inverse_diagonal : nullptr;
  if constexpr (NM > 0) {
    if (modal_L) {  // X S -> X L^-T, row by row against L
      const detail::ModalFactorView<S, NM> L(modal_L, c.modal_inverse_diagonal);
      c.scale.setOnes();
      c.M_ya = d.M_ya;
      L.template right_transpose<6>(c.M_ya);
      if constexpr (!Gram) L.template right_transpose<R>(mr.Phi_a);
    } else if (modal_shift) {
      c.scale = (S(1) + Eigen::Map<const VectorN<S, NM>>(modal_shift).array()).rsqrt().matrix();
      c.M_ya = d.M_ya * c.scale.asDiagonal();
      if constexpr (!Gram) mr.Phi_a = mr.Phi_a * c.scale.asDiagonal();
    } else {
      c.scale.setOnes();
      c.M_ya = d.M_ya;
    }
  }
  if constexpr (Gram) detail::form_gram_blocks(c, src);
  // Per-body blocks are small and fixed: coefficient-based products (lazyProduct) and unrolled
  // substitutions, never Eigen's blocked kernels for large or dynamic operands.
  w.condensed_mass = d.M_yy;
  // Direct form: M_ya_s M_ya_s^T, Phi_a_s M_ya_s^T and N_bar are the blocks of one product T T^T
  // over the modes, T = [M_ya_s; Phi_a_s]: its (6 + R)-row columns vectorise where the 6-, R- and
  // 5-row operands of three separate products would not.
  constexpr int P = Gram || NM == 0 ? 0 : 6 + R;
  [[maybe_unused]] Eigen::Matrix<S, P, P> products;
  if constexpr (Gram) {
    // M_ya_s = [A M_ua S; M_wa S]: the translational block from the constant M_ua S^2 M_ua^T.
    const Eigen::Matrix<S, NM, 3> Mu_t = c.M_ya.template topRows<3>().transpose();
    mr.Mw_t = c.M_ya.template bottomRows<3>().transpose();
    const Matrix3<S> uw = Mu_t.transpose().lazyProduct(mr.Mw_t);
    w.condensed_mass.template topLeftCorner<3, 3>().noalias() -= d.A * mr.blocks().mass_uu * d.A.transpose();
    w.condensed_mass.template topRightCorner<3, 3>() -= uw;
    w.condensed_mass.template bottomLeftCorner<3, 3>() -= uw.transpose();
    w.condensed_mass.template bottomRightCorner<3, 3>().noalias() -= mr.Mw_t.transpose().lazyProduct(mr.Mw_t);
  } else if constexpr (NM > 0) {  // a rigid body: M_i = M_yy (no product over an empty inner dimension)
    Eigen::Matrix<S, P, NM> T;
    T.template topRows<6>() = c.M_ya;
    T.template bottomRows<R>() = mr.Phi_a;
    products.noalias() = T.lazyProduct(T.transpose());
    w.condensed_mass -= products.template topLeftCorner<6, 6>();
  }
  c.condensed_mass_L = w.condensed_mass;
  if (!detail::cholesky_in_place<6>(c.condensed_mass_L, nullptr, c.condensed_mass_inverse_diagonal.data()))
    return Status::singular_matrix;
  if constexpr (Gram) {
    // Phi_a_s M_ya_s^T = Ca (N M_ya_s^T), N M_ya_s^T = [N (M_ua S)^T A^T, N (M_wa S)^T].
    mr.Z.template leftCols<3>().noalias() = mr.blocks().gram_u * d.A.transpose();
    mr.Z.template rightCols<3>().noalias() = mr.blocks().modes_t.transpose().lazyProduct(mr.Mw_t);
    static_for<Rows::count>([&](auto mc) {
      constexpr int m = decltype(mc)::value, L = Rows::offset(m), Rm = Rows::rows[m];
      w.Phi_bar.template middleRows<Rm>(L).noalias() -=
          mr.Ca.template middleRows<Rm>(L).lazyProduct(mr.Z.template middleRows<6>(6 * m));
    });
  } else if constexpr (NM > 0) {
    w.Phi_bar -= products.template bottomLeftCorner<R, 6>();
  }
  c.Y = w.Phi_bar.transpose();
  if constexpr (R > 0)
    for (int k = 0; k < R; ++k) detail::forward_substitute<6>(c.condensed_mass_L, c.condensed_mass_inverse_diagonal, c.Y.col(k));
  // The local Schur blocks (p, q), p >= q: Y_p^T Y_q + N_bar (p, q), with N_bar (p, q) the Gram
  // form's Ca_p G_pq Ca_q^T (6 x 6 node-pair blocks, independent of NM) or Phi_a,p Phi_a,q^T.
  static_for<Rows::count>([&](auto pc) {
    constexpr int p = decltype(pc)::value, Lp = Rows::offset(p), Rp = Rows::rows[p];
    static_for<p + 1>([&](auto qc) {
      constexpr int q = decltype(qc)::value, Lq = Rows::offset(q), Rq = Rows::rows[q];
      auto block = w.local_schur.template block<Rp, Rq>(Lp, Lq);
      block.noalias() = c.Y.template middleCols<Rp>(Lp).transpose().lazyProduct(c.Y.template middleCols<Rq>(Lq));
      if constexpr (Gram) {
        const Eigen::Matrix<S, Rp, 6> CG =
            mr.Ca.template middleRows<Rp>(Lp).lazyProduct(mr.blocks().gram.template block<6, 6>(6 * p, 6 * q));
        block.noalias() += CG.lazyProduct(mr.Ca.template middleRows<Rq>(Lq).transpose());
      } else if constexpr (NM > 0) {
        block += products.template block<Rp, Rq>(6 + Lp, 6 + Lq);
      }
    });
  });
  return Status::ok;
}

/// Gathers body B's joint rows from the evaluated joint blocks into c and w and forms its
/// condensed blocks and factorisation products (condense_blocks). singular_matrix if M_i is not
/// positive definite.
template <int B, class SceneT, class Blocks>
Status condense_body(const SceneT& scene, const system::SceneData<SceneT>& data, Blocks& c, ProductsOf<Blocks>& w,
                     const ShiftVector<SceneT>* shift, const ModalFactors<SceneT>* modal = nullptr) noexcept {
  using S = typename SceneT::Scalar;
  constexpr int NM = SceneT::nm[B];
  static_assert(std::is_same_v<Blocks, BodyCondensation<SceneT, B, CondensationForm::direct>> ||
                std::is_same_v<Blocks, BodyCondensation<SceneT, B, CondensationForm::gram>>);
  auto& mr = c.modal_rows;
  GramSource<S, NM, Blocks::NA> src;
  const auto& model = body::model_of(system::hana::at_c<B>(scene.bodies));
  for_each_attached<SceneT, B>([&](auto jc, auto lc, auto is_i) {
    constexpr int j = decltype(jc)::value, L = decltype(lc)::value, R = SceneT::rows[j];
    const auto& jb = system::hana::at_c<j>(data.joints);
    const auto& joint = system::hana::at_c<j>(scene.joints);
    const int node = decltype(is_i)::value ? joint.node_i : joint.node_j;
    src.nodes[static_cast<std::size_t>(attachment_index<SceneT>(j, B))] = &model.nodes[static_cast<std::size_t>(node)];
    if constexpr (decltype(is_i)::value) {
      w.Phi_bar.template middleRows<R>(L) = jb.Jy_i;
      if constexpr (Blocks::gram) mr.Ca.template middleRows<R>(L) = jb.Ca_i;
      else if constexpr (NM > 0) mr.Phi_a.template middleRows<R>(L) = jb.Ja_i;  // no rows of R x 0
    } else {
      w.Phi_bar.template middleRows<R>(L) = jb.Jy_j;
      if constexpr (Blocks::gram) mr.Ca.template middleRows<R>(L) = jb.Ca_j;
      else if constexpr (NM > 0) mr.Phi_a.template middleRows<R>(L) = jb.Ja_j;  // no rows of R x 0
    }
  });
  src.M_ua = &model.M_ua;
  src.scene = scene.instance_id.value();
  return condense_blocks(c, w, system::hana::at_c<B>(data.bodies), shift ? shift->data() + SceneT::v_offset(B) + 6 : nullptr,
                         modal ? modal->factor[B] : nullptr, modal ? modal->inverse_diagonal[B] : nullptr, src);
}

/// out += Phi_a_s f_a, the modal share of a body's condensed constraint right-hand side.
template <class S, int NM, class Rows, bool Gram>
void add_modal_rhs(const CondensationBlocks<S, NM, Rows, Gram>& c, Eigen::Matrix<S, Rows::total, 1>& out) noexcept {
  const auto& mr = c.modal_rows;
  if constexpr (Gram) {
    const Eigen::Matrix<S, 6 * Rows::count, 1> w = mr.blocks().modes_t.transpose().lazyProduct(c.f_a);
    static_for<Rows::count>([&](auto mc) {
      constexpr int m = decltype(mc)::value, L = Rows::offset(m), Rm = Rows::rows[m];
      out.template segment<Rm>(L).noalias() += mr.Ca.template middleRows<Rm>(L).lazyProduct(w.template segment<6>(6 * m));
    });
  } else if constexpr (NM > 0) {
    out.noalias() += mr.Phi_a.lazyProduct(c.f_a);
  }
}

/// Right-hand side of a body: f_i and S r_a from its segment r = [r_y; r_a] (6 + NM entries).
template <class S, int NM, class Rows, bool Gram>
void condense_rhs(CondensationBlocks<S, NM, Rows, Gram>& c, const S* r) noexcept {
  const Eigen::Map<const VectorN<S, 6 + NM>> rb(r);
  if (c.modal_L) {  // S r_a -> L^-1 r_a
    c.f_a = rb.template tail<NM>();
    detail::ModalFactorView<S, NM>(c.modal_L, c.modal_inverse_diagonal).forward(c.f_a);
  } else {
    c.f_a = c.scale.cwiseProduct(rb.template tail<NM>());
  }
  c.f = rb.template head<6>();
  if constexpr (NM > 0) c.f.noalias() -= c.M_ya.lazyProduct(c.f_a);
}

/// Eq. 2 for a body given c.alpha and c.lambda: writes [alpha; a_ddot] into its segment x (6 + NM).
template <class S, int NM, class Rows, bool Gram>
void modal_recovery(const CondensationBlocks<S, NM, Rows, Gram>& c, S* x) noexcept {
  Eigen::Map<VectorN<S, 6 + NM>> xb(x);
  xb.template head<6>() = c.alpha;
  VectorN<S, NM> t = c.f_a;
  t.noalias() -= c.M_ya.transpose().lazyProduct(c.alpha);
  const auto& mr = c.modal_rows;
  if constexpr (Gram) {
    // Phi_a_s^T lambda = N^T (Ca^T lambda), Ca^T lambda node block by node block.
    Eigen::Matrix<S, 6 * Rows::count, 1> w;
    static_for<Rows::count>([&](auto mc) {
      constexpr int m = decltype(mc)::value, L = Rows::offset(m), Rm = Rows::rows[m];
      w.template segment<6>(6 * m).noalias() =
          mr.Ca.template middleRows<Rm>(L).transpose().lazyProduct(c.lambda.template segment<Rm>(L));
    });
    t.noalias() -= mr.blocks().modes_t * w;
  } else if constexpr (NM > 0) {
    t.noalias() -= mr.Phi_a.transpose().lazyProduct(c.lambda);
  }
  if (c.modal_L) {  // the final S -> L^-T
    detail::ModalFactorView<S, NM>(c.modal_L, c.modal_inverse_diagonal).backward(t);
    xb.template tail<NM>() = t;
  } else {
    xb.template tail<NM>() = c.scale.cwiseProduct(t);
  }
}

/// The forward half of a body's substitution in the range-space solve (condensed_structured.hpp):
/// f_i and S r_a from r = [r_y; r_a] (condense_rhs), g = L_i^-1 f_i and the body's share of Eq. 1's
/// right-hand side, c.rhs = Y^T g + Phi_a_s S r_a = Phi_bar M_i^-1 f_i + Phi_a_s S r_a.
template <class S, int NM, class Rows, bool Gram>
void condensed_rhs(CondensationBlocks<S, NM, Rows, Gram>& c, const S* r) noexcept {
  condense_rhs(c, r);
  c.g = c.f;
  detail::forward_substitute<6>(c.condensed_mass_L, c.condensed_mass_inverse_diagonal, c.g);
  c.rhs.noalias() = c.Y.transpose().lazyProduct(c.g);
  add_modal_rhs(c, c.rhs);
}

/// The backward half given c.lambda: alpha_i = M_i^-1 (f_i - Phi_bar^T lambda_i) = L_i^-T (g - Y lambda_i),
/// then Eq. 2 into the body's segment x (6 + NM).
template <class S, int NM, class Rows, bool Gram>
void recover_body(CondensationBlocks<S, NM, Rows, Gram>& c, S* x) noexcept {
  c.alpha = c.g;
  c.alpha.noalias() -= c.Y.lazyProduct(c.lambda);
  detail::backward_substitute<6>(c.condensed_mass_L, c.condensed_mass_inverse_diagonal, c.alpha);
  modal_recovery(c, x);
}

/// Copies body B's share of the multipliers (scene row order) into c.lambda.
template <int B, class SceneT, class Blocks>
void gather_multipliers(Blocks& c, const Eigen::Ref<const VectorX<typename SceneT::Scalar>>& lambda) noexcept {
  for_each_attached<SceneT, B>([&](auto jc, auto lc, auto) {
    constexpr int j = decltype(jc)::value, R = SceneT::rows[j];
    c.lambda.template segment<R>(decltype(lc)::value) = lambda.template segment<R>(SceneT::row_offset(j));
  });
}

#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_CONDENSATION) || FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_CONDENSATION)
// The condensation of one body shape (scalar, modes, attachment pattern R..., form G).
#define FLEXCOND_CONDENSATION_KERNELS(NM, S, G, ...)                                                                 \
  FLEXCOND_KERNEL_LINKAGE template Status condense_blocks<S, NM, AttachedRows<__VA_ARGS__>, G>(                      \
      CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&, CondensationProducts<S, NM, AttachedRows<__VA_ARGS__>>&, \
      const body::FlexibleBodyData<NM, S>&, const S*, const S*, const S*,                                           \
      const GramSource<S, NM, AttachedRows<__VA_ARGS__>::count>&) noexcept;                                         \
  FLEXCOND_KERNEL_LINKAGE template void condense_rhs<S, NM, AttachedRows<__VA_ARGS__>, G>(                           \
      CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&, const S*) noexcept;                                 \
  FLEXCOND_KERNEL_LINKAGE template void add_modal_rhs<S, NM, AttachedRows<__VA_ARGS__>, G>(                          \
      const CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&,                                               \
      Eigen::Matrix<S, AttachedRows<__VA_ARGS__>::total, 1>&) noexcept;                                             \
  FLEXCOND_KERNEL_LINKAGE template void modal_recovery<S, NM, AttachedRows<__VA_ARGS__>, G>(                         \
      const CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&, S*) noexcept;                                 \
  FLEXCOND_KERNEL_LINKAGE template void condensed_rhs<S, NM, AttachedRows<__VA_ARGS__>, G>(                          \
      CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&, const S*) noexcept;                                 \
  FLEXCOND_KERNEL_LINKAGE template void recover_body<S, NM, AttachedRows<__VA_ARGS__>, G>(                           \
      CondensationBlocks<S, NM, AttachedRows<__VA_ARGS__>, G>&, S*) noexcept;
#define FLEXCOND_CONDENSATION_DIRECT_DOUBLE(NM, S) \
  FLEXCOND_FOR_EACH_ATTACHMENT_DOUBLE(FLEXCOND_CONDENSATION_KERNELS, NM, S, false)
#define FLEXCOND_CONDENSATION_GRAM_DOUBLE(NM, S) FLEXCOND_FOR_EACH_ATTACHMENT_DOUBLE(FLEXCOND_CONDENSATION_KERNELS, NM, S, true)
#define FLEXCOND_CONDENSATION_DIRECT_FLOAT(NM, S) FLEXCOND_FOR_EACH_ATTACHMENT_FLOAT(FLEXCOND_CONDENSATION_KERNELS, NM, S, false)
#define FLEXCOND_CONDENSATION_GRAM_FLOAT(NM, S) FLEXCOND_FOR_EACH_ATTACHMENT_FLOAT(FLEXCOND_CONDENSATION_KERNELS, NM, S, true)
#if FLEXCOND_KERNELS_DOUBLE(FLEXCOND_KERNEL_LAYER_CONDENSATION)
#if FLEXCOND_KERNEL_PART != 2
FLEXCOND_FOR_EACH_KERNEL_DOUBLE_1(FLEXCOND_CONDENSATION_DIRECT_DOUBLE)
#endif
#if FLEXCOND_KERNEL_PART != 1
FLEXCOND_FOR_EACH_KERNEL_DOUBLE_2(FLEXCOND_CONDENSATION_DIRECT_DOUBLE)
FLEXCOND_FOR_EACH_GRAM_KERNEL_DOUBLE(FLEXCOND_CONDENSATION_GRAM_DOUBLE)
#endif
#endif
#if FLEXCOND_KERNELS_FLOAT(FLEXCOND_KERNEL_LAYER_CONDENSATION)
FLEXCOND_FOR_EACH_KERNEL_FLOAT(FLEXCOND_CONDENSATION_DIRECT_FLOAT)
FLEXCOND_FOR_EACH_GRAM_KERNEL_FLOAT(FLEXCOND_CONDENSATION_GRAM_FLOAT)
#endif
#undef FLEXCOND_CONDENSATION_GRAM_FLOAT
#undef FLEXCOND_CONDENSATION_DIRECT_FLOAT
#undef FLEXCOND_CONDENSATION_GRAM_DOUBLE
#undef FLEXCOND_CONDENSATION_DIRECT_DOUBLE
#undef FLEXCOND_CONDENSATION_KERNELS
#endif

}  // namespace flexcond::solvers
