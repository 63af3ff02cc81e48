// Joint constraint rows (joints/joint.hpp on joints/node_kinematics.hpp) for every joint kind,
// body-body, ground-body and body-ground, on the steel link (NM = 0, 4, 8), with identity and
// random node frames, at random deformed states:
//  (a) Jacobian blocks [Jy, Ja] of each body side against central differences of the value
//      under the retraction of system::retract (r += dr, p <- p (x) exp(dpi / 2), a += da);
//  (b) gamma against the rate of J(q) v at fixed v along the motion q(t) = q (+) t v:
//      c_ddot = J v_dot + (dJ/dt) v, and J v_dot = gamma when c_ddot = 0, so d/dt (J v) = -gamma;
//  (c) the value vanishes at an assembled configuration.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <type_traits>

#include "flexcond/body/body_dynamics.hpp"
#include "flexcond/joints/joint.hpp"
#include "flexcond/scenes/link_spec.hpp"

using namespace flexcond;
using joints::JointKind;

namespace {

template <int NM> using QVector = Eigen::Matrix<double, 7 + NM, 1>;
template <int NM> using VVector = Eigen::Matrix<double, 6 + NM, 1>;
template <int NM> using ModalVector = Eigen::Matrix<double, NM, 1>;
template <int NM> using Model = body::FlexibleBodyModel<NM, double>;
template <int R> using RowVector = Eigen::Matrix<double, R, 1>;  // one entry per constraint row
template <int R, int NM> using SideJacobian = Eigen::Matrix<double, R, 6 + NM>;

// Step of the central differences. Their error is ~h^2 |c'''| / 6 ~ 1e-12 (the rows are at most
// quadratic-trigonometric in q, third derivatives O(1) for a 1 m link and |omega| ~ 1 rad/s) plus
// round-off ~eps |c| / h ~ 1e-9 (|c| ~ a few m at random states). Both tolerances leave a factor
// ~100 over that estimate and are far below any modelling error (a wrong sign or a missing
// term is O(|Phi a|) ~ 1e-2 or larger).
constexpr double h = 1e-6;
constexpr double jacobian_tol = 1e-7;  // ||J - J_fd||_F / ||J||_F
constexpr double gamma_tol = 1e-7;     // ||d/dt(J v) + gamma|| / max(1, ||gamma||)
constexpr double assembled_tol = 1e-12;  // value at an assembled configuration: round-off only

std::string kind_name(JointKind k) {
  return k == JointKind::spherical ? "spherical" : k == JointKind::revolute ? "revolute"
                                                 : k == JointKind::fixed    ? "fixed"
                                                                            : "prismatic";
}
int kind_index(JointKind k) { return static_cast<int>(k); }  // 0..3: spherical, revolute, fixed, prismatic

template <class F>
void for_each_kind(F&& f) {
  f(std::integral_constant<JointKind, JointKind::spherical>{});
  f(std::integral_constant<JointKind, JointKind::revolute>{});
  f(std::integral_constant<JointKind, JointKind::fixed>{});
  f(std::integral_constant<JointKind, JointKind::prismatic>{});
}

class Random {
 public:
  explicit Random(unsigned seed) : gen_(seed) {}
  double uniform() { return std::uniform_real_distribution<double>(-1.0, 1.0)(gen_); }
  double normal() { return std::normal_distribution<double>(0.0, 1.0)(gen_); }
  Vector3d vector3() { return Vector3d(uniform(), uniform(), uniform()); }
  Quaternion<double> quaternion() {  // uniform on SO(3): normalised Gaussian 4-vector
    return Quaternion<double>(normal(), normal(), normal(), normal()).normalized();
  }
  Matrix3d rotation() { return quaternion().toRotationMatrix(); }

