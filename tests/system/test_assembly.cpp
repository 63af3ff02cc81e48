// Assembly from a rough pose (system/assembly.hpp): the ten-link chain 5 cm and 0.05 rad off in
// every body, the spatial four-bar and the planar four-bar of revolute joints (redundant rows in
// 3D) reach their joints to 1e-12, checked by an evaluation of their own; the velocity correction
// is the mass-orthogonal projection; a fixed pose stays bit for bit; an unreachable pose is
// refused with the state untouched.
#include <doctest/doctest.h>

#include <Eigen/SVD>
#include <cfloat>
#include <cstring>
#include <random>

#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed_dense.hpp"
#include "flexcond/solvers/condensed_structured.hpp"
#include "flexcond/solvers/conventional.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/solvers/conventional_sparse.hpp"
#include "flexcond/system/assembly.hpp"
#include "flexcond/system/dependent_rows.hpp"
#include "flexcond/system/energy.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/minimum_norm_reactions.hpp"
#include "support/check_untouched.hpp"
#include "support/four_bar.hpp"

using namespace flexcond;

namespace {
/// Every body moved by up to `offset` (m) and turned by up to `angle` (rad) about a random axis;
/// velocities random O(1) (rigid and modal rates).
template <class SceneT>
system::State<SceneT> roughen(const system::State<SceneT>& s0, unsigned seed, double offset, double angle) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  system::State<SceneT> s = s0;
  for (int b = 0; b < SceneT::num_bodies; ++b) {
    for (int i = 0; i < 3; ++i) s.position(b)[i] += offset * u(gen);
    const Vector3d axis = Vector3d(u(gen), u(gen), u(gen)).normalized();
    s.set_rotation(b, (s.rotation(b) * Eigen::Quaterniond(Eigen::AngleAxisd(angle * u(gen), axis))).normalized());
  }
  for (int i = 0; i < SceneT::nv; ++i) s.v[i] = u(gen);
  return s;
}

/// max |c(q)| and max |Phi_q v + c_t| from an evaluation of the test's own.
template <class SceneT>
std::pair<double, double> violations(const SceneT& scene, const system::State<SceneT>& s) {
  system::SceneData<SceneT> data(scene);
  data.time = s.t;
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  VectorX<double> c_dot(SceneT::nc);
  system::constraint_rate(data, s.v, c_dot);
  return {data.value.cwiseAbs().maxCoeff(), c_dot.cwiseAbs().maxCoeff()};
}

/// The mass matrix at s (the augmented matrix's leading block).
template <class SceneT>
MatrixX<double> mass_matrix(const SceneT& scene, const system::State<SceneT>& s) {
  system::SceneData<SceneT> data(scene);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  MatrixX<double> m(SceneT::nv + SceneT::nc, SceneT::nv + SceneT::nc);
  solvers::assemble_augmented<SceneT>(data, nullptr, m);
  return m.topLeftCorner(SceneT::nv, SceneT::nv);
}

}  // namespace

