// Geometric stiffening (fem/geometric_stiffness.hpp, reduction/geometric_stiffening.hpp,
// effects/geometric_stiffening.hpp) against independent results:
// - the FE axial force of a spinning bar against N(x) = 1/2 rho A Omega^2 (L^2 - x^2) and its
//   tip stretch rho A Omega^2 L^3 / (3 EA) (theory brief section 9);
// - the geometric stiffness of a beam under end tension against the string-beam result
//   (buckling-type check: Euler load of a pinned column from K + N K_sigma);
// - the rotating cantilever (zero hub radius): flap and chord frequencies from the library's own
//   modal equations of a body spinning at Omega, linearised about the undeformed state, against
//   the table of brief section 9 for lambda = 0..12 within 0.1 %, and the first flap Southwell
//   coefficient 1.1933 within 0.1 %;
// - the same in time: the cantilever spun by a driven revolute joint at lambda = 6, its first
//   flap mode started alone, rings at the stiffened frequency with RK4 and Dormand-Prince;
// - without the effect the chord mode softens past Omega = omega_1 (the instability the effect
//   removes), and with a non-rotating, unloaded body the effect changes nothing, bit for bit;
// - the load factors of a hanging two-link chain after one solve: -g as the specific force and
//   the lower link's weight at the tip joint, and the K_G they give equals the FE projection of
//   K_sigma for the hanging chain's axial force.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "flexcond/effects/geometric_stiffening.hpp"
#include "flexcond/integrators/dopri5.hpp"
#include "flexcond/integrators/rk4.hpp"
#include "flexcond/reduction/dof_partition.hpp"
#include "flexcond/reduction/geometric_stiffening.hpp"
#include "flexcond/scenes/flexible_link.hpp"
#include "flexcond/scenes/link_derived.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/solvers/condensed.hpp"
#include "flexcond/system/evaluate.hpp"
#include "flexcond/system/state.hpp"
#include "support/runs.hpp"

using namespace flexcond;
namespace hana = boost::hana;

namespace {

// A slender square steel beam: h / L = 0.01 keeps the chord-axial Coriolis coupling (relative
// frequency shift ~ 2 Omega^2 / omega_axial^2 = 1e-4 at lambda = 12) and rotary inertia far
// below the tolerances; the table is for the inextensible Euler-Bernoulli beam.
scenes::LinkSpec slender_spec() {
  scenes::LinkSpec s;
  s.length = 1.0;
  s.elements = 40;
  s.section = fem::Section::rectangle(0.01, 0.01);
  s.beam.rotary_inertia = false;
  return s;
}
double frequency_unit(const scenes::LinkSpec& s) {  // sqrt(EI / (rho A L^4)), rad/s
  return std::sqrt(s.material.E * s.section.I_z / (s.material.rho * s.section.A * std::pow(s.length, 4)));
}

constexpr int NM = 16;
// Rotating-cantilever frequencies against the table (4-5 digits): measured worst 4.7e-4 over
// lambda = 0..12 (the 40-element, 16-mode discretisation and the h / L = 0.01 axial coupling,
// ~1e-4); bound 1e-3, twice that. (Was 5e-3: ten times the model's error.)
constexpr double FREQUENCY_TOL = 1e-3;

struct Frequencies {
  std::vector<double> flap, chord;  // rad/s, ascending
  Eigen::VectorXd first_flap_shape;  // modal coordinates of the lowest flap mode (real: flap is not gyroscopic)
};

/// Modal equations of the body spinning at omega about body z with its frame held (r_dd = 0,
/// omega_dot = 0): a_dd = f_a(a, a_dot), affine in (a, a_dot); linearised by central differences,
/// the eigenvalues of [0 I; Ka Ca] are +-i omega. Modes are told apart by their tip motion.
template <class SceneT>
Frequencies spinning_frequencies(const SceneT& scene, double omega) {
  system::SceneData<SceneT> data(scene);
  auto s = system::initial_state(scene);
  s.angular_velocity(0) = Vector3d(0, 0, omega);
  const auto f_a = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& ad) {
    auto st = s;
    st.template modes<0>() = a;
    st.template modal_velocities<0>() = ad;
    REQUIRE(system::evaluate(scene, data, st.q, st.v) == Status::ok);
    return Eigen::VectorXd(hana::at_c<0>(data.bodies).f_a);
  };
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * NM, 2 * NM);
  A.topRightCorner(NM, NM).setIdentity();
  const double eps = 1e-4;
  for (int j = 0; j < NM; ++j) {
    const Eigen::VectorXd e = eps * Eigen::VectorXd::Unit(NM, j), z = Eigen::VectorXd::Zero(NM);
    A.block(NM, j, NM, 1) = (f_a(e, z) - f_a(-e, z)) / (2 * eps);
    A.block(NM, NM + j, NM, 1) = (f_a(z, e) - f_a(z, -e)) / (2 * eps);
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  REQUIRE(es.info() == Eigen::Success);
  const auto& node = body::model_of(hana::at_c<0>(scene.bodies)).nodes[1];
  Frequencies out;
  double lowest_flap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2 * NM; ++i) {
    const std::complex<double> lam = es.eigenvalues()[i];
    if (!(lam.imag() > 1e-9 * std::abs(lam))) continue;  // oscillating modes only
    const Eigen::VectorXcd x = es.eigenvectors().col(i).head(NM);
    const Eigen::Vector3cd tip = node.Phi.template cast<std::complex<double>>() * x;
    const Eigen::Vector3cd rot = node.Psi.template cast<std::complex<double>>() * x;
    const double ux = std::abs(tip.x()), uy = std::abs(tip.y()), uz = std::abs(tip.z()), tx = std::abs(rot.x());
    if (uz > std::max({ux, uy, tx})) {
      out.flap.push_back(lam.imag());
      if (lam.imag() < lowest_flap) {  // scaled by its largest entry: real up to round-off
        lowest_flap = lam.imag();
        Eigen::Index k = 0;
        x.cwiseAbs().maxCoeff(&k);
        out.first_flap_shape = (x / x[k]).real();
      }
    }
    else if (uy > std::max({ux, uz, tx})) out.chord.push_back(lam.imag());
  }
  std::sort(out.flap.begin(), out.flap.end());
  std::sort(out.chord.begin(), out.chord.end());
  return out;
}

}  // namespace

