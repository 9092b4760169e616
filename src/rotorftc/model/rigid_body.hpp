#pragma once
// The rotational dynamics of the body, written once for the plant and every model-based part of
// the controllers (ndi's inversion, the fault monitor's residual, the spinning-hover equilibrium,
// ftc_indi's coupling assist). Euler's equations in body FRD with the rotors' angular momentum h
// (Airframe::rotor_momentum: sum s_i J_T Omega_i a_i, along each rotor's axis) and p|p| drag:
//
//   J omega_dot = M - omega x (J omega + h) - k omega|omega|
//
// moment_balance() is the right-hand side, evaluated per axis as ((e + M) - d) + g with
// e = -omega x (J omega) (the Euler terms (Iyy - Izz) q r, ...), d = k omega|omega| and
// g = -omega x h (the gyroscopic moment of the rotors): the plant's order since issue 5, so the
// numbers are the plant's to the last bit. J diagonal (principal axes).
#include <cmath>

#include "rotorftc/math/types.hpp"

namespace rotorftc::model {

/// The rigid-body terms of a vehicle: mass, gravity, principal inertia, rotational drag.
struct RigidBody {
  double mass_kg = 1.6;
  double gravity_mps2 = 9.81;
  Vec3 inertia_kgm2{0.0176, 0.0176, 0.0362};    // Ixx, Iyy, Izz
  Vec3 drag_rotational_Nms2{1e-3, 1e-3, 1e-3};  // k_phi, k_theta, k_psi (p|p| form)
};

/// J omega_dot (N m): M - omega x (J omega + h) - k omega|omega| for inertia J = diag(I),
/// drag k, rates w (rad/s), applied moment M (N m) and rotor angular momentum h (N m s).
inline Vec3 moment_balance(const Vec3& I, const Vec3& k, const Vec3& w, const Vec3& M,
                           const Vec3& h) {
  const Vec3 d = k.cwiseProduct(w.cwiseProduct(w.cwiseAbs()));
  return Vec3((((I[1] - I[2]) * w[1] * w[2] + M[0]) - d[0]) + (w[2] * h[1] - w[1] * h[2]),
              (((I[2] - I[0]) * w[0] * w[2] + M[1]) - d[1]) + (w[0] * h[2] - w[2] * h[0]),
              (((I[0] - I[1]) * w[0] * w[1] + M[2]) - d[2]) + (w[1] * h[0] - w[0] * h[1]));
}

/// d(moment_balance)/d(omega) (N m s): the coupling of the axes (off the diagonal) and the
/// damping of the drag (on it), for a controller that must know how one rate drives another.
inline Mat3 moment_balance_jacobian(const Vec3& I, const Vec3& k, const Vec3& w, const Vec3& h) {
  Mat3 D;
  D << -2.0 * k[0] * std::abs(w[0]), (I[1] - I[2]) * w[2] - h[2], (I[1] - I[2]) * w[1] + h[1],
      (I[2] - I[0]) * w[2] + h[2], -2.0 * k[1] * std::abs(w[1]), (I[2] - I[0]) * w[0] - h[0],
      (I[0] - I[1]) * w[1] - h[1], (I[0] - I[1]) * w[0] + h[0], -2.0 * k[2] * std::abs(w[2]);
  return D;
}

/// omega_dot (rad/s^2) = J^-1 moment_balance; inv_I = 1 / diag(J).
inline Vec3 angular_acceleration(const Vec3& I, const Vec3& inv_I, const Vec3& k, const Vec3& w,
                                 const Vec3& M, const Vec3& h) {
  return moment_balance(I, k, w, M, h).cwiseProduct(inv_I);
}

}  // namespace rotorftc::model
