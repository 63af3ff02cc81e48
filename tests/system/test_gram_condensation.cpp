// The Gram form of the body condensation (solvers/body_condensation.hpp) against the direct form:
// the same equations with the products taken in another order, so both condensed solvers must
// give the same accelerations and multipliers with either form, to round-off, on chains, a closed
// loop and a chain of every joint kind, with and without the generalized-alpha modal shift, and
// when the shift changes between factorisations (the Gram blocks are formed again only then); the
// shifted Gram-form solves also against the conventional solve with the same shift. Full modal
// blocks (solvers::ModalFactors, generalized-alpha's geometric stiffness) in both forms and both
// condensed solvers, dividing by the factor's diagonal or multiplying by its kept inverse, against
// the conventional solve with the same blocks.
#include <doctest/doctest.h>

#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Cholesky>

#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/random_state.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;
using solvers::CondensationForm;

namespace {

template <class SceneT>
solvers::ShiftVector<SceneT> random_shift(unsigned seed) {
  // Zero on the reference coordinates; on the modes what generalized-alpha adds (beta' h^2 omega^2
  // + gamma' h d is 0.1 .. 50 for these links at h = 1 ms).
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.1, 50.0);
  solvers::ShiftVector<SceneT> shift = solvers::ShiftVector<SceneT>::Zero();
  for (int b = 0; b < SceneT::num_bodies; ++b)
    for (int i = 0; i < SceneT::nm[b]; ++i) shift[SceneT::v_offset(b) + 6 + i] = u(gen);
  return shift;
}

struct Solution {
  Eigen::VectorXd x, lambda;
};

/// a against b relative to b, the larger of the accelerations' and the multipliers' (when the
/// scene has any).
template <class SceneT>
double relative_difference(const Solution& a, const Solution& b) {
  const double ex = (a.x - b.x).norm() / b.x.norm();
  return SceneT::nc > 0 ? std::max(ex, (a.lambda - b.lambda).norm() / b.lambda.norm()) : ex;
}

template <class Solver, class SceneT>
Solution solve_with(Solver& solver, const SceneT& scene, system::SceneData<SceneT>& data,
                    const solvers::ShiftVector<SceneT>* shift, const solvers::ModalFactors<SceneT>* modal = nullptr) {
  Eigen::VectorXd f(SceneT::nv);
  solvers::gather_forces(data, f);
  Solution out{Eigen::VectorXd::Zero(SceneT::nv), Eigen::VectorXd::Zero(SceneT::nc)};
  REQUIRE(solver.factor(scene, data, shift, modal) == Status::ok);
  REQUIRE(solver.substitute(scene, f, data.gamma, out.x, out.lambda) == Status::ok);
  return out;
}

// The forms differ only in the order of the products that form N_bar, Phi_bar and M_i, so they
// differ by rounding amplified by the condition of the system. Bound: 1e-12 (the issue's), or
// four times the most that two exact solvers of the direct form (block Cholesky and dense LU)
// differ by on the same scene, whichever is larger: that is the rounding floor of the system.
// Measured: 8.3e-13 at 16 and 32 modes (floor 1.3e-13); forced at 4 modes with the shift,
// 4.4e-12 against a floor of 4.6e-12 (there `automatic` keeps the direct form).
constexpr double tol = 1e-12;
// The floor is measured in the same run, so it is capped: a solver that went wrong in both forms
// (or a badly conditioned scene) would raise floor and bound together. The cap is four times
// the largest floor measured on these scenes (4.6e-12: condition ~1e4 of the shifted 4-mode
// chain times eps), so only the rounding of these systems fits under it.
constexpr double floor_cap = 2e-11;
// The Gram-form solves against the conventional solve (the full augmented system, dense LU) with
// the same modal shift: an independent formulation, so a shift applied wrongly in both condensed
// forms (which the comparisons above cannot see) shows. Measured 4.6e-12 (4-mode chain); same cap.
constexpr double conventional_tol = floor_cap;