TEST_CASE("FE: axial force of a spinning bar and its tip stretch") {
  const scenes::LinkSpec spec = slender_spec();
  const fem::BeamMesh mesh = scenes::detail::link_mesh(spec);
  const fem::FEModel fe = scenes::detail::link_fe(spec);
  // Omega_z^2 = 1 load case (index 2), clamped at node 0, solved as the set-up does.
  const Eigen::VectorXd f = -(fe.M * reduction::unit_acceleration_field(fe, 2));
  const reduction::DofPartition part = reduction::make_partition(fe.num_nodes(), 0, {});
  const reduction::PartitionedMatrix Kp = reduction::partition_matrix(fe.K, part);
  const Eigen::SimplicialLDLT<fem::SparseMatrix> K_ss(Kp.ss);
  Eigen::VectorXd f_s(part.s.size()), u = Eigen::VectorXd::Zero(fe.num_dofs());
  for (std::size_t i = 0; i < part.s.size(); ++i) f_s[static_cast<Eigen::Index>(i)] = f[part.s[i]];
  const Eigen::VectorXd u_s = K_ss.solve(f_s);
  for (std::size_t i = 0; i < part.s.size(); ++i) u[part.s[i]] = u_s[static_cast<Eigen::Index>(i)];
  const std::vector<double> N = fem::element_axial_forces(mesh, spec.material, spec.section, u);
  const double rhoA = spec.material.rho * spec.section.A, L = spec.length, EA = spec.material.E * spec.section.A;
  // Linear bar elements with consistent loads are nodally exact in 1D: the element force is the
  // mean of N(x) over the element, (1/h) int N dx = rhoA/2 (L^2 - (x_a^2 + x_a x_b + x_b^2)/3).
  double worst = 0.0;
  for (std::size_t e = 0; e < N.size(); ++e) {
    const double xa = mesh.nodes[e].x(), xb = mesh.nodes[e + 1].x();
    const double exact = 0.5 * rhoA * (L * L - (xa * xa + xa * xb + xb * xb) / 3.0);
    worst = std::max(worst, std::abs(N[e] - exact) / (0.5 * rhoA * L * L));
  }
  MESSAGE("spinning bar: element axial forces off the exact element mean by " << worst << " of N(0)");
  CHECK(worst < 1e-10);
  const double stretch = u[6 * spec.elements], exact_stretch = rhoA * L * L * L / (3.0 * EA);
  CHECK(stretch == doctest::Approx(exact_stretch).epsilon(1e-10));
}

