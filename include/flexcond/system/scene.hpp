#pragma once
// A scene: bodies, joints and effects in boost::hana tuples, with every size and offset
// computed at compile time from the types, and the topology checked at compile time.
#include <array>
#include <boost/hana/tuple.hpp>
#include <boost/hana/unpack.hpp>
#include <cstdio>
#include <tuple>
#include <type_traits>

#include "flexcond/body/shared_model.hpp"
#include "flexcond/core/instance_id.hpp"
#include "flexcond/core/setup_error.hpp"
#include "flexcond/core/static_for.hpp"
#include "flexcond/effects/effect.hpp"
#include "flexcond/effects/inertia_coupling.hpp"
#include "flexcond/joints/joint.hpp"

namespace flexcond::system {

namespace hana = boost::hana;

template <class Bodies, class Joints, class Effects>
struct Scene;

template <class... B, class... J, class... E>
struct Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>> {
  static constexpr int num_bodies = sizeof...(B);
  static constexpr int num_joints = sizeof...(J);
  static constexpr int num_effects = sizeof...(E);
  static_assert(num_bodies > 0, "flexcond: a scene needs at least one body");
  static_assert((body::SceneBody<B> && ...),
                "flexcond: a scene's bodies are body::FlexibleBodyModel values or body::SharedModel handles");
  static_assert((joints::JointType<J> && ...),
                "flexcond: a scene's joint type lacks what joints::JointType requires (rows 1..6, body_i, body_j, "
                "Scalar, node_i, node_j, anchor; see joints/joint.hpp)");
  static_assert(((J::body_i < num_bodies) && ...), "flexcond: a joint's body_i names a body the scene does not have");
  static_assert(((J::body_j < num_bodies) && ...), "flexcond: a joint's body_j names a body the scene does not have");
  static_assert(((J::rows <= 6) && ...), "flexcond: joint blocks are at most 6 rows (solvers::BlockCholesky::Block)");
  /// The scene's scalar, that of its bodies: every run-time type of the step (state, scene data,
  /// solver and integrator workspaces) uses it. The set-up wing stays double (body::cast_model).
  /// (The trailing rigid model only keeps the expression well-formed without bodies, which the
  /// static_assert above rejects.)
  using Scalar = typename std::tuple_element_t<0, std::tuple<B..., body::FlexibleBodyModel<0>>>::Scalar;
  static_assert((std::is_same_v<typename B::Scalar, Scalar> && ...),
                "flexcond: all bodies of a scene must share one scalar type");
  static_assert((std::is_same_v<typename J::Scalar, Scalar> && ...),
                "flexcond: every joint must use the scalar of the scene's bodies (Joint<K, BI, BJ, S>)");

  static constexpr std::array<int, num_bodies> nm{B::nm...};
  static constexpr std::array<int, (num_joints > 0 ? num_joints : 1)> rows{J::rows...};
  static constexpr std::array<int, (num_joints > 0 ? num_joints : 1)> side_i{J::body_i...};
  static constexpr std::array<int, (num_joints > 0 ? num_joints : 1)> side_j{J::body_j...};

  static_assert(effects::detail::count_inertia_options<E...>() <= 1,
                "flexcond: a scene names at most one effects::InertiaModel");
  /// The bodies' inertia model (effects/inertia_coupling.hpp): full unless the scene names another.
  static constexpr body::InertiaCoupling inertia_coupling = effects::inertia_coupling_of<E...>();
  static constexpr bool quadratic_velocity = effects::quadratic_velocity_of<E...>();

  /// Whether any effect reads the last solve's v_dot and lambda (effects/effect.hpp).
  static constexpr bool reads_last_solve = (effects::reads_last_solve<E>() || ...);
  /// Whether an effect gives body b a modal stiffness for the iteration matrix (effects/effect.hpp).
  static constexpr bool stiffened(int b) { return ((effects::stiffened_body_of<E>() == b) || ...); }

  /// Whether any joint depends on time (driven joints): then c_dot = Phi_q v + c_t.
  static constexpr bool rheonomic = (joints::is_rheonomic<J>() || ...);

  static constexpr int nm_of(int b) { return b < 0 ? 0 : nm[b]; }
  static constexpr int q_offset(int b) {
    int o = 0;
    for (int i = 0; i < b; ++i) o += 7 + nm[i];
    return o;
  }
  static constexpr int v_offset(int b) {
    int o = 0;
    for (int i = 0; i < b; ++i) o += 6 + nm[i];
    return o;
  }
  static constexpr int row_offset(int j) {
    int o = 0;
    for (int i = 0; i < j; ++i) o += rows[i];
    return o;
  }
  /// Offset of joint j's rows inside the stacked constraint rows of body b (joint order).
  static constexpr int local_offset(int j, int b) {
    int o = 0;
    for (int i = 0; i < j; ++i)
      if (side_i[i] == b || side_j[i] == b) o += rows[i];
    return o;
  }
  static constexpr int body_rows(int b) { return local_offset(num_joints, b); }
  /// Number of joints acting on body b, and their indices in joint order (compile-time lists,
  /// so every per-body block is addressed with fixed sizes: middleRows<rows[j]>(local_offset(j, b))).
  static constexpr int num_attached(int b) {
    int n = 0;
    for (int i = 0; i < num_joints; ++i)
      if (side_i[i] == b || side_j[i] == b) ++n;
    return n;
  }
  static constexpr std::array<int, (num_joints > 0 ? num_joints : 1)> attached_joints(int b) {
    std::array<int, (num_joints > 0 ? num_joints : 1)> out{};
    int n = 0;
    for (int i = 0; i < num_joints; ++i)
      if (side_i[i] == b || side_j[i] == b) out[n++] = i;
    return out;
  }