 private:
  std::mt19937 gen_;
};

/// The 1 m steel link (nodes 0 = root at the body origin, 1 = tip at (1, 0, 0)), built once per NM.
template <int NM>
const Model<NM>& link_model() {
  static const Model<NM> model = scenes::make_link<NM>(scenes::LinkSpec{});
  return model;
}

/// The same link with random node frames C_k: the joint axes are the node frame's axes.
template <int NM>
Model<NM> with_random_node_frames(const Model<NM>& model, Random& rng) {
  Model<NM> out = model;
  for (body::AttachmentNode<NM, double>& node : out.nodes) node.frame = rng.rotation();
  return out;
}

/// One side of a joint: a body (model, attachment node, q, v) or the ground.
template <int NM>
struct BodyConfig {
  static constexpr int nm = NM;
  static constexpr bool is_body = true;
  const Model<NM>* model = nullptr;
  int node = 0;
  QVector<NM> q = QVector<NM>::Zero();
  VVector<NM> v = VVector<NM>::Zero();
};
struct GroundConfig {
  static constexpr int nm = 0;
  static constexpr bool is_body = false;
  joints::GroundAnchor<double> anchor{};
};

void set_rotation(Eigen::Ref<Eigen::Vector4d> p, const Matrix3d& A) {
  const Quaternion<double> quat(A);
  p << quat.w(), quat.x(), quat.y(), quat.z();
}

/// Random deformed, moving state: r, rdot, omega ~ 1, a scaled to a 1 cm tip deflection
/// (mass-normalised modes: Phi ~ 0.5 at the tip, so a ~ 0.02), a_dot ~ 1.
template <int NM>
BodyConfig<NM> random_body(const Model<NM>& model, int node, Random& rng) {
  BodyConfig<NM> c;
  c.model = &model;
  c.node = node;
  c.q.template head<3>() = rng.vector3();
  set_rotation(c.q.template segment<4>(3), rng.rotation());
  if constexpr (NM > 0) {
    ModalVector<NM> a;
    for (int j = 0; j < NM; ++j) a[j] = rng.normal();
    const Vector3d tip = model.nodes[1].Phi * a;
    c.q.template tail<NM>() = (0.01 / tip.norm()) * a;
  }
  for (int k = 0; k < 6 + NM; ++k) c.v[k] = rng.uniform();
  return c;
}
GroundConfig random_ground(Random& rng) {
  GroundConfig g;
  g.anchor.point = rng.vector3();
  g.anchor.frame = rng.rotation();
  return g;
}

/// q (+) delta, the retraction of system::retract for one body.
template <int NM>
QVector<NM> retract(const QVector<NM>& q, const VVector<NM>& delta) {
  QVector<NM> out = q;
  out.template head<3>() += delta.template head<3>();
  const Vector3d dpi = delta.template segment<3>(3);
  const double angle = dpi.norm();
  const Quaternion<double> dq = angle > 0.0 ? Quaternion<double>(Eigen::AngleAxisd(angle, dpi / angle))
                                            : Quaternion<double>::Identity();
  const Quaternion<double> p = (Quaternion<double>(q[3], q[4], q[5], q[6]) * dq).normalized();
  out[3] = p.w();
  out.template segment<3>(4) = p.vec();
  out.template tail<NM>() += delta.template tail<NM>();
  return out;
}

/// The configuration moved along its own velocity for a time t (the ground does not move).
template <int NM>
BodyConfig<NM> advanced(const BodyConfig<NM>& c, double t) {
  BodyConfig<NM> out = c;
  out.q = retract<NM>(c.q, t * c.v);
  return out;
}
GroundConfig advanced(const GroundConfig& g, double) { return g; }

template <int NM>
VVector<NM> velocity(const BodyConfig<NM>& c) { return c.v; }
VVector<0> velocity(const GroundConfig&) { return VVector<0>::Zero(); }

/// Calls f with the joints:: side adaptor of a configuration (body data filled by body_dynamics);
/// Rates = false: the side without rates that system::JointDepth::jacobians evaluates built-in joints with.
template <bool Rates = true, int NM, class F>
void with_side(const BodyConfig<NM>& c, F&& f) {
  body::FlexibleBodyData<NM, double> data;
  body::body_dynamics(*c.model, data, c.q, c.v);
  f(joints::BodySide<NM, double, Rates>{c.model->nodes[c.node], data});
}
template <bool Rates = true, class F>
void with_side(const GroundConfig& g, F&& f) {
  f(joints::GroundSide<double>{g.anchor});
}

template <JointKind K, class CI, class CJ>
using Blocks = joints::JointBlocks<joints::joint_rows(K), CI::nm, CJ::nm>;

/// The joint's own frames and point offsets (identity and zero unless a test case sets them).
struct JointGeometry {
  Matrix3d frame_i = Matrix3d::Identity(), frame_j = Matrix3d::Identity();
  Vector3d offset_i = Vector3d::Zero(), offset_j = Vector3d::Zero();
};
JointGeometry joint_geometry;

/// A joint of kind K between the two configurations' sides, with joint_geometry's frames and offsets.
template <JointKind K, class CI, class CJ>
auto make_joint() {
  constexpr int BI = CI::is_body ? 0 : joints::ground;
  constexpr int BJ = CJ::is_body ? BI + 1 : joints::ground;
  joints::Joint<K, BI, BJ> joint{};
  joint.frame_i = joint_geometry.frame_i;
  joint.frame_j = joint_geometry.frame_j;
  joint.offset_i = joint_geometry.offset_i;
  joint.offset_j = joint_geometry.offset_j;
  return joint;
}

template <JointKind K, class CI, class CJ, bool Rates = true>
Blocks<K, CI, CJ> evaluate(const CI& ci, const CJ& cj) {
  const auto joint = make_joint<K, CI, CJ>();
  Blocks<K, CI, CJ> out;
  with_side<Rates>(ci, [&](const auto& si) {
    with_side<Rates>(cj, [&](const auto& sj) { joints::evaluate_joint(joint, si, sj, out); });
  });
  return out;
}

/// c_dot = J v = Jy_i y_i + Ja_i a_dot_i + Jy_j y_j + Ja_j a_dot_j.
template <int R, int NMI, int NMJ>
RowVector<R> constraint_rate(const joints::JointBlocks<R, NMI, NMJ>& b, const VVector<NMI>& vi,
                             const VVector<NMJ>& vj) {
  RowVector<R> rate = b.Jy_i * vi.template head<6>() + b.Jy_j * vj.template head<6>();
  if constexpr (NMI > 0) rate.noalias() += b.Ja_i * vi.template tail<NMI>();
  if constexpr (NMJ > 0) rate.noalias() += b.Ja_j * vj.template tail<NMJ>();
  return rate;
}

/// Central differences of value(config) over the 6 + NM retraction coordinates of one body.
template <int R, int NM, class ValueFn>
SideJacobian<R, NM> fd_jacobian(const BodyConfig<NM>& c, ValueFn&& value) {
  SideJacobian<R, NM> J;
  for (int k = 0; k < 6 + NM; ++k) {
    const VVector<NM> delta = h * VVector<NM>::Unit(k);
    BodyConfig<NM> plus = c, minus = c;
    plus.q = retract<NM>(c.q, delta);
    minus.q = retract<NM>(c.q, -delta);
    const RowVector<R> diff = value(plus) - value(minus);
    J.col(k) = diff / (2.0 * h);
  }
  return J;
}

/// The factored modal block: Ja = Ca [Phi_k; Psi_k] (what the Gram form of the condensation
/// reads instead of Ja), to round-off: both are the same products in another order.
template <int R, int NM>
void check_modal_factor(const Eigen::Matrix<double, R, NM>& Ja, const Eigen::Matrix<double, R, 6>& Ca,
                        const BodyConfig<NM>& c) {
  if constexpr (NM > 0) {
    const body::AttachmentNode<NM, double>& node = c.model->nodes[c.node];
    Eigen::Matrix<double, 6, NM> modes;
    modes << node.Phi, node.Psi;
    const Eigen::Matrix<double, R, NM> factored = Ca * modes;
    INFO("Ja =\n" << Ja << "\nCa [Phi_k; Psi_k] =\n" << factored);
    CHECK((Ja - factored).norm() <= 1e-13 * std::max(1.0, Ja.norm()));
  }
}

/// (a): returns the larger relative discrepancy of the two sides' Jacobians.
template <JointKind K, class CI, class CJ>
double check_jacobians(const CI& ci, const CJ& cj) {
  constexpr int R = joints::joint_rows(K);
  const Blocks<K, CI, CJ> b = evaluate<K>(ci, cj);
  double worst = 0.0;
  if constexpr (CI::is_body) {
    SideJacobian<R, CI::nm> J;
    J.template leftCols<6>() = b.Jy_i;
    J.template rightCols<CI::nm>() = b.Ja_i;
    check_modal_factor<R>(b.Ja_i, b.Ca_i, ci);
    const SideJacobian<R, CI::nm> fd =
        fd_jacobian<R>(ci, [&](const CI& c) -> RowVector<R> { return evaluate<K>(c, cj).value; });
    const double err = (J - fd).norm() / J.norm();
    INFO("side i: J =\n" << J << "\nJ_fd =\n" << fd);
    CHECK(err < jacobian_tol);
    worst = std::max(worst, err);
  }
  if constexpr (CJ::is_body) {
    SideJacobian<R, CJ::nm> J;
    J.template leftCols<6>() = b.Jy_j;
    J.template rightCols<CJ::nm>() = b.Ja_j;
    check_modal_factor<R>(b.Ja_j, b.Ca_j, cj);
    const SideJacobian<R, CJ::nm> fd =
        fd_jacobian<R>(cj, [&](const CJ& c) -> RowVector<R> { return evaluate<K>(ci, c).value; });
    const double err = (J - fd).norm() / J.norm();
    INFO("side j: J =\n" << J << "\nJ_fd =\n" << fd);
    CHECK(err < jacobian_tol);
    worst = std::max(worst, err);
  }
  return worst;
}

/// (b): d/dt (J(q(t)) v) at fixed v, both sides moving along v, against -gamma.
template <JointKind K, class CI, class CJ>
double check_gamma(const CI& ci, const CJ& cj) {
  constexpr int R = joints::joint_rows(K);
  const RowVector<R> gamma = evaluate<K>(ci, cj).gamma;
  const RowVector<R> rate_plus =
      constraint_rate(evaluate<K>(advanced(ci, h), advanced(cj, h)), velocity(ci), velocity(cj));
  const RowVector<R> rate_minus =
      constraint_rate(evaluate<K>(advanced(ci, -h), advanced(cj, -h)), velocity(ci), velocity(cj));
  const RowVector<R> dJv = (rate_plus - rate_minus) / (2.0 * h);
  const double err = (dJv + gamma).norm() / std::max(1.0, gamma.norm());
  INFO("gamma = " << gamma.transpose() << "\n-d/dt(J v) = " << -dJv.transpose());
  CHECK(err < gamma_tol);
  return err;
}

/// Runs check(ci, cj) on body-body (tip of i to root of j; also to a rigid or a differently
/// sized body j), ground-body and body-ground pairings, identity and random node frames, and a
/// few random states each.
template <int NM, class Check>
void for_each_pairing(unsigned seed, Check&& check) {
  Random rng(seed);
  const Model<NM>& plain = link_model<NM>();
  const Model<NM> framed = with_random_node_frames(plain, rng);
  const Model<0> rigid_framed = with_random_node_frames(link_model<0>(), rng);
  const Model<8> flex8_framed = with_random_node_frames(link_model<8>(), rng);
  for (const Model<NM>* model : {&plain, &framed}) {
    const bool identity_frames = model == &plain;
    const Model<0>& rigid = identity_frames ? link_model<0>() : rigid_framed;
    const Model<8>& flex8 = identity_frames ? link_model<8>() : flex8_framed;
    for (int trial = 0; trial < 3; ++trial) {
      INFO("NM = " << NM << ", node frames " << (identity_frames ? "identity" : "random") << ", trial " << trial);
      const BodyConfig<NM> tip = random_body(*model, 1, rng), root = random_body(*model, 0, rng);
      const GroundConfig ground = random_ground(rng);
      {
        INFO("body-body");
        check(tip, root);
      }
      {
        INFO("body-body, side j with NM = 0");
        check(tip, random_body(rigid, 0, rng));
      }
      {
        INFO("body-body, side i with NM = 8");
        check(random_body(flex8, 1, rng), root);
      }
      {
        INFO("ground-body");
        check(ground, tip);
      }
      {
        INFO("body-ground");
        check(tip, ground);
      }
    }
  }
}

// ---- (c) assembled configurations -------------------------------------------------------------

/// World point and frame of a side's attachment node (the frame is exact for an undeformed body).
struct NodePose {
  Vector3d point;
  Matrix3d frame;
};
template <int NM>
NodePose node_pose(const BodyConfig<NM>& c) {
  const body::AttachmentNode<NM, double>& node = c.model->nodes[c.node];
  const Matrix3d A = body::rotation_from_quaternion(c.q.template segment<4>(3));
  const ModalVector<NM> a = c.q.template tail<NM>();
  return {c.q.template head<3>() + A * (node.s + modal_product(node.Phi, a)), A * node.frame};
}
NodePose node_pose(const GroundConfig& g) { return {g.anchor.point, g.anchor.frame}; }

/// Moves side j so its node has the given pose (a body keeps its modal coordinates).
template <int NM>
void place(BodyConfig<NM>& c, const NodePose& target) {
  const body::AttachmentNode<NM, double>& node = c.model->nodes[c.node];
  const Matrix3d A = target.frame * node.frame.transpose();
  const ModalVector<NM> a = c.q.template tail<NM>();
  c.q.template head<3>() = target.point - A * (node.s + modal_product(node.Phi, a));
  set_rotation(c.q.template segment<4>(3), A);
}
void place(GroundConfig& g, const NodePose& target) {
  g.anchor.point = target.point;
  g.anchor.frame = target.frame;
}

/// A pose of node j the joint admits relative to node i: any rotation (spherical), a rotation
/// about z_i (revolute), none (fixed), or none and a slide along z_i (prismatic).
NodePose admissible_pose(JointKind k, const NodePose& pi, Random& rng) {
  Matrix3d relative = Matrix3d::Identity();
  double slide = 0.0;
  if (k == JointKind::spherical) relative = rng.rotation();
  if (k == JointKind::revolute) relative = Eigen::AngleAxisd(3.0 * rng.uniform(), Vector3d::UnitZ()).toRotationMatrix();
  if (k == JointKind::prismatic) slide = 0.5 * rng.uniform();
  return {pi.point + slide * pi.frame.col(2), pi.frame * relative};
}

template <JointKind K, class CI, class CJ>
void check_assembled(const CI& ci, CJ cj, Random& rng) {
  place(cj, admissible_pose(K, node_pose(ci), rng));
  const RowVector<joints::joint_rows(K)> value = evaluate<K>(ci, cj).value;
  INFO("value = " << value.transpose());
  CHECK(value.norm() < assembled_tol);
}

template <int NM>
BodyConfig<NM> undeformed(BodyConfig<NM> c) {
  c.q.template tail<NM>().setZero();
  return c;
}

}  // namespace