TEST_CASE("FE: a pinned column buckles at the Euler load with K + N K_sigma") {
  // Independent of the load cases: pinned-pinned column in the x-y plane, compressive N; the
  // smallest N making K + N K_sigma(1) singular is pi^2 EI / L^2 (20 cubic elements: 1e-6).
  const scenes::LinkSpec spec = slender_spec();
  const fem::BeamMesh mesh = fem::straight_beam(Vector3d::Zero(), Vector3d(1, 0, 0), 20);
  const fem::FEModel fe = fem::assemble(mesh, spec.material, spec.section, spec.beam);
  const fem::SparseMatrix Ks = fem::assemble_geometric_stiffness(mesh, spec.section, std::vector<double>(20, -1.0));
  // Keep v and theta_z of every node, drop v at both ends (pins): K phi = P (-K_sigma(-1)) phi.
  std::vector<int> dofs;
  for (int n = 0; n <= 20; ++n) {
    if (n != 0 && n != 20) dofs.push_back(6 * n + 1);
    dofs.push_back(6 * n + 5);
  }
  const int m = static_cast<int>(dofs.size());
  Eigen::MatrixXd K(m, m), G(m, m);
  const Eigen::MatrixXd Kd(fe.K), Gd(Ks);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      K(i, j) = Kd(dofs[i], dofs[j]);
      G(i, j) = -Gd(dofs[i], dofs[j]);
    }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, G);
  const double P = es.eigenvalues().minCoeff();
  const double euler = M_PI * M_PI * spec.material.E * spec.section.I_z;
  MESSAGE("pinned column: buckling load " << P << " N against Euler's " << euler << " N");
  CHECK(P == doctest::Approx(euler).epsilon(1e-5));
}

TEST_CASE("rotating cantilever: flap and chord frequencies and the Southwell coefficient") {
  const scenes::LinkSpec spec = slender_spec();
  const auto link = scenes::make_link<NM>(spec);
  const auto kg = scenes::make_link_geometric_stiffness<NM>(spec);
  const double unit = frequency_unit(spec);
  const auto stiff = system::make_scene(hana::make_tuple(link), hana::make_tuple(),
                                        hana::make_tuple(effects::make_geometric_stiffening<0>(kg)));
  const auto plain = system::make_scene(hana::make_tuple(link), hana::make_tuple(), hana::make_tuple(effects::Gravity{Vector3d::Zero()}));

  // Brief section 9 (zero hub radius), omega / unit.
  const double lambdas[7] = {0, 2, 4, 6, 8, 10, 12};
  const double flap[7][3] = {{3.5160, 22.0345, 61.6972}, {4.1373, 22.6149, 62.2732}, {5.5850, 24.2733, 63.9668},
                             {7.3604, 26.8091, 66.6839}, {9.2568, 29.9954, 70.2930}, {11.2023, 33.6404, 74.6493},
                             {13.1702, 37.6031, 79.6145}};
  const double chord[7][2] = {{3.5160, 22.0345}, {3.6218, 22.5263}, {3.8977, 23.9415}, {4.2632, 26.1290},
                              {4.6571, 28.9089}, {5.0490, 32.1197}, {5.4270, 35.6370}};
  double worst = 0.0;
  for (int i = 0; i < 7; ++i) {
    const Frequencies f = spinning_frequencies(stiff, lambdas[i] * unit);
    REQUIRE(f.flap.size() >= 3);
    REQUIRE(f.chord.size() >= 2);
    for (int k = 0; k < 3; ++k) {
      const double rel = f.flap[k] / unit / flap[i][k] - 1.0;
      worst = std::max(worst, std::abs(rel));
      CHECK_MESSAGE(std::abs(rel) < FREQUENCY_TOL, "lambda " << lambdas[i] << " flap " << k + 1 << ": " << f.flap[k] / unit
                                                    << " against " << flap[i][k]);
    }
    for (int k = 0; k < 2; ++k) {
      const double rel = f.chord[k] / unit / chord[i][k] - 1.0;
      worst = std::max(worst, std::abs(rel));
      CHECK_MESSAGE(std::abs(rel) < FREQUENCY_TOL, "lambda " << lambdas[i] << " chord " << k + 1 << ": " << f.chord[k] / unit
                                                    << " against " << chord[i][k]);
    }
  }
  MESSAGE("rotating cantilever, lambda = 0..12: worst relative frequency error " << worst);

  // Southwell: omega^2 = omega_0^2 + S lambda^2 for the first flap mode, from a small lambda.
  const double w0 = spinning_frequencies(stiff, 0.0).flap[0] / unit;
  const double w1 = spinning_frequencies(stiff, 0.5 * unit).flap[0] / unit;
  const double S = (w1 * w1 - w0 * w0) / 0.25;
  MESSAGE("first flap Southwell coefficient " << S << " (1.1933)");
  // Relative, explicitly (doctest::Approx's unit scale would allow 2.2e-2 absolute). Measured
  // 1e-4: the table's four digits and the O(lambda^4) term at lambda = 0.5; bound 1e-3.
  CHECK(std::abs(S / 1.1933 - 1.0) < 1e-3);

  // Without stiffening the chord stiffness K - Omega^2 M_vv loses definiteness once Omega
  // passes the first clamped frequency: at lambda = 4 > 3.516 the first chord mode is gone
  // (a real eigenvalue pair, divergence) while the flap mode stays at its lambda = 0 value.
  const Frequencies f0 = spinning_frequencies(plain, 4.0 * unit);
  CHECK(std::abs(f0.flap.at(0) / unit / 3.5160 - 1.0) < FREQUENCY_TOL);
  CHECK(f0.chord.at(0) / unit > 20.0);  // the lowest oscillating chord mode is the second one
}

