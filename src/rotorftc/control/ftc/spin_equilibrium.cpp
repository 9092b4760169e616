#include "rotorftc/control/ftc/spin_equilibrium.hpp"

#include <algorithm>
#include <cmath>

#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control::ftc {

int opposite_rotor(const model::Airframe& a, int i) {
  const Vec3 pi = a.position_m(i);
  int best = -1;
  double best_c = 0.0;
  for (int j = 0; j < a.n_rotors(); ++j) {
    if (j == i) continue;
    const Vec3 pj = a.position_m(j);
    const double c = -pi.dot(pj) / (pi.norm() * pj.norm() + 1e-300);
    if (c > best_c) {
      best_c = c;
      best = j;
    }
  }
  return best_c > 0.9 ? best : -1;
}

namespace {

struct Ctx {
  const model::Airframe* a;
  const RotorVector* e;
  int f, o, c0, c1;
  double rho, w_usable;
  double weight_N;  // the vertical force to hold: m g times the weight scale
};

// Rotor squares (rpm^2) for the cross square s (rpm^2).
void squares(const Ctx& c, double s, RotorVector* w) {
  w->setZero(c.a->n_rotors());
  (*w)[c.c0] = s;
  (*w)[c.c1] = s;
  (*w)[c.o] = (*c.e)[c.o] > 1e-6 ? c.rho * s : 0.0;  // a lost opposite rotor is stopped
  const double ef = (*c.e)[c.f];
  (*w)[c.f] = ef > 1e-6 ? std::min(c.rho * s / ef, c.w_usable) : 0.0;
}

Eigen::Vector4d equations(const Ctx& c, const Eigen::Vector4d& x, double s_scale) {
  const model::Airframe& a = *c.a;
  const Vec3 w(x[0], x[1], x[2]);
  RotorVector sq;
  squares(c, x[3] * s_scale, &sq);
  // The moment equations: the rotational dynamics (the plant's one function) at rest, for the
  // rotors' moment and angular momentum at these speeds.
  Wrench U = Wrench::Zero();
  RotorVector rpm(a.n_rotors());
  for (int i = 0; i < a.n_rotors(); ++i) {
    U += a.B().col(i) * ((*c.e)[i] * sq[i]);
    rpm[i] = std::sqrt(std::max(sq[i], 0.0));
  }
  const Vec3 M = model::moment_balance(a.body().inertia_kgm2, a.body().drag_rotational_Nms2, w,
                                       U.tail<3>(), a.rotor_momentum(rpm));
  Eigen::Vector4d F;
  F << M, 0.0;
  const double wn = std::max(w.norm(), 1e-9);
  F[3] = (U[0] * std::abs(w[2]) / wn - c.weight_N) / a.body().mass_kg * 0.01;
  return F;
}

}  // namespace

SpinEquilibrium solve_spin_equilibrium(const model::Airframe& a, const RotorVector& e, int failed,
                                       const SpinDesign& d, double weight_scale) {
  SpinEquilibrium out;
  out.rotor_rpm = RotorVector::Zero(a.n_rotors());
  if (a.n_rotors() != 4 || failed < 0 || failed >= 4 || e.size() != 4) return out;
  const int o = opposite_rotor(a, failed);
  if (o < 0) return out;
  int cr[2], k = 0;
  for (int i = 0; i < 4; ++i)
    if (i != failed && i != o) cr[k++] = i;
  const double wmax = a.speed_max_rpm()[failed] * a.speed_max_rpm()[failed];
  Ctx c{&a,
        &e,
        failed,
        o,
        cr[0],
        cr[1],
        d.opposite_ratio,
        wmax * d.failed_usable_fraction * d.failed_usable_fraction,
        a.body().mass_kg * a.body().gravity_mps2 * weight_scale};
  const double s_scale = a.speed_max_rpm()[cr[0]] * a.speed_max_rpm()[cr[0]];

  // Initial guess: level thrust m g, spin from the yaw torque against the yaw drag.
  Eigen::Vector4d x;
  {
    RotorVector sq;
    squares(c, s_scale, &sq);
    Wrench U = Wrench::Zero();
    for (int i = 0; i < 4; ++i) U += a.B().col(i) * (e[i] * sq[i]);
    const double s0 = c.weight_N / U[0];  // fraction of s_scale
    const double mz = U[3] * s0;
    const double kz = std::max(a.body().drag_rotational_Nms2[2], 1e-9);
    const double r0 = (mz >= 0 ? 1.0 : -1.0) * std::sqrt(std::abs(mz) / kz);
    x << 0.0, 0.0, r0, s0;
  }
  Eigen::Vector4d F = equations(c, x, s_scale);
  int it = 0;
  for (; it < 60 && F.cwiseAbs().maxCoeff() > 1e-12; ++it) {
    Eigen::Matrix4d J;
    for (int j = 0; j < 4; ++j) {
      const double h = j < 3 ? 1e-6 : 1e-8;
      Eigen::Vector4d xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      J.col(j) = (equations(c, xp, s_scale) - equations(c, xm, s_scale)) / (2.0 * h);
    }
    const Eigen::Vector4d dx = J.fullPivLu().solve(-F);
    if (!dx.allFinite()) break;
    double step = 1.0;
    const double f0 = F.norm();
    for (int ls = 0; ls < 20; ++ls) {
      const Eigen::Vector4d xn = x + step * dx;
      const Eigen::Vector4d Fn = equations(c, xn, s_scale);
      if (Fn.norm() < f0 || ls == 19) {
        x = xn;
        F = Fn;
        break;
      }
      step *= 0.5;
    }
  }
  out.iterations = it;
  out.residual = F.cwiseAbs().maxCoeff();
  const Vec3 w(x[0], x[1], x[2]);
  RotorVector sq;
  squares(c, x[3] * s_scale, &sq);
  bool fits = x[3] > 0;
  for (int i = 0; i < 4; ++i) {
    out.rotor_rpm[i] = std::sqrt(std::max(sq[i], 0.0));
    fits = fits && out.rotor_rpm[i] <= a.speed_max_rpm()[i] * (1 + 1e-9);
  }
  Wrench U = Wrench::Zero();
  for (int i = 0; i < 4; ++i) U += a.B().col(i) * (e[i] * sq[i]);
  out.thrust_N = U[0];
  out.omega_B_radps = w;
  const double wn = w.norm();
  out.n_B = wn > 0 ? Vec3(w * ((w[2] >= 0 ? 1.0 : -1.0) / wn)) : Vec3::UnitZ();
  out.tilt_rad = std::acos(std::clamp(out.n_B.z(), -1.0, 1.0));
  out.failed = failed;
  out.opposite = o;
  out.cross[0] = cr[0];
  out.cross[1] = cr[1];
  out.ok = fits && out.residual < 1e-8 && x.allFinite() && out.n_B.z() > 0.3;
  return out;
}

}  // namespace rotorftc::control::ftc
