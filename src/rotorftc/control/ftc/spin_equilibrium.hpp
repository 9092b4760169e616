#pragma once
// The spinning ("relaxed") hover of a quadrotor that has lost (much of) one rotor: constant body
// rates omega parallel to the primary axis n_B, n_B vertical, every body moment balanced
// (Mueller and D'Andrea, ICRA 2014; Sun et al., ICRA 2020):
//
//   0 = B_M diag(e) w + [(Iyy - Izz) q r, (Izz - Ixx) p r, (Ixx - Iyy) p q]
//       + J_T Omega_r [q, -p, 0] - k omega|omega|              (moments, body)
//   0 = T |r| / |omega| - m g                                  (force along the spin axis)
//
// Omega_r = (2 pi / 60) sum s_i Omega_i. The rotor split is the design: the two cross rotors (c)
// carry the same square s, the rotor opposite the failed one (o) carries rho s, the failed rotor
// (f) gives what it can up to the same effective thrust, e_f w_f = min(rho s, e_f w_usable).
// Unknowns p, q, r, s; Newton's method with a central-difference Jacobian. Quad layouts only.
#include "rotorftc/control/ftc/params.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control::ftc {

struct SpinEquilibrium {
  bool ok = false;
  Vec3 omega_B_radps = Vec3::Zero();
  RotorVector rotor_rpm;
  double thrust_N = 0.0;
  double tilt_rad = 0.0;     // angle between z_B and the spin axis
  Vec3 n_B = Vec3::UnitZ();  // spin axis in the body frame, pointing down (n_z > 0)
  int failed = -1, opposite = -1, cross[2] = {-1, -1};
  double residual = 0.0;  // max |equation| at the solution
  int iterations = 0;
};

/// Rotor opposite rotor i (the one whose hub is most nearly at -position_i), -1 if none.
int opposite_rotor(const model::Airframe& a, int i);

/// Solves the equilibrium for rotor `failed` with effectiveness e (vertical force m g times
/// weight_scale: 1 / k_T when the collective thrust effectiveness k_T is learned, so that the
/// model's rotors give the thrust the true vehicle needs). Allocation-free; never throws (ok =
/// false when Newton fails or the layout is not a quad).
SpinEquilibrium solve_spin_equilibrium(const model::Airframe& a, const RotorVector& e, int failed,
                                       const SpinDesign& design, double weight_scale = 1.0);

}  // namespace rotorftc::control::ftc