TEST_CASE("geometric stiffening: a non-rotating, unloaded body is not changed, bit for bit") {
  constexpr int M = 4;
  const scenes::LinkSpec spec{};
  const auto link = scenes::make_link<M>(spec);
  const auto kg = scenes::make_link_geometric_stiffness<M>(spec);
  // A straight beam: no axial force from angular acceleration or from forces at its clamped
  // root, so those cases are not stored; forces at the tip and the other loads are.
  int stored = 0;
  for (const auto& c : kg.cases) {
    CHECK((c.load < 6 || c.load > 8));     // angular acceleration
    CHECK((c.load < 12 || c.load >= 15));  // forces at the root node
    ++stored;
  }
  MESSAGE("stored load cases: " << stored);
  CHECK(stored > 0);
  const auto with = system::make_scene(hana::make_tuple(link), hana::make_tuple(),
                                       hana::make_tuple(effects::Gravity{Vector3d::Zero()}, effects::make_geometric_stiffening<0>(kg)));
  const auto without = system::make_scene(hana::make_tuple(link), hana::make_tuple(), hana::make_tuple(effects::Gravity{Vector3d::Zero()}));
  system::SceneData<std::decay_t<decltype(with)>> dw(with);
  system::SceneData<std::decay_t<decltype(without)>> dn(without);
  auto s = system::initial_state(with);
  s.velocity(0) = Vector3d(0.3, -0.2, 0.1);  // translation only: no load
  s.modes<0>() << 1e-3, -2e-3, 5e-4, 1e-4;
  s.modal_velocities<0>() << 0.1, 0.2, -0.3, 0.05;
  REQUIRE(system::evaluate(with, dw, s.q, s.v) == Status::ok);
  REQUIRE(system::evaluate(without, dn, s.q, s.v) == Status::ok);
  CHECK((hana::at_c<0>(dw.bodies).f_a.array() == hana::at_c<0>(dn.bodies).f_a.array()).all());
  // Spinning, it does change them.
  s.angular_velocity(0) = Vector3d(0, 0, 5.0);
  REQUIRE(system::evaluate(with, dw, s.q, s.v) == Status::ok);
  REQUIRE(system::evaluate(without, dn, s.q, s.v) == Status::ok);
  CHECK((hana::at_c<0>(dw.bodies).f_a - hana::at_c<0>(dn.bodies).f_a).norm() > 0.0);
}

