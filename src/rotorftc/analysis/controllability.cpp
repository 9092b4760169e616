#include "rotorftc/analysis/controllability.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rotorftc::analysis {
namespace {

template <int K>
using Vec = Eigen::Matrix<double, K, 1>;
template <int K>
using Generators = Eigen::Matrix<double, K, Eigen::Dynamic, Eigen::ColMajor, K, kMaxRotors>;

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument(what); }

// Normal of the hyperplane spanned by K-1 vectors in K dimensions (generalised cross product):
// xi_m = (-1)^m det(U without row m). Its norm is the (K-1)-volume of the parallelotope of the
// vectors, so for unit vectors it is 1 when they are orthogonal and 0 when they are dependent.
template <int K>
Vec<K> normal_of(const std::array<Vec<K>, K - 1>& u) {
  Vec<K> xi;
  for (int m = 0; m < K; ++m) {
    Eigen::Matrix<double, K - 1, K - 1> minor;
    int rr = 0;
    for (int r = 0; r < K; ++r) {
      if (r == m) continue;
      for (int c = 0; c < K - 1; ++c) minor(rr, c) = u[static_cast<std::size_t>(c)](r);
      ++rr;
    }
    xi(m) = ((m % 2 == 0) ? 1.0 : -1.0) * minor.determinant();
  }
  return xi;
}

struct ZonotopeResult {
  double distance = 0.0;
  int facets = 0;
  int rank = 0;
};

// Signed distance from G to the boundary of { sum t_i g_i, t_i in [0, 1] } (see the header).
template <int K>
ZonotopeResult signed_distance(const Generators<K>& g_all, const Vec<K>& G, const Tolerances& tol) {
  static_assert(K >= 2 && K <= 4, "wrench spaces of 2 to 4 dimensions");
  double longest = 0.0;
  for (Eigen::Index j = 0; j < g_all.cols(); ++j) longest = std::max(longest, g_all.col(j).norm());

  // Drop the zero generators (lost rotors): they add nothing to Omega.
  Generators<K> g(K, 0);
  Generators<K> unit(K, 0);
  for (Eigen::Index j = 0; j < g_all.cols(); ++j) {
    const double n = g_all.col(j).norm();
    if (n > 0.0 && n > tol.zero_generator * longest) {
      const Eigen::Index c = g.cols();
      g.conservativeResize(Eigen::NoChange, c + 1);
      unit.conservativeResize(Eigen::NoChange, c + 1);
      g.col(c) = g_all.col(j);
      unit.col(c) = g_all.col(j) / n;
    }
  }
  const int n = static_cast<int>(g.cols());

  ZonotopeResult out;
  double scale = G.norm();
  for (int j = 0; j < n; ++j) scale += g.col(j).norm();
  if (n == 0) {
    out.distance = -G.norm();  // Omega = {0}
    if (std::abs(out.distance) <= tol.zero_acai * scale) out.distance = 0.0;
    return out;
  }

  Eigen::JacobiSVD<Generators<K>> svd(unit, Eigen::ComputeFullU);
  svd.setThreshold(tol.rank);
  out.rank = static_cast<int>(svd.rank());

  const Vec<K> c = 0.5 * g.rowwise().sum();
  const Vec<K> Gc = G - c;
  double best = std::numeric_limits<double>::infinity();

  // Every choice of K-1 generators, indices idx[0] < idx[1] < ... (at most C(8,3) = 56).
  constexpr int kPick = K - 1;
  if (n >= kPick) {
    std::array<int, kPick> idx{};
    for (int i = 0; i < kPick; ++i) idx[static_cast<std::size_t>(i)] = i;
    while (true) {
      std::array<Vec<K>, kPick> u;
      for (int i = 0; i < kPick; ++i)
        u[static_cast<std::size_t>(i)] = unit.col(idx[static_cast<std::size_t>(i)]);
      Vec<K> xi = normal_of<K>(u);
      const double volume = xi.norm();
      if (volume > tol.facet_volume) {
        xi /= volume;
        double h = 0.0;
        for (int j = 0; j < n; ++j) h += std::abs(xi.dot(g.col(j)));
        best = std::min(best, 0.5 * h - std::abs(xi.dot(Gc)));
        ++out.facets;
      }
      // Next combination.
      int i = kPick - 1;
      while (i >= 0 && idx[static_cast<std::size_t>(i)] == n - kPick + i) --i;
      if (i < 0) break;
      ++idx[static_cast<std::size_t>(i)];
      for (int k = i + 1; k < kPick; ++k)
        idx[static_cast<std::size_t>(k)] = idx[static_cast<std::size_t>(k - 1)] + 1;
    }
  }

  if (out.facets == 0) {
    // The generators span at most K-2 dimensions: Omega has no facet and no interior. Report
    // minus the distance from G to the span (Omega lies in it), 0 when G lies in the span.
    const int r = out.rank;
    const auto Ur = svd.matrixU().leftCols(r);
    best = -(G - Ur * (Ur.transpose() * G)).norm();
  }
  if (std::abs(best) <= tol.zero_acai * scale) best = 0.0;
  out.distance = best;
  return out;
}

