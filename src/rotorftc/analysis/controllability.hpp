#pragma once
// Controllability of a multirotor at hover, from its rotor layout alone (no files, no time):
// the available control authority index (ACAI) of Du, Quan, Cai, "Controllability analysis for
// multirotor helicopter rotor degradation and failure" (JGCD 2015), with and without yaw, and the
// rank condition on the linearised hover.
//
// The attainable wrench set of rotors with inputs u_i in [0, u_max_i] and a map B (column i = the
// wrench [T, Mx, My, Mz] per unit of u_i) is the zonotope
//     Omega = { sum_i t_i g_i : t_i in [0, 1] },   g_i = u_max_i B_i  (rotor i at full effort).
// ACAI is the signed distance from the hover wrench G = [m g, 0, 0, 0] to the boundary of Omega:
// positive inside (the radius of the largest ball about G inside Omega), <= 0 when G is on the
// boundary or outside (the vehicle cannot hold hover with margin in every direction).
//
// Computed exactly by enumerating the facet normals of the zonotope, as Du et al. do: in k
// dimensions every k-1 generators spanning a (k-1)-dimensional subspace give a normal xi, and
//     d(xi) = h(xi) - |xi . (G - c)|,   h(xi) = 1/2 sum_i |xi . g_i|,   c = 1/2 sum_i g_i,
// is the distance from G to the pair of facets with normal +-xi; ACAI = min over the normals.
// For G inside Omega this is the Euclidean distance to the boundary. For G outside it is minus
// the largest violation of a facet plane (as Du et al. compute it): its sign is exact, its size a
// lower bound of the Euclidean distance. The wrench rows mix N and N m, as in Du et al.: the value
// depends on that choice of units, its sign does not.
#include <span>

#include "rotorftc/math/types.hpp"