  /// The caller's input block: effect e reads input_sizes[e] entries from input_offset(e)
  /// (effects/effect.hpp); effects without inputs take none, so a scene without any has none.
  static constexpr std::array<int, (num_effects > 0 ? num_effects : 1)> input_sizes{effects::input_size_of<E>()...};
  static constexpr int input_offset(int e) {
    int o = 0;
    for (int i = 0; i < e; ++i) o += input_sizes[i];
    return o;
  }
  static constexpr int num_inputs = input_offset(num_effects);
  /// The index of the scene's one effect of type Effect (inputs by type: SceneData::input_of).
  template <class Effect>
  static constexpr int effect_index() {
    constexpr std::array<bool, sizeof...(E) + 1> is{std::is_same_v<E, Effect>..., false};
    int found = -1, count = 0;
    for (int i = 0; i < static_cast<int>(sizeof...(E)); ++i)
      if (is[static_cast<std::size_t>(i)]) {
        found = i;
        ++count;
      }
    return count == 1 ? found : -1 - count;  // -1: none, below -1: several
  }

  static constexpr int nq = q_offset(num_bodies);
  static constexpr int nv = v_offset(num_bodies);
  static constexpr int nc = row_offset(num_joints);

  hana::tuple<B...> bodies;
  hana::tuple<J...> joints;
  hana::tuple<E...> effects;
  /// Unique per scene object (a copy gets its own): solver caches formed from the scene key on
  /// it. A scene's bodies and joints are set-up data: changing them in place after a solver has
  /// run on the scene needs a fresh solver (or a copy of the scene). A copy shares the models its
  /// SharedModel bodies refer to, which are immutable: a body is changed by giving it another handle.
  InstanceId instance_id;

  Scene(hana::tuple<B...> b, hana::tuple<J...> j, hana::tuple<E...> e)
      : bodies(std::move(b)), joints(std::move(j)), effects(std::move(e)) {
    // Node counts once (a check per joint that looped over the bodies grew as joints x bodies).
    const std::array<int, num_bodies> counts =
        hana::unpack(bodies, [](const auto&... m) { return std::array<int, num_bodies>{m.num_nodes()...}; });
    static_for<num_joints>([&](auto jc) {
      constexpr int jj = decltype(jc)::value;
      const auto& joint = hana::at_c<jj>(joints);
      check_node("joint", jj, joint.node_i, side_i[jj], counts);
      check_node("joint", jj, joint.node_j, side_j[jj], counts);
    });
    // Effects that act at nodes name them through check_nodes(check), check(body, node).
    static_for<num_effects>([&](auto ec) {
      constexpr int e = decltype(ec)::value;
      const auto& effect = hana::at_c<e>(effects);
      const auto check = [&](int b, int node) { check_node("effect", e, node, b, counts); };
      if constexpr (requires { effect.check_nodes(check); }) effect.check_nodes(check);
    });
  }

 private:
  static void check_node(const char* what, int index, int node, int b, const std::array<int, num_bodies>& counts) {
    if (b < 0) return;
    if (b >= num_bodies) {
      char message[160];
      std::snprintf(message, sizeof message, "flexcond: %s %d acts on body %d, but the scene has %d bodies", what, index, b,
                    num_bodies);
      setup_error(message);
    }
    const int count = counts[static_cast<std::size_t>(b)];
    if (node < 0 || node >= count) {
      char message[160];
      std::snprintf(message, sizeof message, "flexcond: %s %d uses attachment node %d of body %d, which has %d nodes",
                    what, index, node, b, count);
      setup_error(message);
    }
  }
};

template <class... B, class... J, class... E>
Scene(hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>)
    -> Scene<hana::tuple<B...>, hana::tuple<J...>, hana::tuple<E...>>;

template <class BodiesT, class JointsT, class EffectsT>
auto make_scene(BodiesT bodies, JointsT joints, EffectsT effects) {
  return Scene<BodiesT, JointsT, EffectsT>(std::move(bodies), std::move(joints), std::move(effects));
}

/// f(global row, joint index (an integral constant), row r) for every removed row of the scene's
/// joints (joints::Joint::removed_rows, set by remove_dependent_rows): the solvers give each a unit
/// pivot, so its multiplier is zero (its Jacobian row and right-hand side are zero after the
/// evaluation).
template <class SceneT, class F>
void for_each_removed_row(const SceneT& scene, F&& f) noexcept {
  static_for<SceneT::num_joints>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    const auto& joint = hana::at_c<j>(scene.joints);
    if constexpr (requires { joint.removed_rows; })
      if (joint.removed_rows)
        for (int r = 0; r < SceneT::rows[j]; ++r)
          if (joint.removed_rows & (1u << r)) f(SceneT::row_offset(j) + r, jc, r);
  });
}

}  // namespace flexcond::system
