// The inertia models of effects/inertia_coupling.hpp (body::InertiaCoupling):
// - a scene that names none runs the full model, bit for bit the same as naming it;
// - constant: the mass blocks do not depend on the modal coordinates; first order: they are
//   affine in them (M(a) + M(-a) = 2 M(0)), where the full model's are not; their linear part
//   M_first(a) - M_first(0) is the odd part (M_full(a) - M_full(-a)) / 2 of the full model
//   (quadratic in a), and not zero; the first-order forces are affine in a as well;
// - each level is the exact equation of motion of its own kinetic energy, so each conserves energy
//   (a spinning two-link chain on a frictionless pivot, the outer link vibrating, no gravity, RK4): drift below 1e-9 of
//   the energy over 0.2 s (measured 7.1e-11 to 8.0e-11: RK4's truncation); without the elastic
//   quadratic velocity terms the energy is not conserved (drift above 1e-6, measured 2.9e-5).
#include <doctest/doctest.h>

#include <cmath>

#include "flexcond/effects/inertia_coupling.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/scenes/link_spec.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "support/energy.hpp"
#include "support/runs.hpp"

using namespace flexcond;
using body::InertiaCoupling;
namespace hana = boost::hana;

namespace {
constexpr int NM = 4;

const body::FlexibleBodyModel<NM, double>& link() {
  static const body::FlexibleBodyModel<NM, double> l = scenes::make_link<NM>({});
  return l;
}

/// Two links in a chain on a frictionless pivot, no gravity.
template <class... E>
auto pinned(E... e) {
  return scenes::make_pendulum_chain<2, NM>(link(), hana::make_tuple(effects::Gravity{Vector3d::Zero()}, e...));
}

/// The straight chain spinning rigidly at 20 rad/s about the pivot, the outer link bent and
/// vibrating (its modes leave its root, the reference node, in place: the state is consistent).
/// The outer link's frame moves, so its elastic quadratic velocity terms do work.
template <class SceneT>
system::State<SceneT> spinning(const SceneT& scene) {
  system::State<SceneT> s = scenes::chain_initial_state(scene);
  const double w = 20.0;
  s.angular_velocity(0) = Vector3d(0, 0, w);
  s.angular_velocity(1) = Vector3d(0, 0, w);
  s.velocity(1) = Vector3d(0, w * 1.0, 0);
  s.template modes<1>() << 2e-3, -1e-3, 5e-4, 2e-4;
  s.template modal_velocities<1>() << 0.3, -0.2, 0.1, 0.05;
  return s;
}

template <class SceneT>
double energy_drift(const SceneT& scene, double t_end, double h) {
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = spinning(scene);
  typename integrators::RK4<SceneT>::Options o;
  o.project = false;  // nothing but the equations of motion acts on the state
  integrators::RK4<SceneT> rk4(scene, o);
  const test::EnergyDrift r = test::energy_drift(scene, s, std::lround(t_end / h), 1,
                                                 [&](system::State<SceneT>& st) { return rk4.step(scene, data, st, h); });
  return r.drift() / r.e0;
}

template <class SceneT>
std::pair<Matrix6d, Eigen::Matrix<double, 6, NM>> masses(const SceneT& scene, const Eigen::Matrix<double, NM, 1>& a) {
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = spinning(scene);
  s.template modes<1>() = a;
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  const auto& d = hana::at_c<1>(data.bodies);
  return {d.M_yy, d.M_ya};
}
}  // namespace