void check_map(const EffectivenessMatrix& B, const RotorVector& u_max) {
  const Eigen::Index n = B.cols();
  if (n < 1 || n > kMaxRotors)
    bad("rotor count = " + std::to_string(n) + ": expected 1.." + std::to_string(kMaxRotors));
  if (u_max.size() != n)
    bad("u_max size = " + std::to_string(u_max.size()) + ": expected one limit per rotor (" +
        std::to_string(n) + ")");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!B.col(i).allFinite())
      bad("B column " + std::to_string(i + 1) + ": expected finite entries");
    if (!std::isfinite(u_max(i)) || u_max(i) < 0.0)
      bad("u_max[" + std::to_string(i + 1) + "] = " + num(u_max(i)) +
          ": expected a finite value >= 0");
  }
}

template <int K>
Generators<K> generators(const EffectivenessMatrix& B, const RotorVector& u_max) {
  Generators<K> g(K, B.cols());
  for (Eigen::Index i = 0; i < B.cols(); ++i) g.col(i) = u_max(i) * B.col(i).template head<K>();
  return g;
}

// Rank condition on the hover model with K wrench rows (4 with yaw, 3 without); lost rotors
// (zero generators) are no inputs.
template <int K>
int hover_kalman_rank(const Generators<K>& g, const Vec<K>& J, double rel_tol) {
  Eigen::MatrixXd M(K, 0);
  for (Eigen::Index j = 0; j < g.cols(); ++j) {
    if (g.col(j).norm() == 0.0) continue;
    M.conservativeResize(Eigen::NoChange, M.cols() + 1);
    M.col(M.cols() - 1) = g.col(j).cwiseQuotient(J);
  }
  if (M.cols() == 0) return 0;
  // Equilibrate: scaling a state pair (angle, rate) by the same factor leaves A unchanged and the
  // rank too; scaling an input column likewise. Then the relative tolerance means the same in
  // every row whatever the units (N against N m, kg against kg m^2).
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    const double m = M.row(r).cwiseAbs().maxCoeff();
    if (m > 0.0) M.row(r) /= m;
  }
  for (Eigen::Index c = 0; c < M.cols(); ++c) M.col(c) /= M.col(c).norm();
  constexpr int kStates = 2 * K;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kStates, kStates);
  A.topRightCorner(K, K).setIdentity();
  Eigen::MatrixXd Bc = Eigen::MatrixXd::Zero(kStates, M.cols());
  Bc.bottomRows(K) = M;
  return kalman_rank(A, Bc, rel_tol);
}

void check_airframe(const HoverAirframe& a) {
  if (!(a.mass_kg > 0.0) || !std::isfinite(a.mass_kg))
    bad("mass_kg = " + num(a.mass_kg) + ": expected a finite value > 0");
  if (!(a.gravity_mps2 > 0.0) || !std::isfinite(a.gravity_mps2))
    bad("gravity_mps2 = " + num(a.gravity_mps2) + ": expected a finite value > 0");
  for (int i = 0; i < 3; ++i)
    if (!(a.inertia_kgm2(i) > 0.0) || !std::isfinite(a.inertia_kgm2(i)))
      bad("inertia_kgm2[" + std::to_string(i) + "] = " + num(a.inertia_kgm2(i)) +
          ": expected a finite value > 0");
}

}  // namespace

