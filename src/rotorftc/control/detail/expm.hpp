#pragma once
// Matrix exponential of a small fixed-size matrix by scaling and squaring with a Taylor series.
// Used once at set-up (filter discretisation), never per step.
#include <cmath>

#include <Eigen/Core>

namespace rotorftc::control::detail {

template <int N>
Eigen::Matrix<double, N, N> expm(const Eigen::Matrix<double, N, N>& M) {
  using Mat = Eigen::Matrix<double, N, N>;
  // Scale so that ||M / 2^s||_1 <= 0.25; 18 Taylor terms then reach double precision.
  const double norm = M.cwiseAbs().colwise().sum().maxCoeff();
  int s = 0;
  if (norm > 0.25) s = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
  const Mat A = M / std::ldexp(1.0, s);
  Mat term = Mat::Identity();
  Mat E = Mat::Identity();
  for (int k = 1; k <= 18; ++k) {
    term = term * A / static_cast<double>(k);
    E += term;
  }
  for (int i = 0; i < s; ++i) E = E * E;
  return E;
}

}  // namespace rotorftc::control::detail