TEST_CASE_TEMPLATE("joint Jacobian blocks equal central differences of the value under the retraction", T,
                   std::integral_constant<int, 0>, std::integral_constant<int, 4>, std::integral_constant<int, 8>) {
  constexpr int NM = T::value;
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  for_each_pairing<NM>(101 + NM, [&](const auto& ci, const auto& cj) {
    for_each_kind([&](auto kind) {
      constexpr JointKind K = decltype(kind)::value;
      INFO(kind_name(K));
      double& w = worst[kind_index(K)];
      w = std::max(w, check_jacobians<K>(ci, cj));
    });
  });
  MESSAGE("NM = " << NM << ", max ||J - J_fd|| / ||J||: spherical " << worst[0] << ", revolute " << worst[1]
                   << ", fixed " << worst[2] << ", prismatic " << worst[3]);
}

TEST_CASE_TEMPLATE("joint frames and point offsets: Jacobians, factors and gamma against differences", T,
                   std::integral_constant<int, 0>, std::integral_constant<int, 4>, std::integral_constant<int, 8>) {
  // Each joint with its own random frame and point offset on both sides (joints::Joint::frame_i,
  // offset_i, ...): the offset point turns with the node's small rotation, so it adds rotational
  // and modal terms that the identity-frame, zero-offset cases above never exercise.
  constexpr int NM = T::value;
  Random rng(404 + NM);
  joint_geometry = {rng.rotation(), rng.rotation(), Vector3d(0.1, -0.05, 0.2) * rng.uniform(),
                    Vector3d(-0.15, 0.1, 0.05) * rng.uniform()};
  double worst_j = 0.0, worst_g = 0.0;
  for_each_pairing<NM>(505 + NM, [&](const auto& ci, const auto& cj) {
    for_each_kind([&](auto kind) {
      constexpr JointKind K = decltype(kind)::value;
      INFO(kind_name(K));
      worst_j = std::max(worst_j, check_jacobians<K>(ci, cj));
      worst_g = std::max(worst_g, check_gamma<K>(ci, cj));
    });
  });
  joint_geometry = {};
  MESSAGE("NM = " << NM << ", random joint frames and offsets: max ||J - J_fd|| / ||J|| " << worst_j
                   << ", max gamma error " << worst_g);
}