TEST_CASE("assembly: the ten-link chain 5 cm and 0.05 rad off in every body reaches its joints") {
  const auto scene = scenes::make_pendulum_chain<10, 4>(scenes::make_link<4>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State<SceneT> exact = scenes::chain_initial_state(scene, 1.0, -0.5);
  system::State<SceneT> s = roughen(exact, 1, 0.05, 0.05);
  const system::State<SceneT> given = s;
  REQUIRE(violations(scene, s).first > 0.02);  // really rough
  const system::AssemblyReport rep = system::assemble(scene, s);
  MESSAGE("ten-link chain: " << rep.iterations << " corrections, |c| " << rep.position_residual << ", |c_dot| "
                             << rep.velocity_residual << ", moved by up to " << rep.correction << ", rank " << rep.rank);
  REQUIRE(rep.status == Status::ok);
  const auto [c, c_dot] = violations(scene, s);
  CHECK(c <= 1e-12);
  CHECK(c_dot <= 1e-12);
  CHECK(rep.position_residual == doctest::Approx(c).epsilon(1e-9));
  CHECK(rep.rank == SceneT::nc);   // a chain has no dependent rows
  CHECK(rep.iterations <= 8);      // Gauss-Newton converges quadratically from 5 cm
  CHECK(rep.correction > 0.01);
  // The modal coordinates and rates are kept by default.
  for (int b = 0; b < SceneT::num_bodies; ++b)
    for (int i = 0; i < 4; ++i) {
      CHECK(s.q[SceneT::q_offset(b) + 7 + i] == given.q[SceneT::q_offset(b) + 7 + i]);
      CHECK(s.v[SceneT::v_offset(b) + 6 + i] == given.v[SceneT::v_offset(b) + 6 + i]);
    }
  // The velocity correction dv = v_assembled - v_given is the smallest in the mass metric among those
  // that make v consistent with the modal rates kept, so dv^T M w = 0 for every consistent w that is
  // zero on the modal rates. w: the difference of two assembled velocities with the same modal rates.
  system::State<SceneT> third = s;
  for (int i = 0; i < SceneT::nv; ++i)
    if (i % (6 + 4) < 6) third.v[i] = std::sin(2.0 + i);
  REQUIRE(system::assemble(scene, third).status == Status::ok);
  const VectorX<double> w = third.v - s.v;
  const VectorX<double> dv = s.v - given.v;
  const MatrixX<double> M = mass_matrix(scene, s);
  const double orth = std::abs(dv.dot(M * w)) / (std::sqrt(dv.dot(M * dv)) * std::sqrt(w.dot(M * w)));
  MESSAGE("|dv^T M w| / (|dv|_M |w|_M) = " << orth);
  CHECK(orth <= 1e-10);
}

TEST_CASE("assembly: a fixed pose stays bit for bit; a pose the joints cannot take is refused untouched") {
  const auto scene = scenes::make_pendulum_chain<10, 4>(scenes::make_link<4>({}));
  using SceneT = std::decay_t<decltype(scene)>;
  const system::State<SceneT> exact = scenes::chain_initial_state(scene, 1.0, -0.5);
  system::State<SceneT> s = roughen(exact, 2, 0.05, 0.05);
  // Body 0 back on its pivot, turning about it, and kept so (its velocity too): the rest moves.
  s.position(0) = exact.position(0);
  s.set_rotation(0, exact.rotation(0));
  s.v.segment<6>(0) << 0.0, 0.0, 0.0, 0.0, 0.0, 0.3;  // turning about its pivot axis (body z = global z)
  const system::State<SceneT> given = s;
  system::AssemblyOptions opt;
  system::fix_pose<SceneT>(opt, 0);
  const system::AssemblyReport fixed = system::assemble(scene, s, opt);
  MESSAGE("body 0 fixed: " << to_string(fixed.status) << ", " << fixed.iterations << " corrections, |c| "
                           << fixed.position_residual << ", |c_dot| " << fixed.velocity_residual);
  REQUIRE(fixed.status == Status::ok);
  CHECK(std::memcmp(s.q.data(), given.q.data(), sizeof(double) * 7) == 0);
  CHECK(std::memcmp(s.v.data(), given.v.data(), sizeof(double) * 6) == 0);
  CHECK(violations(scene, s).first <= 1e-12);
  // Body 0 fixed 5 cm off its pivot: no motion of the others can close joint 0.
  system::State<SceneT> off = given;
  off.position(0).x() += 0.05;
  const system::State<SceneT> before = off;
  const system::AssemblyReport rep = system::assemble(scene, off, opt);
  MESSAGE("unreachable: " << to_string(rep.status) << " after " << rep.iterations << ", |c| " << rep.position_residual);
  CHECK(rep.status == Status::not_converged);
  CHECK(rep.position_residual >= 0.04);
  test::check_untouched(before, off);
  // Bad input named.
  system::AssemblyOptions wrong;
  wrong.fixed.assign(3, true);
  CHECK_THROWS_WITH_AS(system::assemble(scene, off, wrong), doctest::Contains("one entry per velocity coordinate"),
                       std::invalid_argument);
}

TEST_CASE("assembly: the spatial four-bar and the planar four-bar (dependent rows in 3D) from rough poses") {
  const body::FlexibleBodyModel<4, double> link = scenes::make_link<4>({});
  {
    const auto scene = test::rssr_four_bar(link);
    using SceneT = std::decay_t<decltype(scene)>;
    system::State<SceneT> s = roughen(test::four_bar_square(scene), 3, 0.05, 0.05);
    const system::AssemblyReport rep = system::assemble(scene, s);
    MESSAGE("RSSR four-bar: " << rep.iterations << " corrections, rank " << rep.rank << " of " << SceneT::nc);
    REQUIRE(rep.status == Status::ok);
    CHECK(rep.rank == SceneT::nc);
    const auto [c, c_dot] = violations(scene, s);
    CHECK(c <= 1e-12);
    CHECK(c_dot <= 1e-12);
  }
  {
    const auto scene = test::planar_four_bar(link);
    using SceneT = std::decay_t<decltype(scene)>;
    static_assert(SceneT::nc == 20);
    const system::State<SceneT> rough = roughen(test::four_bar_square(scene), 4, 0.05, 0.05);
    // The dependent rows are those of the rigid motion: out-of-plane modal rates, kept as given,
    // leave velocity rows no rigid rate can satisfy (refused, the state untouched) ...
    system::State<SceneT> s = rough;
    const system::AssemblyReport kept = system::assemble(scene, s);
    MESSAGE("planar four-bar, modal rates kept: " << to_string(kept.status) << ", |c_dot| " << kept.velocity_residual);
    CHECK(kept.status == Status::not_converged);
    CHECK(kept.velocity_residual > 1e-3);
    test::check_untouched(rough, s);
    // ... with the modal rates at rest the rigid rates assemble, and corrected with the rest they do too.
    for (int b = 0; b < 3; ++b) s.v.segment<4>(SceneT::v_offset(b) + 6).setZero();
    for (bool adjust : {false, true}) {
      system::State<SceneT> x = adjust ? rough : s;
      system::AssemblyOptions opt;
      opt.adjust_modes = adjust;
      const system::AssemblyReport rep = system::assemble(scene, x, opt);
      MESSAGE("planar four-bar, adjust_modes " << adjust << ": " << rep.iterations << " corrections, rank " << rep.rank
                                               << " of " << SceneT::nc << ", |c| " << rep.position_residual << ", |c_dot| "
                                               << rep.velocity_residual);
      REQUIRE(rep.status == Status::ok);
      CHECK(rep.rank == (adjust ? SceneT::nc : 17));  // the modal columns make every row independent
      const auto [c, c_dot] = violations(scene, x);
      CHECK(c <= 1e-12);
      CHECK(c_dot <= 1e-12);
    }
  }
}

TEST_CASE("dependent rows: the rigid planar four-bar in 3D runs once they are removed, every solver agrees") {
  // Rigid links: the out-of-plane rows of the four revolute joints repeat each other, three of
  // the 20 depend on the rest (rank 17 for 18 coordinates, one degree of freedom). Gravity has an
  // out-of-plane part, so the out-of-plane reactions are statically indeterminate.
  auto scene = test::planar_four_bar(scenes::make_link<0>({}), Vector3d(0.0, -9.81, -4.0));
  using SceneT = std::decay_t<decltype(scene)>;
  system::State<SceneT> s = test::four_bar_square(scene, 0.5);
  REQUIRE(system::assemble(scene, s).status == Status::ok);
  system::SceneData<SceneT> data(scene);
  solvers::CondensedStructured<SceneT> structured(scene);
  system::evaluate(scene, data, s.q, s.v);
  CHECK(structured.solve(scene, data) == Status::singular_matrix);  // as it stands

  const system::DependentRows d = system::dependent_rows(scene, s);
  CHECK(d.rows == 20);
  CHECK(d.rank == 17);
  REQUIRE(d.dependent.size() == 3);
  for (const system::ConstraintRow& r : d.dependent) {
    MESSAGE("dependent: joint " << r.joint << " row " << r.row);
    CHECK(r.row >= 2);  // an out-of-plane row: z of the point (2) or a perpendicularity (3, 4)
  }
  REQUIRE(system::remove_dependent_rows(scene, d) == 3);

  // Every solver: the same accelerations and the same multipliers, zero in the removed rows.
  const auto solve_with = [&](auto solver) {
    system::SceneData<SceneT> x(scene);
    system::evaluate(scene, x, s.q, s.v);
    REQUIRE(solver.solve(scene, x) == Status::ok);
    return std::make_pair(VectorX<double>(x.v_dot), VectorN<double, SceneT::nc>(x.lambda));
  };
  const auto [a_s, l_s] = solve_with(solvers::CondensedStructured<SceneT>(scene));
  for (const auto& [a, l] : {solve_with(solvers::CondensedDense<SceneT>(scene)), solve_with(solvers::Conventional<SceneT>(scene)),
                             solve_with(solvers::ConventionalSparse<SceneT>(scene))}) {
    // Round-off against the scale gravity sets (10 m/s^2; the net accelerations are smaller).
    CHECK((a - a_s).norm() <= 1e-10 * (a_s.norm() + 10.0));
    CHECK((l - l_s).norm() <= 1e-10 * l_s.norm());
  }
  for (const system::ConstraintRow& r : d.dependent) CHECK(l_s[SceneT::row_offset(r.joint) + r.row] == 0.0);

  {  // The values-only evaluation (system::JointDepth::values) at another state: c as a full
     // evaluation there gives it, the removed rows zero, and the joints' Jacobian blocks (all
     // built-in) left as the first evaluation formed them.
    system::SceneData<SceneT> x(scene), fresh(scene);
    REQUIRE(system::evaluate(scene, x, s.q, s.v) == Status::ok);
    const auto first = x.joints;
    system::State<SceneT> moved = s;
    Eigen::VectorXd dq(SceneT::nv);
    for (int i = 0; i < SceneT::nv; ++i) dq[i] = 0.05 * std::sin(1.0 + 3.0 * i);
    system::retract<SceneT>(moved.q, dq);
    REQUIRE(system::evaluate_kinematics<system::JointDepth::values>(scene, x, moved.q, moved.v) == Status::ok);
    REQUIRE(system::evaluate(scene, fresh, moved.q, moved.v) == Status::ok);
    CHECK(fresh.value.cwiseAbs().maxCoeff() > 1e-3);  // moved off the manifold: the comparison can fail
    CHECK((x.value - fresh.value).cwiseAbs().maxCoeff() <= 1e-15 * fresh.value.cwiseAbs().maxCoeff());
    for (const system::ConstraintRow& r : d.dependent) CHECK(x.value[SceneT::row_offset(r.joint) + r.row] == 0.0);
    static_for<SceneT::num_joints>([&](auto jc) {
      constexpr int j = decltype(jc)::value;
      CHECK(boost::hana::at_c<j>(x.joints).Jy_i == boost::hana::at_c<j>(first).Jy_i);
      CHECK(boost::hana::at_c<j>(x.joints).Jy_j == boost::hana::at_c<j>(first).Jy_j);
      CHECK(boost::hana::at_c<j>(x.joints).value == boost::hana::at_c<j>(fresh.joints).value);
    });
    // With the rates (JointDepth::values_and_rates): c_dot as Phi_q v of the full evaluation
    // (round-off of sums of order-one terms: 1e-13 of the largest), the removed rows zero, the
    // blocks still the first.
    REQUIRE(system::evaluate_kinematics<system::JointDepth::values_and_rates>(scene, x, moved.q, moved.v) == Status::ok);
    VectorN<double, SceneT::nc> rate;
    system::constraint_rate(fresh, moved.v, rate);
    CHECK(rate.cwiseAbs().maxCoeff() > 1e-3);
    CHECK((x.rate - rate).cwiseAbs().maxCoeff() <= 1e-13 * rate.cwiseAbs().maxCoeff());
    CHECK((x.value - fresh.value).cwiseAbs().maxCoeff() <= 1e-15 * fresh.value.cwiseAbs().maxCoeff());
    for (const system::ConstraintRow& r : d.dependent) CHECK(x.rate[SceneT::row_offset(r.joint) + r.row] == 0.0);
    static_for<SceneT::num_joints>([&](auto jc) {
      constexpr int j = decltype(jc)::value;
      CHECK(boost::hana::at_c<j>(x.joints).Jy_i == boost::hana::at_c<j>(first).Jy_i);
    });
  }

  // The minimum-norm reactions: the same constraint forces, orthogonal to the null space of
  // Phi_q^T (an independent LU kernel), smaller than the solver's.
  const VectorX<double> l_min = system::minimum_norm_multipliers(scene, s, l_s);
  const SceneT every = [&] {
    SceneT c = scene;
    system::remove_dependent_rows(c, system::DependentRows{});
    return c;
  }();
  system::SceneData<SceneT> all(every);
  system::evaluate_kinematics(every, all, s.q, s.v);
  const MatrixX<double> J = system::constraint_jacobian(all);
  CHECK((J.transpose() * (l_min - l_s)).norm() <= 1e-10 * (J.transpose() * l_s).norm());
  const MatrixX<double> N = Eigen::FullPivLU<MatrixX<double>>(J.transpose()).kernel();
  REQUIRE(N.cols() == 3);
  CHECK((N.transpose() * l_min).norm() <= 1e-10 * l_min.norm());
  CHECK(l_min.norm() < l_s.norm());
  MESSAGE("reactions: solver |lambda| " << l_s.norm() << ", minimum norm " << l_min.norm());
  // Against a complete orthogonal decomposition of Phi_q^T (another factorisation).
  const VectorX<double> l_cod = Eigen::CompleteOrthogonalDecomposition<MatrixX<double>>(J.transpose()).solve(J.transpose() * l_s);
  CHECK((l_cod - l_min).norm() <= 1e-10 * l_min.norm());

  // The same whichever rows are removed: out-of-plane rows of the two moving joints instead (joint
  // 1: z of the point and a perpendicularity, joint 2: a perpendicularity) leave rows of rank 17
  // too; the solver's multipliers split the load differently, the least-norm ones do not.
  SceneT other = every;
  const system::DependentRows alternative{17, 20, {{1, 2}, {1, 4}, {2, 4}}};
  {
    MatrixX<double> kept(17, SceneT::nv);
    for (int g = 0, k = 0; g < SceneT::nc; ++g)
      if (g != SceneT::row_offset(1) + 2 && g != SceneT::row_offset(1) + 4 && g != SceneT::row_offset(2) + 4) kept.row(k++) = J.row(g);
    REQUIRE(Eigen::FullPivLU<MatrixX<double>>(kept).rank() == 17);
  }
  REQUIRE(system::remove_dependent_rows(other, alternative) == 3);
  system::SceneData<SceneT> xo(other);
  system::evaluate(other, xo, s.q, s.v);
  solvers::CondensedStructured<SceneT> structured_other(other);
  REQUIRE(structured_other.solve(other, xo) == Status::ok);
  const VectorN<double, SceneT::nc> l_o = xo.lambda;
  CHECK((l_o - l_s).norm() > 1e-3 * l_s.norm());  // another split
  system::MinimumNormReactions<SceneT> per_frame(scene), per_frame_other(other);
  REQUIRE(per_frame.update(s, l_s) == Status::ok);
  REQUIRE(per_frame_other.update(s, l_o) == Status::ok);
  CHECK(per_frame.rank() == 17);
  CHECK((per_frame.multipliers() - l_min).norm() <= 1e-12 * l_min.norm());
  CHECK((per_frame_other.multipliers() - l_min).norm() <= 1e-10 * l_min.norm());
  // The ground pivots carry the whole out-of-plane weight (the motion is planar: no acceleration
  // along z), from either set of multipliers. reaction<0>: the wrench on link 0 (side j);
  // reaction<3>: the wrench on the ground (side j is the ground).
  const double weight_z = 3 * body::model_of(boost::hana::at_c<0>(scene.bodies)).mass * -4.0;
  for (const auto* r : {&per_frame, &per_frame_other}) {
    const system::Wrench<double> w0 = r->reaction<0>(), w3 = r->reaction<3>();
    CHECK((w0.force - w3.force).z() == doctest::Approx(-weight_z).epsilon(1e-9));
    // Joint by joint the least-norm split is the same for both.
    CHECK((w0.force - per_frame.reaction<0>().force).norm() <= 1e-9 * std::abs(weight_z));
    CHECK((w3.torque - per_frame.reaction<3>().torque).norm() <= 1e-9 * std::abs(weight_z));
  }
  MESSAGE("out-of-plane pivot forces, least norm: " << per_frame.reaction<0>().force.z() << " and "
                                                    << per_frame.reaction<3>().force.z() << " N; solver's: "
                                                    << system::joint_reaction<0>(scene, data, l_s).force.z());

  // Stepping: RK4 with each solver follows the same motion; energy is kept (rigid, no damping).
  const auto run = [&](auto tag) {
    using Solver = typename decltype(tag)::type;
    integrators::RK4<SceneT, Solver> rk4(scene);
    system::SceneData<SceneT> x(scene);
    system::State<SceneT> y = s;
    for (int i = 0; i < 2000; ++i) REQUIRE(rk4.step(scene, x, y, 2.5e-4).status == Status::ok);
    return y;
  };
  const system::State<SceneT> ys = run(std::type_identity<solvers::CondensedStructured<SceneT>>{});
  const system::State<SceneT> yc = run(std::type_identity<solvers::Conventional<SceneT>>{});
  CHECK((ys.q - yc.q).norm() <= 1e-9);
  CHECK((ys.q - s.q).norm() > 0.1);  // it moved
  system::SceneData<SceneT> e0(scene), e1(scene);
  system::evaluate(scene, e0, s.q, s.v);
  system::evaluate(scene, e1, ys.q, ys.v);
  const double E0 = system::energy(scene, e0, s.q, s.v).total(), E1 = system::energy(scene, e1, ys.q, ys.v).total();
  CHECK(std::abs(E1 - E0) <= 1e-6 * std::abs(system::energy(scene, e0, s.q, s.v).kinetic + 1.0));

  // Flexible links: the modal columns make every row independent, nothing to remove.
  const auto flexible = test::planar_four_bar(scenes::make_link<4>({}));
  using FlexT = std::decay_t<decltype(flexible)>;
  system::State<FlexT> f = test::four_bar_square(flexible, 0.5);
  REQUIRE(system::assemble(flexible, f).status == Status::ok);
  const system::DependentRows fd = system::dependent_rows(flexible, f);
  CHECK(fd.rank == 20);
  CHECK(fd.dependent.empty());
}

TEST_CASE("the iteration right-hand side is the residual plus W times the iterate, and solves to the same iterate") {
  // With W = [M + diag(shift), Phi_q^T; Phi_q, -E] factored at this evaluation (E: the removed
  // rows' unit pivots), x_k + W^-1 r(x_k, lambda_k) = W^-1 (f + shift x_k, gamma - E lambda_k)
  // (system::iteration_rhs). Checked against W assembled (solvers::assemble_augmented): the
  // right-hand side equals r + W z_k to the round-off of the product, and the two solves agree to
  // what the condition number of W lets them.
  const auto check = [](const auto& scene, const auto& s, bool removed) {
    using SceneT = std::decay_t<decltype(scene)>;
    constexpr int nv = SceneT::nv, nc = SceneT::nc;
    system::SceneData<SceneT> data(scene);
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    solvers::ShiftVector<SceneT> shift = solvers::ShiftVector<SceneT>::Zero();
    static_for<SceneT::num_bodies>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      for (int i = 0; i < SceneT::nm[b]; ++i) shift[SceneT::v_offset(b) + 6 + i] = 0.3 + 0.7 * i;
    });
    solvers::CondensedStructured<SceneT> solver(scene);
    REQUIRE(solver.factor(scene, data, &shift) == Status::ok);
    VectorX<double> x_k(nv), l_k(nc), r_v(nv), r_c(nc), f_v(nv), f_c(nc);
    for (int i = 0; i < nv; ++i) x_k[i] = 3.0 * std::sin(0.7 * i + 0.2);
    for (int i = 0; i < nc; ++i) l_k[i] = 40.0 * std::cos(1.3 * i);  // the removed rows' too
    system::dynamic_residual(data, x_k, l_k, r_v, r_c);
    system::iteration_rhs(scene, data, shift, x_k, l_k, f_v, f_c);
    MatrixX<double> W(nv + nc, nv + nc);
    solvers::assemble_augmented(data, &shift, W);
    int rows = 0;
    system::for_each_removed_row(scene, [&](int g, auto, int) {
      W(nv + g, nv + g) = -1.0;
      ++rows;
    });
    CHECK(rows == (removed ? 3 : 0));
    VectorX<double> z_k(nv + nc), r(nv + nc), b(nv + nc);
    z_k << x_k, l_k;
    r << r_v, r_c;
    b << f_v, f_c;
    const VectorX<double> Wz = W * z_k;
    // The product's round-off: a few eps of |W| |z_k| row by row.
    const double scale = (W.cwiseAbs() * z_k.cwiseAbs()).maxCoeff();
    CHECK((r + Wz - b).cwiseAbs().maxCoeff() <= 1e-14 * scale);
    // Both solves with the structured factorisation.
    VectorX<double> dx(nv), dl(nc), x2(nv), l2(nc);
    REQUIRE(solver.substitute(scene, r_v, r_c, dx, dl) == Status::ok);
    REQUIRE(solver.substitute(scene, f_v, f_c, x2, l2) == Status::ok);
    VectorX<double> z1(nv + nc), z2(nv + nc);
    z1 << x_k + dx, l_k + dl;
    z2 << x2, l2;
    CHECK(dx.norm() > 1e-2 * z1.norm());  // a correction of size: the comparison can fail
    const Eigen::JacobiSVD<MatrixX<double>> svd(W);
    const double cond = svd.singularValues()(0) / svd.singularValues()(nv + nc - 1);
    const double gap = (z2 - z1).norm() / z1.norm();
    MESSAGE("iterates apart " << gap << " relative; cond(W) " << cond);
    // Both solves are backward stable, and r = f - M x_k - Phi^T lambda_k carries the rounding of
    // terms of the size of |W| |z_k|: forward errors of cond(W) eps |z_k| times a norm-wise
    // constant (measured 1.1e-12 and 5e-13 at cond(W) 127 and 202; 100 allowed for the constant).
    CHECK(gap <= 100.0 * cond * DBL_EPSILON * z_k.norm() / z1.norm());
  };
  {
    const auto scene = scenes::make_pendulum_chain<3, 4>(scenes::make_link<4>({}));
    system::State s = scenes::chain_initial_state(scene);
    for (int i = 0; i < scene.nv; ++i) s.v[i] = 0.5 * std::cos(0.3 * i);
    check(scene, s, false);
  }
  {
    auto scene = test::planar_four_bar(scenes::make_link<0>({}), Vector3d(0.0, -9.81, -4.0));
    using SceneT = std::decay_t<decltype(scene)>;
    system::State<SceneT> s = test::four_bar_square(scene, 0.5);
    REQUIRE(system::assemble(scene, s).status == Status::ok);
    REQUIRE(system::remove_dependent_rows(scene, system::dependent_rows(scene, s)) == 3);
    check(scene, s, true);
  }
}