TEST_CASE("geometric stiffening: load factors of a hanging two-link chain (gravity, joint forces, lagged)") {
  // At rest, hanging: link 1 carries its own weight (specific force -g, body frame) and link 2's
  // weight at its tip joint; after one solve the multipliers give that force. Body x points down
  // (global -y), so both loads pull along +x: tension.
  constexpr int M = 4;
  const scenes::LinkSpec spec{};
  const auto link = scenes::make_link<M>(spec);
  const auto kg = scenes::make_link_geometric_stiffness<M>(spec);
  const auto stiffening = effects::make_geometric_stiffening<0>(kg);
  const auto scene = scenes::make_pendulum_chain<2, M>(link, hana::make_tuple(effects::Gravity{}, stiffening));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  const auto s = scenes::chain_initial_state(scene, 1.0, -M_PI / 2);
  solvers::CondensedStructured<SceneT> solver(scene);
  REQUIRE(system::evaluate(scene, data, s.q, s.v) == Status::ok);
  REQUIRE(solver.solve(scene, data) == Status::ok);
  const auto l = stiffening.load_factors(scene, data);
  const double g = 9.81, m = link.mass;
  MESSAGE("specific force " << l.segment<3>(9).transpose() << ", tip force " << l.segment<3>(15).transpose()
                            << " (expected (-" << g << ", 0, 0) and (" << m * g << ", 0, 0))");
  CHECK(l.head<9>().norm() == doctest::Approx(0.0).epsilon(1e-12));       // at rest: no spin, no angular acceleration
  CHECK((l.segment<3>(9) - Vector3d(-g, 0, 0)).norm() < 1e-9 * g);        // -g in body axes, frame at rest
  CHECK((l.segment<3>(15) - Vector3d(m * g, 0, 0)).norm() < 1e-9 * m * g); // link 2's weight at node 1
  // The load that stresses: the modal stiffness rises. Without the lagged loads only gravity counts.
  const auto no_lag = effects::make_geometric_stiffening<0>(kg, false);
  const auto l0 = no_lag.load_factors(scene, data);
  CHECK(l0.segment<3>(15).norm() == 0.0);
  CHECK((l0.segment<3>(9) - Vector3d(-g, 0, 0)).norm() < 1e-12);
  // K_G of the hanging link: positive definite on the bending modes (tension), and equal to the
  // FE projection for N(x) = m g (2 - x / L) (own weight below x plus link 2).
  Eigen::Matrix<double, M, M> KG = Eigen::Matrix<double, M, M>::Zero();
  for (const auto& c : kg.cases) KG += l[c.load] * c.K;
  const fem::BeamMesh mesh = scenes::detail::link_mesh(spec);
  const fem::FEModel fe = scenes::detail::link_fe(spec);
  std::vector<double> N;
  for (const auto& e : mesh.elements) {
    const double xa = mesh.nodes[e.node_a].x(), xb = mesh.nodes[e.node_b].x();
    N.push_back(m * g * (2.0 - 0.5 * (xa + xb) / spec.length));  // element mean of a linear N(x)
  }
  const Eigen::MatrixXd Phi = scenes::detail::link_basis<M>(spec, fe).Phi.leftCols(M);
  const Eigen::MatrixXd expected = Phi.transpose() * (fem::assemble_geometric_stiffness(mesh, spec.section, N) * Phi);
  MESSAGE("K_G from the scene's loads against the FE projection: " << (KG - expected).norm() / expected.norm());
  CHECK((KG - expected).norm() < 1e-6 * expected.norm());
}

namespace {
/// theta(t) = Omega t: the hub turns at a constant rate.
struct ConstantSpin {
  double rate = 0.0;
  joints::Drive<double> operator()(double t) const noexcept { return {rate * t, rate, 0.0}; }
};

/// Period of z(t) from its sign changes (linear interpolation between samples: at a zero of a
/// sinusoid the curvature vanishes, so the crossing time is exact to O(h^3)).
double period_from_crossings(const std::vector<double>& t, const std::vector<double>& z) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < z.size(); ++i)
    if ((z[i - 1] < 0.0) != (z[i] < 0.0)) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * z[i - 1] / (z[i - 1] - z[i]));
  REQUIRE(crossings.size() >= 4);
  return 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}
}  // namespace