TEST_CASE("inertia coupling: the default is the full model, bit for bit") {
  static_assert(std::decay_t<decltype(pinned())>::inertia_coupling == InertiaCoupling::full);
  static_assert(std::decay_t<decltype(pinned())>::quadratic_velocity);
  const auto plain = pinned();
  const auto named = pinned(effects::InertiaModel<InertiaCoupling::full>{});
  system::SceneData<std::decay_t<decltype(plain)>> dp(plain);
  system::SceneData<std::decay_t<decltype(named)>> dn(named);
  const auto s = spinning(plain);
  REQUIRE(system::evaluate(plain, dp, s.q, s.v) == Status::ok);
  REQUIRE(system::evaluate(named, dn, s.q, s.v) == Status::ok);
  const auto& a = hana::at_c<1>(dp.bodies);
  const auto& b = hana::at_c<1>(dn.bodies);
  CHECK((a.M_yy.array() == b.M_yy.array()).all());
  CHECK((a.M_ya.array() == b.M_ya.array()).all());
  CHECK((a.f_y.array() == b.f_y.array()).all());
  CHECK((a.f_a.array() == b.f_a.array()).all());
}

TEST_CASE("inertia coupling: constant blocks do not depend on a, first-order blocks are affine in a") {
  const Eigen::Matrix<double, NM, 1> a = (Eigen::Matrix<double, NM, 1>() << 0.02, -0.01, 0.005, 0.003).finished();
  const Eigen::Matrix<double, NM, 1> z = Eigen::Matrix<double, NM, 1>::Zero();
  const auto constant = pinned(effects::InertiaModel<InertiaCoupling::constant>{});
  CHECK((masses(constant, a).first.array() == masses(constant, z).first.array()).all());
  CHECK((masses(constant, a).second.array() == masses(constant, z).second.array()).all());
  // M(a) + M(-a) - 2 M(0): zero to round-off at first order, the J2 term's 2 a^T J2 a in full.
  const auto curvature = [&](const auto& scene) {
    return (masses(scene, a).first + masses(scene, Eigen::Matrix<double, NM, 1>(-a)).first - 2.0 * masses(scene, z).first)
        .norm();
  };
  const double first = curvature(pinned(effects::InertiaModel<InertiaCoupling::first_order>{}));
  const double full = curvature(pinned());
  MESSAGE("|M(a) + M(-a) - 2 M(0)|: first order " << first << ", full " << full);
  CHECK(first < 1e-14 * masses(pinned(), z).first.norm());
  CHECK(full > 1e3 * first);
  CHECK(full > 0.0);
}

TEST_CASE("inertia coupling: the first-order blocks are the odd part of the full ones") {
  // The full M(a) is quadratic in a, so its odd part (M(a) - M(-a)) / 2 is exactly its linear
  // part, which is what first order keeps: M_first(a) - M_first(0) must equal it. A first order
  // that collapsed to constant (zero linear part) or kept the J2 terms (not affine) fails here.
  using ModalVector = Eigen::Matrix<double, NM, 1>;
  using Coupling = Eigen::Matrix<double, 6, NM>;
  const ModalVector a = (ModalVector() << 0.02, -0.01, 0.005, 0.003).finished();
  const ModalVector z = ModalVector::Zero();
  const auto full = pinned();
  const auto first = pinned(effects::InertiaModel<InertiaCoupling::first_order>{});
  const auto [yy_full_p, ya_full_p] = masses(full, a);
  const auto [yy_full_m, ya_full_m] = masses(full, ModalVector(-a));
  const auto [yy_first_p, ya_first_p] = masses(first, a);
  const auto [yy_first_m, ya_first_m] = masses(first, ModalVector(-a));
  const auto [yy_first_0, ya_first_0] = masses(first, z);
  const Matrix6d odd_full = 0.5 * (yy_full_p - yy_full_m), odd_first = 0.5 * (yy_first_p - yy_first_m);
  const Matrix6d linear_first = yy_first_p - yy_first_0;
  const Coupling odd_full_ya = 0.5 * (ya_full_p - ya_full_m), linear_first_ya = ya_first_p - ya_first_0;
  const double scale = yy_first_0.norm();
  MESSAGE("odd part of M_yy: " << odd_full.norm() << " (" << odd_full.norm() / scale << " of |M_yy(0)|); first order's "
                               << "linear part off it by " << (linear_first - odd_full).norm());
  // The linear part is a_j (C_j, J1_j + J1_j^T): 1e-3 .. 1e-2 of |M_yy(0)| at |a| = 0.02. The
  // three are the same sums in another order: round-off of |M_yy(0)| (1e-14 relative is ~50 eps).
  CHECK(odd_full.norm() > 1e-4 * scale);
  CHECK((odd_first - odd_full).norm() < 1e-14 * scale);
  CHECK((linear_first - odd_full).norm() < 1e-14 * scale);
  // M_ya is affine in a in every model (H_j): the same identity, and its linear part is not zero.
  CHECK(odd_full_ya.norm() > 1e-4 * ya_first_0.norm());
  CHECK((linear_first_ya - odd_full_ya).norm() < 1e-14 * ya_first_0.norm());
}

