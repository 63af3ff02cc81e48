#pragma once
// Named fixed-size Eigen aliases shared by every layer. Sizes flow from template parameters;
// the aliases keep declarations readable and stop `auto` from creeping onto expressions.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace flexcond {

using Index = Eigen::Index;

template <class S> using Vector3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vector6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Matrix6 = Eigen::Matrix<S, 6, 6>;
template <class S> using Quaternion = Eigen::Quaternion<S>;
template <class S> using AngleAxis = Eigen::AngleAxis<S>;
template <class S, int N> using VectorN = Eigen::Matrix<S, N, 1>;  ///< fixed size from a template parameter
template <class S> using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

using Vector3d = Vector3<double>;
using Vector6d = Vector6<double>;
using Matrix3d = Matrix3<double>;
using Matrix6d = Matrix6<double>;

/// A tolerance of the run-time wing for scalar S: `tol` (the value the library was tuned with in
/// double), raised to `ulps` machine epsilons of S where S cannot resolve `tol` (float: 1.2e-7).
/// Callers pick ulps * 2.2e-16 < tol, so in double the result is exactly `tol` and double runs do
/// not change.
template <class S>
constexpr S tolerance_for(double tol, double ulps) noexcept {
  const double floor = ulps * static_cast<double>(Eigen::NumTraits<S>::epsilon());
  return static_cast<S>(tol > floor ? tol : floor);
}

/// Whether every coefficient of x is finite. Eigen's allFinite() tests the coefficients one by
/// one, with a branch after each (a scalar loop); here x * 0 is 0 where x is finite and NaN where
/// it is infinite or NaN, and one vectorised sum carries any NaN to its end.
template <class Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) noexcept {
#ifdef __FAST_MATH__  // x * 0 may fold to 0: keep Eigen's test
  return x.allFinite();
#else
  using S = typename Derived::Scalar;
  return (x.derived().array() * S(0)).sum() == S(0);
#endif
}

/// Whether a and b of one size hold the same finite values: |a - b| sums to 0 exactly then (and
/// to NaN where an entry is not finite), one vectorised reduction where Eigen's a == b tests the
/// coefficients one by one.
template <class DA, class DB>
bool same_values(const Eigen::DenseBase<DA>& a, const Eigen::DenseBase<DB>& b) noexcept {
  using S = typename DA::Scalar;
  return (a.derived().array() - b.derived().array()).abs().sum() == S(0);
}

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
template <class Derived>
Matrix3<typename Derived::Scalar> skew(const Eigen::MatrixBase<Derived>& a) noexcept {
  using S = typename Derived::Scalar;
  Matrix3<S> m;
  m << S(0), -a(2), a(1),
       a(2), S(0), -a(0),
      -a(1), a(0), S(0);
  return m;
}

/// a * x where the inner dimension is a body's mode count, evaluated to a fixed size; zero when
/// that count is 0 (a rigid body). Eigen forms each coefficient of a product with an empty inner
/// dimension from blocks of the empty factors, whose null data pointers it offsets (undefined
/// behaviour, reported by UBSan's pointer-overflow check). modal_lazy_product: the same for the
/// coefficient-wise a.lazyProduct(x), so each site keeps its rounding.
template <class DA, class DX>
Eigen::Matrix<typename DA::Scalar, DA::RowsAtCompileTime, DX::ColsAtCompileTime> modal_product(
    const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DX>& x) noexcept {
  using Out = Eigen::Matrix<typename DA::Scalar, DA::RowsAtCompileTime, DX::ColsAtCompileTime>;
  if constexpr (DA::ColsAtCompileTime == 0) return Out::Zero();
  else return a * x;
}
template <class DA, class DX>
Eigen::Matrix<typename DA::Scalar, DA::RowsAtCompileTime, DX::ColsAtCompileTime> modal_lazy_product(
    const Eigen::MatrixBase<DA>& a, const Eigen::MatrixBase<DX>& x) noexcept {
  using Out = Eigen::Matrix<typename DA::Scalar, DA::RowsAtCompileTime, DX::ColsAtCompileTime>;
  if constexpr (DA::ColsAtCompileTime == 0) return Out::Zero();
  else return a.lazyProduct(x);
}

}  // namespace flexcond