namespace rotorftc::analysis {

/// One rotor, as the integrator maps it from the vehicle model.
struct RotorGeometry {
  Vec3 position_m{Vec3::Zero()};          // hub position, body FRD (x forward, y right, z down)
  int spin = 1;                           // +1 ccw seen from above, -1 cw
  double thrust_coeff_N_per_rpm2 = 0.0;   // b_i > 0
  double torque_coeff_Nm_per_rpm2 = 0.0;  // d_i >= 0
  double speed_max_rpm = 0.0;             // Omega_max_i > 0
  Vec3 axis{0.0, 0.0, -1.0};              // unit thrust direction, body FRD (up: -z)
};

/// B per unit of rotor thrust and the thrust limits of a layout.
struct ThrustMap {
  // 4 x n, column i = [1, -y_i, x_i, s_i d_i / b_i] for an axial rotor; in general
  // [-a_z, r_i x a_i - s_i (d_i / b_i) a_i] (model::Airframe's column over b_i).
  EffectivenessMatrix per_thrust;
  RotorVector thrust_max_N;  // T_max_i = b_i Omega_max_i^2
};

/// Builds B (per unit of thrust) and T_max from the geometry; throws std::invalid_argument naming
/// the rotor, the field and the expected range (1..kMaxRotors rotors, spin +-1, b > 0, d >= 0,
/// Omega_max > 0, finite positions).
ThrustMap thrust_map(std::span<const RotorGeometry> rotors);

/// Tolerances, all relative (dimensionless).
struct Tolerances {
  /// A generator shorter than this times the longest one is dropped (a rotor at zero
  /// effectiveness is exactly a removed rotor).
  double zero_generator = 1e-12;
  /// A set of k-1 generators whose unit vectors span a parallelotope of (k-1)-volume at most this
  /// (1 for orthogonal vectors, 0 for parallel ones) gives no facet normal. Skipping such nearly
  /// dependent sets changes ACAI by about this times the sum of the generator lengths; parallel
  /// and repeated generators (coaxial or duplicated rotors) are handled exactly.
  double facet_volume = 1e-9;
  /// |ACAI| at most this times (|G| + sum |g_i|) is reported as exactly 0 (rounding of a hover
  /// wrench that lies on the boundary, e.g. a hexarotor PNPNPN after one rotor loss).
  double zero_acai = 1e-9;
  /// Singular values at most this times the largest one count as zero in the rank tests (on the
  /// column-normalised generators and on the row- and column-equilibrated controllability matrix).
  double rank = 1e-9;
};

/// Signed distance (see the top of the file) from G to the boundary of Omega in the 4-dimensional
/// wrench space [T, Mx, My, Mz]. B is 4 x n per unit of u, u in [0, u_max] (u_max_i >= 0: thrust
/// in N with a ThrustMap, Omega^2 in rpm^2 with the model's effectiveness matrix, the same ACAI).
/// When the generators span fewer than 3 dimensions (no facet), minus the distance from G to
/// their span is returned (0 when G lies in it). Throws std::invalid_argument on bad sizes or
/// non-finite or negative limits.
double acai(const EffectivenessMatrix& B, const RotorVector& u_max, const Wrench& G,
            const Tolerances& tol = {});

/// The same in the 3-dimensional space [T, Mx, My] (rows 0..2 of B, G's first three entries): the
/// vehicle gives up yaw (as in a spinning, relaxed hover) and keeps thrust, roll and pitch.
double acai_without_yaw(const EffectivenessMatrix& B, const RotorVector& u_max, const Wrench& G,
                        const Tolerances& tol = {});

/// Mass properties for the hover wrench and the linearised hover.
struct HoverAirframe {
  double mass_kg = 0.0;             // > 0
  Vec3 inertia_kgm2{Vec3::Zero()};  // Ixx, Iyy, Izz > 0
  double gravity_mps2 = 9.81;       // > 0
};

struct ControllabilityReport {
  double acai_with_yaw = 0.0;     // 4D, [T, Mx, My, Mz] (N and N m)
  double acai_without_yaw = 0.0;  // 3D, [T, Mx, My]
  /// Du et al.'s condition for the hover: rank of the controllability matrix full and
  /// ACAI > 0 (necessary and sufficient for the linearised hover with bounded rotor thrusts).
  bool controllable_with_yaw = false;     // states h, phi, theta, psi and their rates (8)
  bool controllable_without_yaw = false;  // states h, phi, theta and their rates (6)
  int rank_with_yaw = 0;                  // rank of the 4 x n generator matrix
  int rank_without_yaw = 0;               // rank of its first 3 rows
  int kalman_rank_with_yaw = 0;           // rank of [B, AB, ..., A^7 B] of the hover model, of 8
  int kalman_rank_without_yaw = 0;        // the same without yaw, of 6
  int facets_with_yaw = 0;                // facet normals evaluated (k-1 subsets of full rank)
  int facets_without_yaw = 0;
  Wrench hover_wrench{Wrench::Zero()};  // G = [m g, 0, 0, 0]
};

/// Both indices and both rank conditions. The linearised hover (as in Du et al.) is
///   x = [h, phi, theta, psi, h', p, q, r],  x' = A x + B_c (u - u_hover),
///   A = [[0, I], [0, 0]],  B_c = [[0], [J^-1 B]],  J = diag(m, Ixx, Iyy, Izz),
/// with the columns of rotors at zero effectiveness (u_max_i = 0) removed; without yaw the psi and
/// r rows and the Mz row are dropped. u_max already includes the rotors' effectiveness.
ControllabilityReport analyse(const EffectivenessMatrix& B, const RotorVector& u_max,
                              const HoverAirframe& airframe, const Tolerances& tol = {});

/// The same from the geometry, rotor i limited to [0, e_i T_max_i] with e_i in [0, 1] its
/// effectiveness (1 healthy, 0 lost).
ControllabilityReport analyse(std::span<const RotorGeometry> rotors,
                              const RotorVector& effectiveness, const HoverAirframe& airframe,
                              const Tolerances& tol = {});

/// Rank of the Kalman controllability matrix [Bc, A Bc, ..., A^(n-1) Bc] of x' = A x + Bc u
/// (A n x n, Bc n x m), singular values at most rel_tol times the largest counting as zero.
int kalman_rank(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Bc, double rel_tol = 1e-9);

}  // namespace rotorftc::analysis