TEST_CASE_TEMPLATE("joint gamma equals -d/dt (J v) along the motion", T, std::integral_constant<int, 0>,
                   std::integral_constant<int, 4>, std::integral_constant<int, 8>) {
  constexpr int NM = T::value;
  double worst[4] = {0.0, 0.0, 0.0, 0.0};
  for_each_pairing<NM>(202 + NM, [&](const auto& ci, const auto& cj) {
    for_each_kind([&](auto kind) {
      constexpr JointKind K = decltype(kind)::value;
      INFO(kind_name(K));
      double& w = worst[kind_index(K)];
      w = std::max(w, check_gamma<K>(ci, cj));
    });
  });
  MESSAGE("NM = " << NM << ", max ||d/dt(J v) + gamma|| / max(1, ||gamma||): spherical " << worst[0] << ", revolute "
                   << worst[1] << ", fixed " << worst[2] << ", prismatic " << worst[3]);
}

TEST_CASE_TEMPLATE("joint value vanishes at an assembled configuration", T, std::integral_constant<int, 0>,
                   std::integral_constant<int, 4>, std::integral_constant<int, 8>) {
  // Undeformed bodies: the deformed node frame (I + (Psi a)~) C is a rotation only to first
  // order in a, so only the point rows vanish exactly once the bodies deform (checked below).
  constexpr int NM = T::value;
  Random rng(303 + NM);
  const Model<NM>& plain = link_model<NM>();
  const Model<NM> framed = with_random_node_frames(plain, rng);
  for (const Model<NM>* model : {&plain, &framed}) {
    INFO("NM = " << NM << ", node frames " << (model == &plain ? "identity" : "random"));
    for_each_kind([&](auto kind) {
      constexpr JointKind K = decltype(kind)::value;
      INFO(kind_name(K));
      const BodyConfig<NM> tip = undeformed(random_body(*model, 1, rng));
      const BodyConfig<NM> root = undeformed(random_body(*model, 0, rng));
      check_assembled<K>(tip, root, rng);               // body 0 tip (node 1) to body 1 root (node 0)
      check_assembled<K>(random_ground(rng), root, rng);  // ground to a body's root
      check_assembled<K>(tip, random_ground(rng), rng);   // a body's tip to the ground
    });
    // Deformed bodies: the node point r + A (s + Phi a) still coincides.
    const BodyConfig<NM> tip = random_body(*model, 1, rng), root = random_body(*model, 0, rng);
    check_assembled<JointKind::spherical>(tip, root, rng);
    check_assembled<JointKind::spherical>(random_ground(rng), root, rng);
    check_assembled<JointKind::spherical>(tip, random_ground(rng), rng);
  }
}