TEST_CASE("geometric stiffening in time: RK4 and Dormand-Prince ring the flap mode at the stiffened frequency") {
  // The cantilever's root spun at lambda = 6 by a driven revolute joint (frame held on the hub,
  // as spinning_frequencies assumes), its lowest flap mode started alone (tip 1 mm). The flap
  // motion is not gyroscopic, so the tip's out-of-plane motion is a single cosine at the
  // stiffened frequency (7.3604 units against 3.516 unstiffened): the integrators must reproduce
  // the linearised frequency, the stiffening acting through every stage's evaluation.
  const scenes::LinkSpec spec = slender_spec();
  const auto link = scenes::make_link<NM>(spec);
  const auto kg = scenes::make_link_geometric_stiffness<NM>(spec);
  const double unit = frequency_unit(spec), Omega = 6.0 * unit;
  const auto free_body = system::make_scene(hana::make_tuple(link), hana::make_tuple(),
                                            hana::make_tuple(effects::make_geometric_stiffening<0>(kg)));
  const Frequencies lin = spinning_frequencies(free_body, Omega);
  REQUIRE(lin.first_flap_shape.size() == NM);
  const double omega = lin.flap[0], period = 2 * M_PI / omega;
  const auto scene = system::make_scene(
      hana::make_tuple(link),
      hana::make_tuple(joints::make_driven<joints::JointKind::revolute, joints::ground, 0>(ConstantSpin{Omega}, 0, 0)),
      hana::make_tuple(effects::make_geometric_stiffening<0>(kg)));
  using SceneT = std::decay_t<decltype(scene)>;
  const Eigen::Matrix<double, 1, NM> tip_z = body::model_of(hana::at_c<0>(scene.bodies)).nodes[1].Phi.row(2);
  system::State<SceneT> start = system::initial_state(scene);
  start.angular_velocity(0) = Vector3d(0, 0, Omega);
  start.modes<0>() = 1e-3 / tip_z.dot(lin.first_flap_shape) * lin.first_flap_shape;
  const double t_end = 4 * period;
  // Measured 7.1e-10 (RK4, h = period / 400) and 4.8e-11 (Dormand-Prince): the crossing fit, the
  // integrators' phase error and the (1 mm / L)^2 amplitude effect; bound 1e-8, 14x the larger.
  // Without the stiffening the flap rings at 3.5 units, half; 1 % of K_G moves it by 4e-3.
  constexpr double FLAP_TIME_TOL = 1e-8;
  const auto check_run = [&](const std::vector<double>& t, const std::vector<double>& z, const char* name) {
    const double measured = 2 * M_PI / period_from_crossings(t, z);
    MESSAGE(std::string(name) << ": flap frequency in time " << measured / unit << " units against the linearised "
                 << omega / unit << " (table 7.3604), relative " << measured / omega - 1.0);
    CHECK(std::abs(measured / omega - 1.0) < FLAP_TIME_TOL);
    CHECK(std::abs(measured / unit / 7.3604 - 1.0) < FREQUENCY_TOL);
  };
  {
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = start;
    integrators::RK4<SceneT> rk(scene);
    const double h = std::min(period / 400, 0.9 * rk.step_limit());
    std::vector<double> t{0.0}, z{tip_z.dot(s.modes<0>())};
    while (s.t < t_end) {
      REQUIRE(rk.step(scene, data, s, h).status == Status::ok);
      t.push_back(s.t);
      z.push_back(tip_z.dot(s.modes<0>()));
    }
    check_run(t, z, "RK4");
  }
  {
    system::SceneData<SceneT> data(scene);
    system::State<SceneT> s = start;
    integrators::DormandPrince45<SceneT> dp(scene);
    double h = period / 400;
    std::vector<double> t{0.0}, z{tip_z.dot(s.modes<0>())};
    for (int i = 1; i <= 800; ++i) {  // sampled 200 times per period, its own steps in between
      REQUIRE(test::dopri_run_to(scene, data, dp, s, i * t_end / 800, h).status == Status::ok);
      t.push_back(s.t);
      z.push_back(tip_z.dot(s.modes<0>()));
    }
    check_run(t, z, "Dormand-Prince");
  }
}

