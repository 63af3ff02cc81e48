// The sparse conventional solve (solvers/conventional_sparse.hpp), the baseline of the cost study,
// against the dense conventional solve it must equal: random states of a ten-link chain, a branched
// tree and a closed loop, with and without a modal shift (generalized-alpha's iteration matrix),
// and with a full modal block on the first body (solvers::ModalFactors).
// Both are backward-stable LU factorisations of the same matrix: 1e-10 of the solution, as in
// test_solvers_agree.
#include <doctest/doctest.h>

#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/solvers/conventional_sparse.hpp"
#include "flexcond/system/evaluate.hpp"
#include "support/four_bar.hpp"
#include "support/random_state.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {
constexpr int NM = 4;

template <class SceneT>
void check_against_dense(const SceneT& scene) {
  system::SceneData<SceneT> data(scene);
  solvers::Conventional<SceneT> dense(scene);
  solvers::ConventionalSparse<SceneT> sparse(scene);
  solvers::ShiftVector<SceneT> shift = solvers::ShiftVector<SceneT>::Zero();
  for (int b = 0; b < SceneT::num_bodies; ++b)
    for (int i = 0; i < SceneT::nm[0]; ++i) shift[SceneT::v_offset(b) + 6 + i] = 0.1 * (i + 1);
  // A full block on body 0: L lower with a positive diagonal and coupling entries, garbage above.
  Eigen::Matrix<double, NM, NM> L = Eigen::Matrix<double, NM, NM>::Zero();
  for (int i = 0; i < NM; ++i)
    for (int k = 0; k < NM; ++k) L(i, k) = k > i ? 1e3 : i == k ? 1.0 + 0.3 * i : 0.2 * (i - k) - 0.1 * k;  // above: not read
  solvers::ModalFactors<SceneT> modal, clean;
  modal.factor[0] = L.data();
  const Eigen::Matrix<double, NM, NM> L_clean = L.triangularView<Eigen::Lower>();
  clean.factor[0] = L_clean.data();
  for (int t = 0; t < 3; ++t) {
    const system::State s = test::random_state(scene, 200 + t);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    const solvers::ShiftVector<SceneT>* const shifts[2] = {nullptr, &shift};
    for (int k = 0; k < 3; ++k) {
      const solvers::ShiftVector<SceneT>* sh = shifts[k > 0];
      const solvers::ModalFactors<SceneT>* m = k == 2 ? &modal : nullptr;
      Eigen::VectorXd f(SceneT::nv);
      solvers::gather_forces(data, f);
      Eigen::VectorXd x0(SceneT::nv), x1(SceneT::nv), l0(SceneT::nc), l1(SceneT::nc);
      REQUIRE(dense.factor(scene, data, sh, m) == Status::ok);
      REQUIRE(dense.substitute(scene, f, data.gamma, x0, l0) == Status::ok);
      REQUIRE(sparse.factor(scene, data, sh, m) == Status::ok);
      REQUIRE(sparse.substitute(scene, f, data.gamma, x1, l1) == Status::ok);
      INFO("trial " << t << (sh ? ", shifted" : "") << (m ? ", full modal block" : ""));
      CHECK((x1 - x0).norm() <= 1e-10 * x0.norm());
      CHECK((l1 - l0).norm() <= 1e-10 * l0.norm());
      if (m) {  // what lies above L's diagonal is not read: the same solve with it zeroed
        Eigen::VectorXd x2(SceneT::nv), l2(SceneT::nc);
        REQUIRE(dense.factor(scene, data, sh, &clean) == Status::ok);
        REQUIRE(dense.substitute(scene, f, data.gamma, x2, l2) == Status::ok);
        CHECK((x2 - x0).norm() <= 1e-14 * x0.norm());
      }
    }
  }
  MESSAGE("sparse augmented matrix: " << sparse.nonzeros() << " stored entries of " << SceneT::nv + SceneT::nc << "^2");
}
}  // namespace

TEST_CASE("sparse conventional solve equals the dense one: chain, tree, closed loop") {
  const body::FlexibleBodyModel<NM, double> link = scenes::make_link<NM>({});
  check_against_dense(scenes::make_pendulum_chain<10, NM>(link));
  using joints::ground;
  auto tree = system::make_scene(hana::make_tuple(link, link, link),
                                 hana::make_tuple(joints::Revolute<ground, 0>{0, 0, {}}, joints::Revolute<0, 1>{1, 0, {}},
                                                  joints::Spherical<0, 2>{1, 0, {}}),
                                 hana::make_tuple(effects::Gravity{}));
  check_against_dense(tree);
  check_against_dense(test::rssr_four_bar(link));
}