TEST_CASE("inertia coupling: first-order forces are affine in a, the full ones are not") {
  // At fixed velocities the first-order f_y, f_a are built from blocks affine in a (the R_j
  // terms and their derivatives are dropped), so f(a) + f(-a) = 2 f(0) to round-off, and f(a) -
  // f(0) is not zero (the coupling does act); the full model's forces have a quadratic part.
  using ModalVector = Eigen::Matrix<double, NM, 1>;
  using Forces = Eigen::Matrix<double, 6 + NM, 1>;
  const ModalVector a = (ModalVector() << 0.02, -0.01, 0.005, 0.003).finished();
  const auto forces = [&](const auto& scene, const ModalVector& at) {
    using SceneT = std::decay_t<decltype(scene)>;
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = spinning(scene);
    s.template modes<1>() = at;
    REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
    const auto& d = hana::at_c<1>(data.bodies);
    Forces f;
    f << d.f_y, d.f_a;
    return f;
  };
  const auto curvature_and_slope = [&](const auto& scene) {
    const Forces fp = forces(scene, a), fm = forces(scene, ModalVector(-a)), f0 = forces(scene, ModalVector::Zero());
    return std::pair<double, double>{(fp + fm - 2.0 * f0).norm() / f0.norm(), (fp - f0).norm() / f0.norm()};
  };
  const auto [first_curvature, first_slope] = curvature_and_slope(pinned(effects::InertiaModel<InertiaCoupling::first_order>{}));
  const auto [full_curvature, full_slope] = curvature_and_slope(pinned());
  MESSAGE("|f(a) + f(-a) - 2 f(0)| / |f(0)|: first order " << first_curvature << ", full " << full_curvature
                                                          << "; |f(a) - f(0)| / |f(0)|: first order " << first_slope);
  CHECK(first_curvature < 1e-13);  // round-off of f(0) (the elastic -omega^2 a cancels exactly)
  CHECK(full_curvature > 1e3 * first_curvature);
  CHECK(first_slope > 1e-3);
}

TEST_CASE("inertia coupling: every level conserves its own energy; dropping the quadratic velocity terms does not") {
  const double h = 2e-5, t_end = 0.2;  // h omega_max = 0.02 (the free-reference frequency, 1049 rad/s)
  const double full = energy_drift(pinned(), t_end, h);
  const double first = energy_drift(pinned(effects::InertiaModel<InertiaCoupling::first_order>{}), t_end, h);
  const double constant = energy_drift(pinned(effects::InertiaModel<InertiaCoupling::constant>{}), t_end, h);
  const double no_qv = energy_drift(pinned(effects::InertiaModel<InertiaCoupling::constant, false>{}), t_end, h);
  MESSAGE("relative energy drift over " << t_end << " s: full " << full << ", first order " << first << ", constant "
                                        << constant << ", constant without quadratic velocity " << no_qv);
  CHECK(full < 1e-9);
  CHECK(first < 1e-9);
  CHECK(constant < 1e-9);
  CHECK(no_qv > 1e-6);
}
