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

using Vector3d = Vector3<double>;
using Vector6d = Vector6<double>;
using Matrix3d = Matrix3<double>;
using Matrix6d = Matrix6<double>;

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

}  // namespace flexcond