/// The condensed solvers in both forms, and the conventional solve.
template <class SceneT>
struct Solvers {
  explicit Solvers(const SceneT& scene) : sd(scene), sg(scene), dd(scene), dg(scene), conventional(scene) {}
  solvers::CondensedStructured<SceneT, CondensationForm::direct> sd;
  solvers::CondensedStructured<SceneT, CondensationForm::gram> sg;
  solvers::CondensedDense<SceneT, CondensationForm::direct> dd;
  solvers::CondensedDense<SceneT, CondensationForm::gram> dg;
  solvers::Conventional<SceneT> conventional;
};

/// Both condensed solvers in both forms at random states; shifts none, A, B, none, B, none in turn on
/// one solver object each, so a stale Gram block would show: the first four form new blocks in the
/// two slots, the last two find theirs in the slot formed before (as generalized-alpha alternates).
/// The Gram-form solutions are also compared with the conventional solve of the same shift.
template <class SceneT>
void check_forms_agree(const SceneT& scene, int trials = 3) {
  system::SceneData<SceneT> data(scene);
  Solvers<SceneT> solvers_of(scene);
  auto& [sd, sg, dd, dg, conventional] = solvers_of;
  const solvers::ShiftVector<SceneT> shift_a = random_shift<SceneT>(7), shift_b = random_shift<SceneT>(8);
  const solvers::ShiftVector<SceneT>* shifts[6] = {nullptr, &shift_a, &shift_b, nullptr, &shift_b, nullptr};
  double worst = 0.0, worst_floor = 0.0, worst_conventional = 0.0, shift_effect = 0.0;
  for (int t = 0; t < trials; ++t) {
    const system::State s = test::random_state(scene, 300 + t);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    const Solution unshifted = solve_with(conventional, scene, data, nullptr);
    for (int k = 0; k < 6; ++k) {
      INFO("trial " << t << ", shift " << k);
      // Like with like: the structured (block Cholesky) and dense (LU) solvers differ from each
      // other by their own factorisation's rounding (test_solvers_agree, 1e-10).
      const Solution pairs[2][2] = {{solve_with(sd, scene, data, shifts[k]), solve_with(sg, scene, data, shifts[k])},
                                    {solve_with(dd, scene, data, shifts[k]), solve_with(dg, scene, data, shifts[k])}};
      const Solution reference = solve_with(conventional, scene, data, shifts[k]);
      const double floor = relative_difference<SceneT>(pairs[1][0], pairs[0][0]);
      for (const auto& [ref, c] : pairs) {
        worst = std::max(worst, relative_difference<SceneT>(c, ref));
        worst_floor = std::max(worst_floor, floor);
        worst_conventional = std::max(worst_conventional, relative_difference<SceneT>(c, reference));
      }
      if (shifts[k]) shift_effect = std::max(shift_effect, relative_difference<SceneT>(reference, unshifted));
    }
  }
  MESSAGE("largest relative difference, Gram vs direct form: " << worst << " (dense vs structured, direct form: "
                                                                << worst_floor << "); Gram form vs conventional, same shift: "
                                                                << worst_conventional << " (the shift itself moves the "
                                                                << "solution by " << shift_effect << ")");
  CHECK(worst_floor <= floor_cap);
  CHECK(worst <= std::max(tol, 4.0 * std::min(worst_floor, floor_cap)));
  CHECK(worst_conventional <= conventional_tol);
  // The shifts do change the system (else the shifted comparisons would test nothing).
  CHECK(shift_effect > 1e3 * conventional_tol);
}