namespace {
/// The stiffening with its solve-read loads left lagged to the previous stage (it does not
/// declare reads_last_solve, so the integrators do not iterate them): a stage reads the loads of
/// another stage, which makes any Runge-Kutta method first order.
template <class Effect>
struct LaggedStiffening {
  Effect inner;
  template <class SceneT, class DataT, class In>
  void apply_scene(const SceneT& scene, DataT& data, const In& in) const noexcept {
    inner.apply_scene(scene, data, in);
  }
};

/// The state at t_end after n fixed steps from start.
template <class SceneT, class Step>
void run_fixed(const SceneT& scene, int n, double t_end, const system::State<SceneT>& start, Step&& step,
               system::State<SceneT>& end) {
  system::SceneData<SceneT> data(scene);
  end = start;
  for (int i = 0; i < n; ++i) REQUIRE(step(scene, data, end, t_end / n) == Status::ok);
}
/// Errors of RK4 (fixed steps of t_end / (n0 2^k), k = 3..6) and of Dormand-Prince taken as a
/// fixed-step 5th-order method (its error test switched off; k = 2..5; WithDP), as
/// max |q - q_ref|, |v - v_ref| at t_end, from the chain released horizontal. n0 steps are of
/// half the RK4 limit (h omega_max about 1.4), so the RK4 levels have h omega_max <= 0.17, the
/// Dormand-Prince ones <= 0.35 (its first ratio is still above 32).
template <bool WithDP, class SceneT>
std::pair<std::vector<double>, std::vector<double>> stage_order_errors(const SceneT& scene, double t_end, int n0,
                                                                       const Eigen::VectorXd& q_ref,
                                                                       const Eigen::VectorXd& v_ref) {
  const system::State<SceneT> start = scenes::chain_initial_state(scene, 1.0, 0.0);
  const auto gap = [&](const system::State<SceneT>& s) {
    return std::max((s.q - q_ref).cwiseAbs().maxCoeff(), (s.v - v_ref).cwiseAbs().maxCoeff());
  };
  integrators::RK4<SceneT> rk(scene);
  auto rk_step = [&](const SceneT& sc, system::SceneData<SceneT>& d, system::State<SceneT>& st, double h) {
    return rk.step(sc, d, st, h).status;
  };
  system::State<SceneT> end;
  std::vector<double> e_rk, e_dp;
  for (int k = 3; k <= 6; ++k) {
    run_fixed(scene, n0 << k, t_end, start, rk_step, end);
    e_rk.push_back(gap(end));
  }
  if constexpr (WithDP) {
    typename integrators::DormandPrince45<SceneT>::Options dp_opt;
    dp_opt.rtol = dp_opt.atol = 1e10;  // every trial step accepted: the 5th-order solution at h
    integrators::DormandPrince45<SceneT> dp(scene, dp_opt);
    auto dp_step = [&](const SceneT& sc, system::SceneData<SceneT>& d, system::State<SceneT>& st, double h) {
      const auto rep = dp.step(sc, d, st, h);
      return rep.status == Status::ok && rep.h_used != h ? Status::step_too_small : rep.status;
    };
    for (int k = 2; k <= 5; ++k) {
      run_fixed(scene, n0 << k, t_end, start, dp_step, end);
      e_dp.push_back(gap(end));
    }
  }
  return {e_rk, e_dp};
}
}  // namespace

