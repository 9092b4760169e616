#pragma once
// A branch-free test that every value of several scalars, vectors and quaternions is finite, for
// the per-step input checks of the controllers and the simulator. 0 * x is 0 for a finite x and
// NaN for an infinite or NaN one, so the sum of 0 * x over every value is 0 exactly when all are
// finite (and, unlike a plain sum, it cannot overflow). Eigen's allFinite() compares x - x with
// itself value by value and costs several times more per call.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rotorftc::math {
namespace detail {
inline double zero_times(double x) { return 0.0 * x; }
template <class Derived>
double zero_times(const Eigen::DenseBase<Derived>& x) {
  return (0.0 * x.derived().array()).sum();  // 0 for an empty vector
}
template <class Scalar>
double zero_times(const Eigen::Quaternion<Scalar>& q) {
  return zero_times(q.coeffs());
}
}  // namespace detail

/// True when every value of every argument is finite (no NaN, no infinity).
template <class... T>
bool all_finite(const T&... xs) {
  return (0.0 + ... + detail::zero_times(xs)) == 0.0;
}

}  // namespace rotorftc::math