/// Full modal blocks on every other flexible body: D = I + diag(shift) + s B B^T with a random B
/// (a coupling of the size generalized-alpha's K_G / beta' reaches), factored as L L^T. Each
/// condensed solver and form solves with them, with no blocks, and with them again, so a Gram slot
/// formed for a full block and reused later would show; every full-block solve must equal the
/// conventional solve with the same blocks, and the blocks must move the solution.
template <class SceneT>
void check_full_modal_blocks(const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  Solvers<SceneT> solvers_of(scene);
  auto& [sd, sg, dd, dg, conventional] = solvers_of;
  const solvers::ShiftVector<SceneT> shift = random_shift<SceneT>(9);
  std::vector<Eigen::MatrixXd> factors(SceneT::num_bodies);
  std::vector<Eigen::VectorXd> inverse_diagonals(SceneT::num_bodies), wrong_diagonals(SceneT::num_bodies);
  // modal: the solvers divide by L's diagonal; kept: they multiply by the kept inverse diagonal;
  // wrong: a kept inverse diagonal twice too large, which must move the solution (so the solvers
  // do read the kept one).
  solvers::ModalFactors<SceneT> modal, kept, wrong;
  std::mt19937 gen(21);
  std::normal_distribution<double> n01;
  for (int b = 0; b < SceneT::num_bodies; b += 2) {
    const int nm = SceneT::nm[b];
    if (nm == 0) continue;
    Eigen::MatrixXd B(nm, nm);
    for (int i = 0; i < nm * nm; ++i) B.data()[i] = n01(gen);
    Eigen::MatrixXd D = 5.0 * B * B.transpose() / nm;
    D.diagonal().array() += 1.0 + shift.segment(SceneT::v_offset(b) + 6, nm).array();
    Eigen::MatrixXd& L = factors[static_cast<std::size_t>(b)];
    L = D.llt().matrixL();
    // Only the lower triangle is L: the solvers must not read what lies above it.
    L.triangularView<Eigen::StrictlyUpper>() = Eigen::MatrixXd::Constant(nm, nm, 1e3);
    modal.factor[static_cast<std::size_t>(b)] = L.data();
    Eigen::VectorXd& inv = inverse_diagonals[static_cast<std::size_t>(b)];
    inv = L.diagonal().cwiseInverse();
    kept.factor[static_cast<std::size_t>(b)] = L.data();
    kept.inverse_diagonal[static_cast<std::size_t>(b)] = inv.data();
    wrong_diagonals[static_cast<std::size_t>(b)] = 2.0 * inv;
    wrong.factor[static_cast<std::size_t>(b)] = L.data();
    wrong.inverse_diagonal[static_cast<std::size_t>(b)] = wrong_diagonals[static_cast<std::size_t>(b)].data();
  }
  double wrong_effect = std::numeric_limits<double>::infinity();
  double worst = 0.0, effect = 0.0;
  for (int t = 0; t < 2; ++t) {
    const system::State s = test::random_state(scene, 500 + t);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    const Solution reference = solve_with(conventional, scene, data, &shift, &modal);
    const Solution plain = solve_with(conventional, scene, data, &shift);
    effect = std::max(effect, relative_difference<SceneT>(plain, reference));
    for (int k = 0; k < 4; ++k) {
      INFO("trial " << t << ", pass " << k);
      const solvers::ModalFactors<SceneT>* m = k == 1 ? nullptr : k == 3 ? &kept : &modal;
      const Solution& ref = k == 1 ? plain : reference;
      for (const Solution& c : {solve_with(sd, scene, data, &shift, m), solve_with(sg, scene, data, &shift, m),
                                solve_with(dd, scene, data, &shift, m), solve_with(dg, scene, data, &shift, m)})
        worst = std::max(worst, relative_difference<SceneT>(c, ref));
    }
    for (const Solution& c : {solve_with(sd, scene, data, &shift, &wrong), solve_with(dg, scene, data, &shift, &wrong)})
      wrong_effect = std::min(wrong_effect, relative_difference<SceneT>(c, reference));
  }
  MESSAGE("full modal blocks: largest relative difference to the conventional solve " << worst
                                                                                        << " (the blocks move the solution by "
                                                                                        << effect << ")");
  CHECK(worst <= conventional_tol);
  CHECK(effect > 1e3 * conventional_tol);
  CHECK(wrong_effect > 1e3 * conventional_tol);
}

}  // namespace

TEST_CASE("full modal blocks: both condensed solvers, both forms, equal the conventional solve") {
  check_full_modal_blocks(scenes::make_pendulum_chain<10, 16>(scenes::make_link<16>({})));
  const body::FlexibleBodyModel<16, double> link16 = scenes::make_link<16>({});
  const body::FlexibleBodyModel<4, double> link4 = scenes::make_link<4>({});
  check_full_modal_blocks(test::rssr_four_bar(link16, link4, link16));
}