TEST_CASE("joint value at the brief's revolute: tip of an undeformed link to the root of the next") {
  // Body 0 rotated about z by 0.7 rad at r0; body 1 at body 0's tip, rotated about z by -0.4 rad.
  const Model<4>& link = link_model<4>();
  BodyConfig<4> b0, b1;
  b0.model = b1.model = &link;
  b0.node = 1;
  b1.node = 0;
  const Matrix3d A0 = Eigen::AngleAxisd(0.7, Vector3d::UnitZ()).toRotationMatrix();
  const Matrix3d A1 = Eigen::AngleAxisd(-0.4, Vector3d::UnitZ()).toRotationMatrix();
  b0.q.head<3>() = Vector3d(0.3, -0.2, 0.5);
  set_rotation(b0.q.segment<4>(3), A0);
  b1.q.head<3>() = b0.q.head<3>() + A0 * Vector3d::UnitX();
  set_rotation(b1.q.segment<4>(3), A1);
  const RowVector<5> value = evaluate<JointKind::revolute>(b0, b1).value;
  INFO("value = " << value.transpose());
  CHECK(value.norm() < assembled_tol);
}

/// check<K>(ci, cj) for every kind and pairing (for_each_pairing), once with identity joint frames
/// and zero offsets and once with random ones (joint_geometry, reset afterwards).
template <int NM, class Check>
void for_each_geometry_pairing_kind(unsigned seed, Check&& check) {
  Random rng(seed);
  for (int geometry = 0; geometry < 2; ++geometry) {
    joint_geometry = geometry == 0 ? JointGeometry{}
                                   : JointGeometry{rng.rotation(), rng.rotation(), Vector3d(0.1, -0.05, 0.2) * rng.uniform(),
                                                   Vector3d(-0.15, 0.1, 0.05) * rng.uniform()};
    for_each_pairing<NM>(seed + 101 + geometry, [&](const auto& ci, const auto& cj) {
      for_each_kind([&](auto kind) {
        constexpr JointKind K = decltype(kind)::value;
        INFO(kind_name(K));
        check(kind, ci, cj);
      });
    });
  }
  joint_geometry = {};
}