ThrustMap thrust_map(std::span<const RotorGeometry> rotors) {
  const auto n = static_cast<Eigen::Index>(rotors.size());
  if (n < 1 || n > kMaxRotors)
    bad("rotors: " + std::to_string(n) + " given: expected 1.." + std::to_string(kMaxRotors));
  ThrustMap map{EffectivenessMatrix(4, n), RotorVector(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const RotorGeometry& r = rotors[static_cast<std::size_t>(i)];
    const std::string key = "rotors[" + std::to_string(i + 1) + "].";
    if (!r.position_m.allFinite()) bad(key + "position_m: expected finite coordinates");
    if (r.spin != 1 && r.spin != -1)
      bad(key + "spin = " + std::to_string(r.spin) + ": expected +1 (ccw) or -1 (cw)");
    if (!(r.thrust_coeff_N_per_rpm2 > 0.0) || !std::isfinite(r.thrust_coeff_N_per_rpm2))
      bad(key + "thrust_coeff_N_per_rpm2 = " + num(r.thrust_coeff_N_per_rpm2) +
          ": expected a finite value > 0");
    if (!(r.torque_coeff_Nm_per_rpm2 >= 0.0) || !std::isfinite(r.torque_coeff_Nm_per_rpm2))
      bad(key + "torque_coeff_Nm_per_rpm2 = " + num(r.torque_coeff_Nm_per_rpm2) +
          ": expected a finite value >= 0");
    if (!(r.speed_max_rpm > 0.0) || !std::isfinite(r.speed_max_rpm))
      bad(key + "speed_max_rpm = " + num(r.speed_max_rpm) + ": expected a finite value > 0");
    const double n_axis = r.axis.norm();
    if (!r.axis.allFinite() || !(n_axis > 0.0) || !(r.axis.z() < 0.0))
      bad(key + "axis: expected a finite thrust direction with an upward component (z < 0)");
    if (r.axis == Vec3(0.0, 0.0, -1.0)) {
      map.per_thrust.col(i) << 1.0, -r.position_m.y(), r.position_m.x(),
          r.spin * r.torque_coeff_Nm_per_rpm2 / r.thrust_coeff_N_per_rpm2;
    } else {
      const Vec3 a = r.axis / n_axis;
      const double k = r.torque_coeff_Nm_per_rpm2 / r.thrust_coeff_N_per_rpm2;
      map.per_thrust(0, i) = -a.z();
      map.per_thrust.col(i).tail<3>() = r.position_m.cross(a) - (r.spin * k) * a;
    }
    map.thrust_max_N(i) = r.thrust_coeff_N_per_rpm2 * r.speed_max_rpm * r.speed_max_rpm;
  }
  return map;
}

double acai(const EffectivenessMatrix& B, const RotorVector& u_max, const Wrench& G,
            const Tolerances& tol) {
  check_map(B, u_max);
  return signed_distance<4>(generators<4>(B, u_max), G, tol).distance;
}

double acai_without_yaw(const EffectivenessMatrix& B, const RotorVector& u_max, const Wrench& G,
                        const Tolerances& tol) {
  check_map(B, u_max);
  return signed_distance<3>(generators<3>(B, u_max), G.head<3>(), tol).distance;
}

ControllabilityReport analyse(const EffectivenessMatrix& B, const RotorVector& u_max,
                              const HoverAirframe& airframe, const Tolerances& tol) {
  check_map(B, u_max);
  check_airframe(airframe);
  ControllabilityReport r;
  r.hover_wrench << airframe.mass_kg * airframe.gravity_mps2, 0.0, 0.0, 0.0;

  const Generators<4> g4 = generators<4>(B, u_max);
  const Generators<3> g3 = generators<3>(B, u_max);
  const ZonotopeResult z4 = signed_distance<4>(g4, r.hover_wrench, tol);
  const ZonotopeResult z3 = signed_distance<3>(g3, r.hover_wrench.head<3>(), tol);
  r.acai_with_yaw = z4.distance;
  r.acai_without_yaw = z3.distance;
  r.rank_with_yaw = z4.rank;
  r.rank_without_yaw = z3.rank;
  r.facets_with_yaw = z4.facets;
  r.facets_without_yaw = z3.facets;

  const Vec<4> J4(airframe.mass_kg, airframe.inertia_kgm2(0), airframe.inertia_kgm2(1),
                  airframe.inertia_kgm2(2));
  r.kalman_rank_with_yaw = hover_kalman_rank<4>(g4, J4, tol.rank);
  r.kalman_rank_without_yaw = hover_kalman_rank<3>(g3, J4.head<3>(), tol.rank);
  r.controllable_with_yaw = r.kalman_rank_with_yaw == 8 && r.acai_with_yaw > 0.0;
  r.controllable_without_yaw = r.kalman_rank_without_yaw == 6 && r.acai_without_yaw > 0.0;
  return r;
}

ControllabilityReport analyse(std::span<const RotorGeometry> rotors,
                              const RotorVector& effectiveness, const HoverAirframe& airframe,
                              const Tolerances& tol) {
  const ThrustMap map = thrust_map(rotors);
  if (effectiveness.size() != map.thrust_max_N.size())
    bad("effectiveness size = " + std::to_string(effectiveness.size()) +
        ": expected one value per rotor (" + std::to_string(map.thrust_max_N.size()) + ")");
  for (Eigen::Index i = 0; i < effectiveness.size(); ++i)
    if (!(effectiveness(i) >= 0.0 && effectiveness(i) <= 1.0))
      bad("effectiveness[" + std::to_string(i + 1) + "] = " + num(effectiveness(i)) +
          ": expected 0..1");
  const RotorVector u_max = map.thrust_max_N.cwiseProduct(effectiveness);
  return analyse(map.per_thrust, u_max, airframe, tol);
}

int kalman_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bc, double rel_tol) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || Bc.rows() != n) bad("kalman_rank: expected A n x n and Bc n x m");
  if (Bc.cols() == 0 || n == 0) return 0;
  Eigen::MatrixXd C(n, n * Bc.cols());
  Eigen::MatrixXd block = Bc;
  for (Eigen::Index k = 0; k < n; ++k) {
    C.middleCols(k * Bc.cols(), Bc.cols()) = block;
    block = A * block;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C);
  svd.setThreshold(rel_tol);
  return static_cast<int>(svd.rank());
}

}  // namespace rotorftc::analysis