TEST_CASE("geometric stiffening: loads consistent with every stage keep RK4 4th and Dormand-Prince 5th order") {
  // The two-link chain released horizontal, link 1 stiffened by its frame acceleration, its
  // angular acceleration and both joint forces (all read from the solve): the global error must
  // fall by 2^4 = 16 (RK4) and 2^5 = 32 (Dormand-Prince) per halving of h. Measured, h from
  // 1/16 to 1/128 of the RK4 limit: RK4 15.75, 15.90, 15.96 (bounds 13-19); Dormand-Prince, h
  // from 1/8 to 1/64: 49.8, 45.1, 38.2, falling to 32 as its 6th-order term fades (bounds: each
  // above 26, the last below 42). The same chain with the loads lagged one stage
  // (LaggedStiffening, as before the iteration): RK4 13.4, 3.34, 1.76, first order once the
  // lag's error passes RK4's own (bound: the last below 4).
  constexpr int M = 4;
  const scenes::LinkSpec spec{};
  const auto link = scenes::make_link<M>(spec);
  const auto kg = scenes::make_link_geometric_stiffness<M>(spec);
  const double t_end = 0.05;
  const auto scene = scenes::make_pendulum_chain<2, M>(link, hana::make_tuple(effects::Gravity{}, effects::make_geometric_stiffening<0>(kg)));
  using SceneT = std::decay_t<decltype(scene)>;
  // n0: steps of half the RK4 limit; the reference: RK4 at 512 n0 (its error ~1e-13).
  const int n0 = static_cast<int>(std::ceil(t_end / (0.5 * integrators::RK4<SceneT>(scene).step_limit())));
  system::State<SceneT> ref;
  {
    integrators::RK4<SceneT> rk(scene);
    run_fixed(scene, 512 * n0, t_end, scenes::chain_initial_state(scene, 1.0, 0.0),
              [&](const SceneT& sc, system::SceneData<SceneT>& d, system::State<SceneT>& st, double h) {
                return rk.step(sc, d, st, h).status;
              }, ref);
  }
  MESSAGE("n0 = " << n0 << " steps over " << t_end << " s");
  const auto [e_rk, e_dp] = stage_order_errors<true>(scene, t_end, n0, ref.q, ref.v);
  for (std::size_t k = 1; k < e_rk.size(); ++k) {
    MESSAGE("RK4 error " << e_rk[k - 1] << " -> " << e_rk[k] << ", ratio " << e_rk[k - 1] / e_rk[k]);
    CHECK(e_rk[k - 1] / e_rk[k] > 13.0);
    CHECK(e_rk[k - 1] / e_rk[k] < 19.0);
  }
  for (std::size_t k = 1; k < e_dp.size(); ++k) {
    MESSAGE("Dormand-Prince error " << e_dp[k - 1] << " -> " << e_dp[k] << ", ratio " << e_dp[k - 1] / e_dp[k]);
    CHECK(e_dp[k - 1] / e_dp[k] > 26.0);
  }
  CHECK(e_dp[e_dp.size() - 2] / e_dp.back() < 42.0);
  const auto lagged = scenes::make_pendulum_chain<2, M>(
      link, hana::make_tuple(effects::Gravity{}, LaggedStiffening<decltype(effects::make_geometric_stiffening<0>(kg))>{
                                                     effects::make_geometric_stiffening<0>(kg)}));
  const std::vector<double> l_rk = stage_order_errors<false>(lagged, t_end, n0, ref.q, ref.v).first;
  for (std::size_t k = 1; k < l_rk.size(); ++k)
    MESSAGE("lagged loads: RK4 error " << l_rk[k - 1] << " -> " << l_rk[k] << ", ratio " << l_rk[k - 1] / l_rk[k]);
  CHECK(l_rk[l_rk.size() - 2] / l_rk.back() < 4.0);
}

TEST_CASE("geometric stiffening: a stage whose solve-read loads do not settle returns not_converged, state untouched") {
  // K_G scaled by 1e8 on a deformed link: the loads' pull on the accelerations outweighs the
  // inertia (the iteration's rate is far above 1), so the stage iteration stops contracting and
  // the step must fail with not_converged, leaving the state bit for bit. The same chain type as
  // above; only the data differ.
  constexpr int M = 4;
  const scenes::LinkSpec spec{};
  const auto link = scenes::make_link<M>(spec);
  auto kg = scenes::make_link_geometric_stiffness<M>(spec);
  for (std::size_t c = 0; c < kg.cases.size(); ++c) kg.cases[c].K *= 1e8;
  const auto scene = scenes::make_pendulum_chain<2, M>(link, hana::make_tuple(effects::Gravity{}, effects::make_geometric_stiffening<0>(kg)));
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State<SceneT> s = scenes::chain_initial_state(scene, 1.0, 0.0);
  s.modes<0>().setConstant(1e-3);  // K_G acts through a: a deformed link
  typename integrators::RK4<SceneT>::Options opt;
  opt.assembly.enabled = false;  // the deformed link is off its joint to link 2
  opt.check_stability = false;   // the scaled K_G is not in the limit
  integrators::RK4<SceneT> rk(scene, opt);
  const system::State<SceneT> before = s;
  const auto rep = rk.step(scene, data, s, 1e-4);
  MESSAGE("status " << to_string(rep.status));
  CHECK(rep.status == Status::not_converged);
  CHECK(s.t == before.t);
  CHECK(s.q == before.q);
  CHECK(s.v == before.v);
}