TEST_CASE_TEMPLATE("sides without rates: the same value, Jacobians and factors, gamma zero", T,
                   std::integral_constant<int, 0>, std::integral_constant<int, 8>) {
  // What a projection's kinematic evaluations use (system::JointDepth::jacobians): every kind and
  // pairing, with and without random joint frames and offsets. The rows are the same expressions
  // as with rates, so they agree to round-off (measured 0); gamma, built from the rates and
  // biases alone, is exactly zero.
  constexpr int NM = T::value;
  double worst = 0.0;
  for_each_geometry_pairing_kind<NM>(606 + NM, [&](auto kind, const auto& ci, const auto& cj) {
    constexpr JointKind K = decltype(kind)::value;
    using CI = std::decay_t<decltype(ci)>;
    using CJ = std::decay_t<decltype(cj)>;
    const auto full = evaluate<K>(ci, cj);
    const auto bare = evaluate<K, CI, CJ, false>(ci, cj);
    double d = std::max({(full.value - bare.value).cwiseAbs().maxCoeff(), (full.Jy_i - bare.Jy_i).cwiseAbs().maxCoeff(),
                         (full.Jy_j - bare.Jy_j).cwiseAbs().maxCoeff(), (full.Ca_i - bare.Ca_i).cwiseAbs().maxCoeff(),
                         (full.Ca_j - bare.Ca_j).cwiseAbs().maxCoeff()});
    if constexpr (CI::nm > 0) d = std::max(d, (full.Ja_i - bare.Ja_i).cwiseAbs().maxCoeff());
    if constexpr (CJ::nm > 0) d = std::max(d, (full.Ja_j - bare.Ja_j).cwiseAbs().maxCoeff());
    CHECK(d <= 1e-15 * std::max(1.0, full.Jy_i.cwiseAbs().maxCoeff() + full.value.cwiseAbs().maxCoeff()));
    CHECK(bare.gamma.isZero(0.0));
    CHECK(!full.gamma.isZero(0.0));  // the moving states have rates: the check above can fail
    worst = std::max(worst, d);
  });
  MESSAGE("NM = " << NM << ": max difference with and without rates " << worst);
}

