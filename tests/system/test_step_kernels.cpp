// The per-step kernels that replace library calls with cheaper forms, each against the form it
// replaces: the finite and equality tests against Eigen's allFinite() and ==, the retraction's
// series against AngleAxis and normalized(), and the small Cholesky against Eigen's LLT.
#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>

#include "flexcond/solvers/small_cholesky.hpp"
#include "flexcond/system/state.hpp"

using namespace flexcond;

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST_CASE("all_finite agrees with Eigen's allFinite, whatever the size and the entries") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 7);
  const double special[] = {0.0, -0.0, 1e308, -1e308, 4.9e-324, inf, -inf, not_a_number};
  for (int n : {0, 1, 3, 4, 7, 8, 17, 140, 291}) {
    for (int trial = 0; trial < 50; ++trial) {
      VectorX<double> x = VectorX<double>::Random(n);
      // Zero, one or a few special entries at random places.
      for (int k = 0; k < trial % 4 && n > 0; ++k) x[rng() % n] = special[pick(rng)];
      CHECK(all_finite(x) == x.allFinite());
    }
  }
  // Finite entries whose sum overflows are still finite.
  CHECK(all_finite(VectorX<double>::Constant(10, 1e308)));
  const Eigen::Matrix<double, 3, 2> m = Eigen::Matrix<double, 3, 2>::Ones();
  CHECK(all_finite(m));
  CHECK(all_finite(m.col(1)));
  Eigen::Matrix<float, 5, 1> f = Eigen::Matrix<float, 5, 1>::Constant(3e38f);
  CHECK(all_finite(f));
  f[2] = std::numeric_limits<float>::infinity();
  CHECK_FALSE(all_finite(f));
}

TEST_CASE("same_values agrees with Eigen's == on finite entries, and a NaN is never the same") {
  std::mt19937 rng(11);
  for (int n : {0, 1, 5, 8, 150}) {
    for (int trial = 0; trial < 30; ++trial) {
      const VectorX<double> a = VectorX<double>::Random(n);
      VectorX<double> b = a;
      if (n > 0 && trial % 3 == 1) b[rng() % n] = std::nextafter(b[0], 2.0);  // one ulp off somewhere
      if (n > 0 && trial % 3 == 2) b[rng() % n] = -0.0 * a[0];                 // a signed zero
      CHECK(same_values(a, b) == (a == b));
    }
  }
  VectorX<double> a = VectorX<double>::Zero(4), b = a;
  b[1] = -0.0;
  CHECK(same_values(a, b));  // +0 and -0 are equal values
  a[2] = b[2] = 4.9e-324;    // the smallest subnormal
  CHECK(same_values(a, b));
  b[2] = 0.0;
  CHECK_FALSE(same_values(a, b));
  a[2] = b[2] = not_a_number;
  CHECK_FALSE(same_values(a, b));
  a[2] = b[2] = 1e308;
  a[3] = -1e308;
  b[3] = 1e308;  // a difference that overflows
  CHECK_FALSE(same_values(a, b));
}

namespace {
/// q (+) delta for one body with AngleAxis and normalized(), the reference for body_retract.
template <int NM>
VectorN<double, 7 + NM> reference_retract(const VectorN<double, 7 + NM>& q, const VectorN<double, 6 + NM>& delta) {
  VectorN<double, 7 + NM> out = q;
  out.template head<3>() += delta.template head<3>();
  const Vector3d dpi = delta.template segment<3>(3);
  const double angle = dpi.norm();
  const Quaternion<double> dq =
      angle > 0.0 ? Quaternion<double>(Eigen::AngleAxisd(angle, dpi / angle)) : Quaternion<double>::Identity();
  const Quaternion<double> p = (Quaternion<double>(q[3], q[4], q[5], q[6]) * dq).normalized();
  out[3] = p.w();
  out.template segment<3>(4) = p.vec();
  out.template tail<NM>() += delta.template tail<NM>();
  return out;
}
}  // namespace

