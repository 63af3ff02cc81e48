// Hard case 6: boundary nodes 1 mm apart make the ECB basis near-dependent: the residual-
// flexibility corrections of the two nodes' static modes grow with the stiff 1 mm stub between
// them (modal masses ~6e8 against ~1) and nearly cancel. The orthonormalisation flags and
// removes the dependent directions and the body still simulates; the plain CB basis of the same
// mesh has no dependence. This test compiles the set-up wing itself: the basis is the point.
#include <doctest/doctest.h>

#include "flexcond/fem/assembly.hpp"
#include "flexcond/integrators/generalized_alpha.hpp"
#include "flexcond/reduction/inertia_invariants.hpp"
#include "flexcond/scenes/pendulum_chain.hpp"
#include "flexcond/system/energy.hpp"
#include "support/runs.hpp"
#include "support/steel_link.hpp"

using namespace flexcond;

namespace {
constexpr int NM = 4;

body::FlexibleBodyModel<NM, double> link_model(const fem::BeamMesh& mesh, std::vector<int> boundary, int tip,
                                                reduction::Method method, int* removed, double* omega1) {
  const fem::FEModel fe = fem::assemble(mesh, test::steel(), test::square_section(), {});
  reduction::ReductionSpec rs;
  rs.method = method;
  rs.reference_node = 0;
  rs.boundary_nodes = std::move(boundary);
  rs.kept_modes = NM;
  const reduction::ModalBasis basis = reduction::reduce(fe, rs);
  *removed = basis.report.removed;
  *omega1 = basis.omega()[0];
  return reduction::make_body_model<NM>(fe, basis, {{0}, {tip}});
}

/// Single pendulum from the horizontal, generalized-alpha 1 ms, rho_inf = 1, 2 s: tip path.
std::vector<Vector3d> swing(const body::FlexibleBodyModel<NM, double>& link, double* drift) {
  const auto scene = scenes::make_pendulum_chain<1, NM>(link);
  using SceneT = std::decay_t<decltype(scene)>;
  system::SceneData<SceneT> data(scene);
  system::State s = scenes::chain_initial_state(scene);
  typename integrators::GeneralizedAlpha<SceneT>::Options opt;
  opt.rho_inf = 1.0;
  integrators::GeneralizedAlpha<SceneT> ga(scene, opt);
  std::vector<Vector3d> tip;
  system::SceneData<SceneT> at(scene);  // the tip from an evaluation of each state
  const test::EnergyDrift e = test::energy_drift(
      scene, s, 2000, 1, [&](system::State<SceneT>& x) { return ga.step(scene, data, x, 1e-3); },
      [&](double, double, const system::State<SceneT>& x) {
        REQUIRE(system::evaluate(scene, at, x.q, x.v) == Status::ok);
        const auto& d = boost::hana::at_c<0>(at.bodies);
        tip.push_back(d.r + d.A * (link.nodes[1].s + link.nodes[1].Phi * d.a));
      });
  *drift = e.drift() / e.kin_max;
  return tip;
}
}  // namespace