TEST_CASE_TEMPLATE("values alone: the same value and rate as the full evaluation", T, std::integral_constant<int, 0>,
                   std::integral_constant<int, 8>) {
  // What a correction in a factorisation it already holds reads (joints::joint_motion,
  // system::JointDepth::values and values_and_rates): every kind and pairing, with and without
  // random joint frames and offsets, random node frames included (for_each_pairing). The values
  // are the full evaluation's expressions, so they agree to round-off (measured 0 on this
  // machine); the rates are those expressions differentiated along v, against the full
  // evaluation's Jacobians times v: round-off of sums of some twenty terms of order one, measured
  // 1.4e-14 at 8 modes, so 1e-13 of the largest rate (a wrong term is of order one). Sides without
  // rates (JointDepth::values) give the same values and zero rates.
  constexpr int NM = T::value;
  double worst_value = 0.0, worst_rate = 0.0, scale = 0.0, rate_scale = 0.0;
  for_each_geometry_pairing_kind<NM>(808 + NM, [&](auto kind, const auto& ci, const auto& cj) {
    constexpr JointKind K = decltype(kind)::value;
    constexpr int R = joints::joint_rows(K);
    using CI = std::decay_t<decltype(ci)>;
    using CJ = std::decay_t<decltype(cj)>;
    const auto full = evaluate<K>(ci, cj);
    const RowVector<R> full_rate = constraint_rate(full, velocity(ci), velocity(cj));
    const auto joint = make_joint<K, CI, CJ>();
    joints::JointMotion<R, double> bare, moving;
    with_side<false>(ci, [&](const auto& si) {
      with_side<false>(cj, [&](const auto& sj) { bare = joints::joint_motion(joint, si, sj); });
    });
    with_side<true>(ci, [&](const auto& si) {
      with_side<true>(cj, [&](const auto& sj) { moving = joints::joint_motion(joint, si, sj); });
    });
    const double dv = std::max((bare.value - full.value).cwiseAbs().maxCoeff(), (moving.value - full.value).cwiseAbs().maxCoeff());
    const double dr = (moving.rate - full_rate).cwiseAbs().maxCoeff();
    CHECK(dv <= 1e-15 * std::max(1.0, full.value.cwiseAbs().maxCoeff()));
    CHECK(dr <= 1e-13 * std::max(1.0, full_rate.cwiseAbs().maxCoeff()));
    CHECK(bare.rate.isZero(0.0));
    worst_value = std::max(worst_value, dv);
    worst_rate = std::max(worst_rate, dr);
    scale = std::max(scale, full.value.cwiseAbs().maxCoeff());
    rate_scale = std::max(rate_scale, full_rate.cwiseAbs().maxCoeff());
  });
  CHECK(scale > 0.1);  // random states: far from assembled and moving, so a wrong row would show
  CHECK(rate_scale > 0.1);
  MESSAGE("NM = " << NM << ": max difference from the full evaluation, values " << worst_value << ", rates " << worst_rate);
}