TEST_CASE("the retraction's series and renormalisation agree with AngleAxis and normalized() to round-off") {
  constexpr int NM = 2;
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  // Angles on both sides of the series' bound (0.2 rad) and of the renormalisation's (|e| < 1e-8).
  const double angles[] = {0.0, 1e-300, 1e-12, 1e-6, 1e-3, 0.05, 0.1999999, 0.2000001, 0.5, 2.0, 3.1};
  const double norms[] = {1.0, 1.0 + 3e-9, 1.0 - 9e-9, 1.0 + 2e-8, 1.3, 0.2};
  double worst = 0.0;
  for (double angle : angles)
    for (double norm : norms)
      for (int trial = 0; trial < 20; ++trial) {
        VectorN<double, 7 + NM> q;
        q.head<3>() = Vector3d(n01(rng), n01(rng), n01(rng));
        Eigen::Vector4d p(n01(rng), n01(rng), n01(rng), n01(rng));
        q.segment<4>(3) = norm * p.normalized();
        q.tail<NM>() = Eigen::Vector2d(n01(rng), n01(rng));
        VectorN<double, 6 + NM> delta;
        Vector3d axis(n01(rng), n01(rng), n01(rng));
        delta.head<3>() = Vector3d(n01(rng), n01(rng), n01(rng));
        delta.segment<3>(3) = angle * axis.normalized();
        delta.tail<NM>() = Eigen::Vector2d(n01(rng), n01(rng));
        const VectorN<double, 7 + NM> expected = reference_retract<NM>(q, delta);
        VectorN<double, 7 + NM> got = q;
        system::detail::body_retract<NM>(got.data(), delta.data());
        worst = std::max(worst, (got - expected).cwiseAbs().maxCoeff());
        // A unit quaternion to round-off, whatever the input's norm.
        CHECK(std::abs(got.segment<4>(3).norm() - 1.0) < 4e-16);
      }
  MESSAGE("largest difference from AngleAxis and normalized(): " << worst);
  // Each quaternion entry is a few roundings of products of entries below 1 in size; the
  // series' truncation (< 3e-21) and the renormalisation's (< 4e-17) are below them.
  CHECK(worst < 1e-15);
  // A NaN increment makes the quaternion NaN, never the identity.
  for (double bad : {not_a_number, inf}) {
    VectorN<double, 7 + NM> q = VectorN<double, 7 + NM>::Zero();
    q[3] = 1.0;
    VectorN<double, 6 + NM> delta = VectorN<double, 6 + NM>::Zero();
    delta[4] = bad;
    system::detail::body_retract<NM>(q.data(), delta.data());
    CHECK(std::isnan(q[3]));
  }
}

TEST_CASE("the small Cholesky equals Eigen's LLT, keeps 1 / L(j, j), and names the first dependent row") {
  std::mt19937 rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Random();
    // Condition numbers up to ~1e8: a scaled Gram matrix plus a small ridge.
    const double ridge = std::pow(10.0, -static_cast<double>(trial % 9));
    const Eigen::Matrix<double, 6, 6> A = B * B.transpose() + ridge * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 6, 6> L = A;
    Vector6<double> inv;
    REQUIRE(solvers::detail::cholesky_in_place<6>(L, nullptr, inv.data()));
    const Eigen::Matrix<double, 6, 6> expected = A.llt().matrixL();
    const Eigen::Matrix<double, 6, 6> lower = L.triangularView<Eigen::Lower>();
    // Backward stable both: the factors agree to the condition number times eps, relative.
    const double cond = 1.0 / ridge * A.norm();
    worst = std::max(worst, (lower - expected).norm() / expected.norm() / cond);
    CHECK((lower - expected).norm() <= 1e-14 * cond * expected.norm());
    CHECK((lower * lower.transpose() - A).norm() <= 1e-14 * A.norm());
    for (int j = 0; j < 6; ++j) CHECK(inv[j] * L(j, j) == doctest::Approx(1.0).epsilon(1e-15));
    // A 5 x 5 block of a 6 x 6 store, as the Schur blocks are held.
    Eigen::Matrix<double, 6, 6> store = A;
    REQUIRE(solvers::detail::cholesky_in_place<5>(store.topLeftCorner<5, 5>()));
    const Eigen::Matrix<double, 5, 5> expected5 = A.topLeftCorner<5, 5>().llt().matrixL();
    const Eigen::Matrix<double, 5, 5> lower5 = store.topLeftCorner<5, 5>().triangularView<Eigen::Lower>();
    CHECK((lower5 - expected5).norm() <= 1e-14 * cond * expected5.norm());
  }
  MESSAGE("largest factor difference from LLT, relative, over the condition number: " << worst);
  // A = V V^T with row 3 of V the combination g0 - 2 g1 of rows 0 and 1 (rank 5): the pivot of
  // row 3 is round-off, rejected, and named.
  Eigen::Matrix<double, 6, 6> V = Eigen::Matrix<double, 6, 6>::Random();
  V.row(3) = V.row(0) - 2.0 * V.row(1);
  Eigen::Matrix<double, 6, 6> A = V * V.transpose();
  int failed = -1;
  CHECK_FALSE(solvers::detail::cholesky_in_place<6>(A, &failed));
  CHECK(failed == 3);
}