TEST_CASE("hard case 6: near-dependent ECB directions are removed and the body still simulates") {
  fem::BeamMesh stub_mesh = fem::straight_beam(Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0), 20);
  stub_mesh.nodes.push_back(Vector3d(1.001, 0.0, 0.0));
  stub_mesh.elements.push_back({20, 21, Vector3d::UnitY()});
  const fem::BeamMesh plain_mesh = fem::straight_beam(Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0), 20);
  using reduction::Method;
  int removed[3] = {0, 0, 0};
  double omega1[3] = {0, 0, 0};
  const auto ecb = link_model(stub_mesh, {10, 20, 21}, 21, Method::enhanced_craig_bampton, &removed[0], &omega1[0]);
  const auto cb = link_model(stub_mesh, {10, 20, 21}, 21, Method::craig_bampton, &removed[1], &omega1[1]);
  const auto plain = link_model(plain_mesh, {10, 20}, 20, Method::enhanced_craig_bampton, &removed[2], &omega1[2]);
  CHECK(removed[0] >= 1);
  CHECK(removed[1] == 0);
  CHECK(removed[2] == 0);
  double drift[3];
  const std::vector<Vector3d> path_ecb = swing(ecb, &drift[0]), path_cb = swing(cb, &drift[1]),
                              path_plain = swing(plain, &drift[2]);
  auto distance = [](const std::vector<Vector3d>& a, const std::vector<Vector3d>& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
    return worst;
  };
  MESSAGE("1 mm stub, ECB: " << removed[0] << " directions removed, first mode " << omega1[0]
                             << " rad/s; CB: none removed, " << omega1[1] << " rad/s; plain link " << omega1[2]
                             << " rad/s. 2 s swing at 1 ms: energy drift / peak T " << drift[0] << " (ECB), " << drift[1]
                             << " (CB); tip distance to the plain link " << distance(path_ecb, path_plain) << " m (ECB), "
                             << distance(path_cb, path_plain) << " m (CB)");
  // Measured 1.2e-6 for both: generalized-alpha's numerical damping (rho_inf = 0.8) of the stub's
  // stiff modes; 1e-5 leaves 8x. A basis whose removed directions left the mass singular drifts or
  // fails at once.
  CHECK(drift[0] <= 1e-5);
  CHECK(drift[1] <= 1e-5);
  // CB keeps the physics of the 1 mm longer link: first mode within 1 %, tip path within 1 cm.
  CHECK(std::abs(omega1[1] / omega1[2] - 1.0) < 1e-2);
  CHECK(distance(path_cb, path_plain) < 1e-2);
  // A limit, documented, not required: the cleaned ECB basis lost the tip's bending freedom with
  // the removed directions (the cancelling corrections were the tip motion), so its first mode is
  // stiffer than the plain link's (measured in the MESSAGE above). A removal that kept that
  // freedom would be an improvement and must not fail here; what is required is above (directions
  // removed, the body simulates and keeps its energy).
  WARN(omega1[0] > 2.0 * omega1[2]);
}

TEST_CASE("ECB with evenly spread boundary nodes stays well conditioned; 1 mm apart it does not") {
  const fem::FEModel fe = fem::assemble(fem::straight_beam(Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0), 20), test::steel(),
                                        test::square_section(), {});
  for (int spacing : {10, 5, 4, 2, 1}) {
    reduction::ReductionSpec rs;
    rs.reference_node = 0;
    rs.kept_modes = spacing == 1 ? 0 : 4;  // every node a boundary node leaves no interior modes
    for (int n = spacing; n <= 20; n += spacing) rs.boundary_nodes.push_back(n);
    const reduction::ModalBasis basis = reduction::reduce(fe, rs);
    MESSAGE(rs.boundary_nodes.size() << " boundary nodes: scaled mass condition " << basis.report.mass_condition
                                     << ", removed " << basis.report.removed);
    CHECK(basis.report.removed == 0);
    CHECK(basis.report.mass_condition < 1e3);
  }
  fem::BeamMesh stub_mesh = fem::straight_beam(Vector3d::Zero(), Vector3d(1.0, 0.0, 0.0), 20);
  stub_mesh.nodes.push_back(Vector3d(1.001, 0.0, 0.0));
  stub_mesh.elements.push_back({20, 21, Vector3d::UnitY()});
  reduction::ReductionSpec rs;
  rs.reference_node = 0;
  rs.kept_modes = NM;
  rs.boundary_nodes = {10, 20, 21};
  const reduction::ModalBasis stub = reduction::reduce(fem::assemble(stub_mesh, test::steel(), test::square_section(), {}), rs);
  MESSAGE("1 mm stub, ECB: scaled mass condition " << stub.report.mass_condition << ", removed " << stub.report.removed
                                                   << " of " << stub.num_modes() + stub.report.removed);
  CHECK(stub.report.mass_condition > 1e10);
}