TEST_CASE("Gram form: automatic takes it from gram_min_modes modes on, never on a rigid body") {
  using Chain8 = scenes::PendulumChain<2, 8>;
  using Chain32 = scenes::PendulumChain<2, 32>;
  using Rigid = scenes::PendulumChain<2, 0>;
  static_assert(solvers::gram_min_modes > 8 && solvers::gram_min_modes <= 32);
  CHECK_FALSE(solvers::uses_gram<Chain8, 0, CondensationForm::automatic>);
  CHECK(solvers::uses_gram<Chain32, 0, CondensationForm::automatic>);
  CHECK(solvers::uses_gram<Chain8, 1, CondensationForm::gram>);
  CHECK_FALSE(solvers::uses_gram<Chain32, 1, CondensationForm::direct>);
  CHECK_FALSE(solvers::uses_gram<Rigid, 0, CondensationForm::gram>);
}

TEST_CASE("Gram form equals the direct form: ten-link chains, 4, 16 and 32 modes") {
  check_forms_agree(scenes::make_pendulum_chain<10, 4>(scenes::make_link<4>({})));
  check_forms_agree(scenes::make_pendulum_chain<10, 16>(scenes::make_link<16>({})));
  check_forms_agree(scenes::make_pendulum_chain<10, 32>(scenes::make_link<32>({})));
}

TEST_CASE("Gram form equals the direct form: closed loop, every joint kind, mixed mode counts") {
  namespace hana = boost::hana;
  using joints::ground;
  const body::FlexibleBodyModel<16, double> link16 = scenes::make_link<16>({});
  const body::FlexibleBodyModel<4, double> link4 = scenes::make_link<4>({});
  const body::FlexibleBodyModel<0, double> rigid = scenes::make_link<0>({});
  // Spatial RSSR four-bar: the closure joint (to the ground, side j) is eliminated last.
  check_forms_agree(test::rssr_four_bar(link16, link4, link16));
  // Revolute, prismatic, fixed and spherical rows on flexible bodies, and a rigid end body.
  check_forms_agree(system::make_scene(
      hana::make_tuple(link16, link16, link16, rigid),
      hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Prismatic<0, 1>{1, 0, {}},
                       joints::Fixed<1, 2>{1, 0, {}}, joints::Spherical<2, 3>{1, 0, {}}),
      hana::make_tuple(effects::Gravity{})));
}

TEST_CASE("Gram form: a new scene at the address of an old one gets its own Gram blocks") {
  // The Gram blocks are cached per scene; a scene destroyed and another built in its place (same
  // address, other links) must not reuse them. Scene::instance_id keys the cache.
  const body::FlexibleBodyModel<16, double> short_link = scenes::make_link<16>({});
  scenes::LinkSpec long_spec;
  long_spec.length = 1.5;
  const body::FlexibleBodyModel<16, double> long_link = scenes::make_link<16>(long_spec);
  using SceneT = scenes::PendulumChain<3, 16>;
  std::optional<SceneT> slot;
  slot.emplace(scenes::make_pendulum_chain<3, 16>(short_link));
  const SceneT* first_address = &*slot;
  solvers::CondensedStructured<SceneT, CondensationForm::gram> reused(*slot);
  {
    system::SceneData<SceneT> data(*slot);
    const system::State s = test::random_state(*slot, 11);
    REQUIRE(system::evaluate(*slot, data, s.q, s.v) == Status::ok);
    solve_with(reused, *slot, data, nullptr);
  }
  slot.reset();
  slot.emplace(scenes::make_pendulum_chain<3, 16>(long_link));
  REQUIRE(&*slot == first_address);
  system::SceneData<SceneT> data(*slot);
  const system::State s = test::random_state(*slot, 12);
  REQUIRE(system::evaluate(*slot, data, s.q, s.v) == Status::ok);
  solvers::CondensedStructured<SceneT, CondensationForm::direct> fresh(*slot);
  const Solution a = solve_with(reused, *slot, data, nullptr), b = solve_with(fresh, *slot, data, nullptr);
  CHECK((a.x - b.x).norm() <= tol * b.x.norm());
  CHECK((a.lambda - b.lambda).norm() <= tol * b.lambda.norm());
}
