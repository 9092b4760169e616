#pragma once
// Projection operator (Eq. 24) for the adaptive laws (Lavretsky and Wise; Hovakimyan and Cao [7]).
// With the convex function
//     h(phi) = ((eps + 1) phi^T phi - phi_max^2) / (eps phi_max^2)              (Eq. 24)
// h <= 0 inside the ball |phi| <= phi_max / sqrt(1 + eps) and h = 1 on |phi| = phi_max, so a
// continuous-time law phi_dot = Gamma Proj(phi, y) keeps |phi| <= phi_max, and for any phi* with
// h(phi*) <= 0: (phi - phi*)^T (Proj(phi, y) - y) <= 0 (it never adds to the Lyapunov derivative).
#include <cmath>

#include <Eigen/Core>

namespace rotorftc::control {

/// h(phi) of Eq. 24.
template <int N>
double projection_h(const Eigen::Matrix<double, N, 1>& phi, double phi_max, double eps) {
  const double m2 = phi_max * phi_max;
  return ((eps + 1.0) * phi.squaredNorm() - m2) / (eps * m2);
}

/// Proj(phi, y) of Eq. 24.
template <int N>
Eigen::Matrix<double, N, 1> projection(const Eigen::Matrix<double, N, 1>& phi,
                                       const Eigen::Matrix<double, N, 1>& y, double phi_max,
                                       double eps) {
  const double h = projection_h<N>(phi, phi_max, eps);
  if (h < 0.0) return y;
  // grad h = 2 (eps + 1) phi / (eps phi_max^2): only its direction phi / |phi| matters.
  const double n2 = phi.squaredNorm();
  const double gy = phi.dot(y);
  if (gy <= 0.0 || n2 <= 0.0) return y;
  return y - phi * (gy / n2) * h;
}

/// Scalar Proj for an estimate kept in [lo, hi]: Eq. 24 on phi = w - (lo + hi) / 2 with
/// phi_max = (hi - lo) / 2.
inline double projection_interval(double w, double y, double lo, double hi, double eps) {
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Eigen::Matrix<double, 1, 1> phi(w - mid), yy(y);
  return projection<1>(phi, yy, half, eps)[0];
}

}  // namespace rotorftc::control
