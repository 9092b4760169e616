// The available control authority index (ACAI) and the hover rank condition against closed forms
// derived here by hand, the published statements of Du, Quan, Cai (JGCD 2015; and Du, Quan, Cai,
// "Controllability analysis and degraded control for a class of hexacopters subject to rotor
// failures", 2014), and invariances of the attainable set.
//
// Conventions (docs/vehicles.md): wrench [T, Mx, My, Mz], body FRD, thrust T_i >= 0 along -z_B;
// rotor i at (x_i, y_i) gives Mx = -y_i T_i, My = x_i T_i, Mz = s_i (d/b) T_i with s = +1 ccw.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "rotorftc/analysis/controllability.hpp"

namespace rotorftc::analysis {
namespace {

// ---- The S500 (vehicles/s500.yaml): b = 7.89 / 6250^2 N/rpm^2, d/b = k = 0.0207 m, l = 0.243 m,
// T_max = 7.89 N per rotor, m g = 1.6 * 9.81 = 15.696 N.
constexpr double kB = 7.89 / (6250.0 * 6250.0);
constexpr double kK = 0.0207;
constexpr double kL = 0.243;
constexpr double kTmax = 7.89;
constexpr double kSpeedMax = 6250.0;
constexpr double kMass = 1.6;
constexpr double kG = 9.81;
constexpr double kMg = kMass * kG;

HoverAirframe s500_airframe(double mass = kMass) {
  return {mass, Vec3(0.0176, 0.0176, 0.0362), kG};
}

RotorGeometry rotor(double x, double y, int spin, double b = kB, double k = kK,
                    double speed = kSpeedMax) {
  return {Vec3(x, y, 0.0), spin, b, k * b, speed};
}

// "+" S500: rotor 1 right, 2 left (ccw), 3 front, 4 rear (cw).
std::vector<RotorGeometry> plus_quad() {
  return {rotor(0, kL, 1), rotor(0, -kL, 1), rotor(kL, 0, -1), rotor(-kL, 0, -1)};
}

// X with PX4's numbering: 1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right cw.
std::vector<RotorGeometry> x_quad() {
  const double a = kL / std::sqrt(2.0);
  return {rotor(a, a, 1), rotor(-a, -a, 1), rotor(a, -a, -1), rotor(-a, a, -1)};
}

RotorVector ones(int n) { return RotorVector::Ones(n); }
RotorVector lost(int n, int rotor_1based) {
  RotorVector e = RotorVector::Ones(n);
  e(rotor_1based - 1) = 0.0;
  return e;
}

// ---- The hexarotor of vehicles/hexa_x.yaml and hexa_ppnnpn.yaml: arm radius R = 0.275 m,
// rotor i (1..6) at azimuth 30 + 60 (i - 1) degrees from the nose towards the right wing
// (clockwise seen from above), b = 1.25e-7 N/rpm^2, d/b = 0.017 m, Omega_max = 8000 rpm, so
// T_max = 8 N; m = 2.0 kg, m g = 19.62 N.
constexpr double kHexR = 0.275;
constexpr double kHexB = 1.25e-7;
constexpr double kHexK = 0.017;
constexpr double kHexSpeed = 8000.0;
constexpr double kHexTmax = 8.0;
constexpr double kHexMass = 2.0;
constexpr double kHexMg = kHexMass * kG;
constexpr double kDeg = kPi / 180.0;

HoverAirframe hexa_airframe() { return {kHexMass, Vec3(0.0279, 0.0279, 0.0548), kG}; }

std::vector<RotorGeometry> hexa(const std::vector<int>& spins, double speed = kHexSpeed,
                                double first_deg = 30.0) {
  std::vector<RotorGeometry> r;
  for (int i = 0; i < 6; ++i) {
    const double a = (first_deg + 60.0 * i) * kDeg;
    r.push_back(rotor(kHexR * std::cos(a), kHexR * std::sin(a), spins[static_cast<std::size_t>(i)],
                      kHexB, kHexK, speed));
  }
  return r;
}
const std::vector<int> kPNPNPN{1, -1, 1, -1, 1, -1};
const std::vector<int> kPPNNPN{1, 1, -1, -1, 1, -1};

// Tolerance for "exactly zero": the library snaps |ACAI| <= 1e-9 (|G| + sum |g_i|) to 0.
constexpr double kTight = 1e-12;

// ============================================================================ thrust map
TEST(ThrustMap, ColumnsAreTheWrenchOfOneNewtonOfThrustFromRToF) {
  // Independent of the code: M = r x F for F = (0, 0, -T) at the hub, T = 1 N.
  const std::vector<RotorGeometry> r{rotor(0.1, -0.2, 1), rotor(-0.3, 0.05, -1)};
  const ThrustMap map = thrust_map(r);
  ASSERT_EQ(map.per_thrust.cols(), 2);
  for (int i = 0; i < 2; ++i) {
    const Vec3 m = r[static_cast<std::size_t>(i)].position_m.cross(Vec3(0, 0, -1.0));
    EXPECT_DOUBLE_EQ(map.per_thrust(0, i), 1.0);
    EXPECT_NEAR(map.per_thrust(1, i), m.x(), 1e-15);
    EXPECT_NEAR(map.per_thrust(2, i), m.y(), 1e-15);
    EXPECT_NEAR(map.per_thrust(3, i), r[static_cast<std::size_t>(i)].spin * kK, 1e-15);
    EXPECT_NEAR(map.thrust_max_N(i), kTmax, 1e-12);  // b Omega_max^2 = 7.89 N by construction
  }
}

TEST(ThrustMap, BadInputNamesTheRotorTheFieldAndTheValue) {
  std::vector<RotorGeometry> r = plus_quad();
  r[1].spin = 0;
  try {
    (void)thrust_map(r);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rotors[2].spin = 0: expected +1 (ccw) or -1 (cw)"),
              std::string::npos)
        << e.what();
  }
  r = plus_quad();
  r[3].speed_max_rpm = -1.0;
  EXPECT_THROW((void)thrust_map(r), std::invalid_argument);
  EXPECT_THROW((void)thrust_map(std::vector<RotorGeometry>{}), std::invalid_argument);
  EXPECT_THROW((void)thrust_map(std::vector<RotorGeometry>(9, rotor(0.1, 0, 1))),
               std::invalid_argument);
  EXPECT_THROW((void)analyse(plus_quad(), RotorVector::Constant(4, 1.5), s500_airframe()),
               std::invalid_argument);
  EXPECT_THROW((void)analyse(plus_quad(), ones(3), s500_airframe()), std::invalid_argument);
  EXPECT_THROW((void)analyse(plus_quad(), ones(4), HoverAirframe{}), std::invalid_argument);
}

// ============================================================================ healthy quads
// With n = 4 rotors B is square and invertible, Omega = B [0, T_max]^4 is a parallelotope whose
// facets are {T_i = 0} and {T_i = T_max}. The normal of facet i is row i of B^-1 (it annihilates
// the other three columns), so the distances from G are (B^-1 G)_i / |row_i| and
// (T_max - (B^-1 G)_i) / |row_i|.
// "+": T = sum T_i, Mx = l (T2 - T1), My = l (T3 - T4), Mz = k (T1 + T2 - T3 - T4), hence
// T1 = T/4 - Mx/(2l) + Mz/(4k) and row_1 = [1/4, -1/(2l), 0, 1/(4k)]; every row has
// |row|^2 = (1 + 4/l^2 + 1/k^2) / 16. At hover B^-1 G = m g / 4 = 3.924 N per rotor, nearer to 0
// than to T_max = 7.89 N (m g / 4 < T_max / 2), so
//     ACAI = (m g / 4) / |row| = m g / sqrt(1 + 4/l^2 + 1/k^2) = 15.696 / 49.0155 = 0.32023.
// X (PX4): B = D H with D = diag(1, a, a, k), a = l/sqrt2, and H the orthogonal sign matrix with
// rows (1,1,1,1), (-1,1,1,-1), (1,-1,1,-1), (1,1,-1,-1); H H^T = 4 I, so B^-1 = H^T D^-1 / 4 and
// |row|^2 = (1 + 2/a^2 + 1/k^2) / 16 = (1 + 4/l^2 + 1/k^2) / 16: the same ACAI.
double quad_closed_form() { return kMg / std::sqrt(1.0 + 4.0 / (kL * kL) + 1.0 / (kK * kK)); }

TEST(Acai, HealthyPlusS500MatchesTheClosedForm) {
  EXPECT_NEAR(quad_closed_form(), 0.32023, 5e-6);  // the arithmetic above
  const ControllabilityReport r = analyse(plus_quad(), ones(4), s500_airframe());
  EXPECT_NEAR(r.acai_with_yaw, quad_closed_form(), kTight);
  EXPECT_TRUE(r.controllable_with_yaw);
  EXPECT_EQ(r.rank_with_yaw, 4);
  EXPECT_EQ(r.kalman_rank_with_yaw, 8);
  EXPECT_EQ(r.facets_with_yaw, 4);  // C(4,3) normals, the four facet pairs
  EXPECT_DOUBLE_EQ(r.hover_wrench(0), kMg);
}

TEST(Acai, HealthyXQuadHasTheSameClosedForm) {
  const ControllabilityReport r = analyse(x_quad(), ones(4), s500_airframe());
  EXPECT_NEAR(r.acai_with_yaw, quad_closed_form(), kTight);
  EXPECT_TRUE(r.controllable_with_yaw);
}

// Without yaw, [T, Mx, My], four columns in 3D; facet normals from every pair of columns.
// "+": c1 = [1,-l,0], c2 = [1,l,0], c3 = [1,0,l], c4 = [1,0,-l]; centre c = (2 T_max, 0, 0).
//  pair (1,2): normal e_My; h = (l + l) T_max / 2 = l T_max; e_My . (G - c) = 0 -> l T_max.
//  pair (3,4): normal e_Mx -> l T_max likewise.
//  pair (1,3): normal (-l, -1, 1)/s, s = sqrt(l^2 + 2); c2, c4 project to -2l/s, so
//   h = 2 l T_max / s, |xi . (G - c)| = l |m g - 2 T_max| / s and d = l m g / s = 2.658 (as
//   2 T_max > m g); pairs (1,4), (2,3), (2,4) the same by symmetry.
//  ACAI = min(l T_max, l m g / s) = l T_max = 1.91727 N m, the paper's Mx bound.
// X: pairs (1,2), (3,4) give normals (0, 1, +-1)/sqrt2 and d = sqrt2 a T_max = l T_max; the
// others give a m g / sqrt(a^2 + 1) = 2.658: ACAI = l T_max again.
TEST(Acai, HealthyQuadsWithoutYawKeepTheRollBound) {
  for (const auto& layout : {plus_quad(), x_quad()}) {
    const ControllabilityReport r = analyse(layout, ones(4), s500_airframe());
    EXPECT_NEAR(r.acai_without_yaw, kL * kTmax, 1e-12);
    EXPECT_NEAR(kL * kTmax, 1.91727, 1e-9);
    EXPECT_TRUE(r.controllable_without_yaw);
    EXPECT_EQ(r.kalman_rank_without_yaw, 6);
    EXPECT_EQ(r.facets_without_yaw, 6);
  }
}

// The paper's fault (rotor 1 of the "+" keeps e_1 of its thrust). B is still invertible and the
// hover solution still T_i = m g / 4, but facet {T_1 = e_1 T_max} moves to distance
// (e_1 T_max - m g/4) / |row_1|, which is the nearest for e_1 T_max - m g/4 < m g/4:
//     ACAI(e_1) = 4 min(m g/4, e_1 T_max - m g/4) / sqrt(1 + 4/l^2 + 1/k^2),
// zero at e_1 = m g / (4 T_max) = 0.49734, i.e. at 50.27% loss (docs/model.md: "above about
// 50.3% loss the faulty rotor cannot hold hover").
TEST(Acai, PartialLossOfRotor1OfThePlusQuadFollowsTheUpperFacet) {
  const double root = std::sqrt(1.0 + 4.0 / (kL * kL) + 1.0 / (kK * kK));
  for (double loss : {0.0, 0.2, 0.4, 0.5, 0.5027, 0.6}) {
    RotorVector e = ones(4);
    e(0) = 1.0 - loss;
    const double expected = 4.0 * std::min(kMg / 4.0, e(0) * kTmax - kMg / 4.0) / root;
    const ControllabilityReport r = analyse(plus_quad(), e, s500_airframe());
    EXPECT_NEAR(r.acai_with_yaw, expected, 1e-12) << "loss " << loss;
    EXPECT_EQ(r.controllable_with_yaw, expected > 0.0) << "loss " << loss;
  }
  EXPECT_NEAR(1.0 - kMg / (4.0 * kTmax), 0.5027, 1e-4);
}

// ============================================================================ quad, one rotor lost
// With yaw: three generators span the hyperplane {T_i = 0} (row_i(B^-1) w = 0 for the lost i),
// so Omega has no interior (rank 3, controllability matrix rank 2 x 3 = 6 < 8). G has
// T_i-coordinate m g / 4 off that hyperplane: Du's facet formula gives
//     -(m g / 4) / |row_i| = -m g / sqrt(1 + 4/l^2 + 1/k^2) = -0.32023 (minus the healthy value).
// Without yaw: three columns in 3D, B3 invertible, and hover has the unique solution
// T = B3^-1 [m g, 0, 0]. For the "+" after losing rotor 1: Mx = l T2 = 0 forces T2 = 0 (the
// opposite rotor), My = 0 gives T3 = T4 = m g / 2 = 7.848 N <= T_max. G lies on the facet
// {T2 = 0}: ACAI = 0, not controllable even without yaw, however large T_max. (This is why the
// static index does not see the relaxed hover of Mueller & D'Andrea: there the spinning body's
// tilted thrust axis, not a zero moment, balances the vehicle; at rest the rotor opposite the
// lost one must be switched off, as in their two-opposite-rotor solution.) A heavier vehicle with
// m g / 2 > T_max puts G outside: ACAI < 0.
TEST(Acai, QuadLosingOneRotorIsNotControllableWithOrWithoutYaw) {
  for (const auto& layout : {plus_quad(), x_quad()}) {
    for (int i = 1; i <= 4; ++i) {
      const ControllabilityReport r = analyse(layout, lost(4, i), s500_airframe());
      EXPECT_NEAR(r.acai_with_yaw, -quad_closed_form(), 1e-12) << "rotor " << i;
      EXPECT_EQ(r.rank_with_yaw, 3);
      EXPECT_EQ(r.kalman_rank_with_yaw, 6);
      EXPECT_FALSE(r.controllable_with_yaw);
      EXPECT_EQ(r.acai_without_yaw, 0.0) << "rotor " << i;  // on the boundary, snapped to 0
      EXPECT_EQ(r.kalman_rank_without_yaw, 6);              // the rank is full: only ACAI fails
      EXPECT_FALSE(r.controllable_without_yaw);
      const ControllabilityReport heavy = analyse(layout, lost(4, i), s500_airframe(1.7));
      EXPECT_LT(heavy.acai_without_yaw, -1e-3);  // m g / 2 = 8.34 N > 7.89 N
    }
  }
}

// ============================================================================ hexarotors
// Unit vectors u_i of the arms satisfy u_{i+3} = -u_i and u_3 = u_2 - u_1 (60 degrees apart), so
// the moment balance sum T_i u_i = 0 reads (T1 - T4) u1 + (T2 - T5) u2 + (T3 - T6)(u2 - u1) = 0:
//     (a) T1 - T3 - T4 + T6 = 0,   (b) T2 + T3 - T5 - T6 = 0;
// yaw: sum over ccw of T_i = sum over cw of T_i; thrust: sum T_i = m g.
//
// PNPNPN (ccw 1, 3, 5), rotor 1 lost: (a) T6 = T3 + T4, (b) T5 = T2 - T4; yaw T3 + T5 = T2 + T4
// + T6 gives T3 + T2 - T4 = T2 + T4 + T3 + T4, so T4 = 0: the opposite rotor must be off and G is
// on the facet {T4 = 0} (hover itself exists: T2 = T3 = T5 = T6 = m g / 4 = 4.905 N < 8 N). By
// the six-fold symmetry every single loss is the same: ACAI = 0 exactly, not controllable (Du
// et al.), although 5 rotors still give B rank 4 and a full-rank controllability matrix (Du,
// Quan, Cai 2014: "uncontrollable ... even though ... its controllability matrix is row full
// rank").
TEST(Hexa, PnpnpnIsNotControllableAfterAnySingleLossButItsRankIsFull) {
  const auto layout = hexa(kPNPNPN);
  const ControllabilityReport healthy = analyse(layout, ones(6), hexa_airframe());
  EXPECT_GT(healthy.acai_with_yaw, 0.1);
  EXPECT_TRUE(healthy.controllable_with_yaw);
  for (int i = 1; i <= 6; ++i) {
    const ControllabilityReport r = analyse(layout, lost(6, i), hexa_airframe());
    EXPECT_EQ(r.acai_with_yaw, 0.0) << "rotor " << i;
    EXPECT_EQ(r.rank_with_yaw, 4);
    EXPECT_EQ(r.kalman_rank_with_yaw, 8);
    EXPECT_FALSE(r.controllable_with_yaw) << "rotor " << i;
    EXPECT_GT(r.acai_without_yaw, 0.1) << "rotor " << i;
    EXPECT_TRUE(r.controllable_without_yaw) << "rotor " << i;
  }
}

// Without yaw, PNPNPN minus rotor 1: (a), (b) and thrust give 2 T2 + 2 T3 + T4 = m g with
// T6 = T3 + T4 <= M, T2 <= M, T3 <= M - T4 for M = max T_i, so m g <= 4 M - T4 <= 4 M: hover
// needs T_max >= m g / 4, with equality only at T4 = 0 (on the boundary). So the degraded
// (yaw-free) hexarotor is controllable iff T_max > m g / 4 (Du, Quan, Cai 2014: "controllable if
// and only if the maximum lift of each rotor is greater than a certain value").
TEST(Hexa, PnpnpnWithoutYawNeedsMoreThanAQuarterOfTheWeightPerRotor) {
  const double threshold_speed = std::sqrt(kHexMg / 4.0 / kHexB);  // b Omega^2 = m g / 4
  for (double f : {0.98, 1.02}) {
    const double speed = threshold_speed * std::sqrt(f);  // T_max = f m g / 4
    const ControllabilityReport r = analyse(hexa(kPNPNPN, speed), lost(6, 1), hexa_airframe());
    if (f < 1.0) {
      EXPECT_LT(r.acai_without_yaw, 0.0);
    } else {
      EXPECT_GT(r.acai_without_yaw, 0.0);
    }
    EXPECT_EQ(r.controllable_without_yaw, f > 1.0);
  }
}

// PPNNPN (ccw 1, 2, 5; cw 3, 4, 6), hand solutions of (a), (b), yaw and thrust:
//  rotor 6 lost: (a) T1 = T3 + T4, (b) T5 = T2 + T3; yaw T1 + T2 + T5 = T3 + T4 gives
//   T2 + T5 = 0, so T2 = T5 = T3 = 0 and T1 = T4 = m g / 2 = 9.81 N > T_max = 8 N: hover is
//   impossible (ACAI < 0); with any T_max >= m g / 2 G is a vertex-like boundary point (three
//   rotors at zero): ACAI = 0. Never controllable.
//  rotor 5 lost: (b) T6 = T2 + T3, (a) T3 + T4 = T1 + T6; yaw T1 + T2 = T3 + T4 + T6 gives
//   T2 = 2 T6 and T3 = T6 - T2 = -T6, so T6 = T2 = T3 = 0, T1 = T4 = m g / 2: the mirror image.
//  rotor 1 lost: T6 = T3 + T4, T5 = T2 - T4, yaw T2 + T5 = T3 + T4 + T6 gives
//   T2 = T3 + 1.5 T4, T5 = T3 + 0.5 T4, thrust 4 (T3 + T4) = m g. With T3 = T4 = m g / 8:
//   T = (0, 6.131, 2.4525, 2.4525, 3.679, 4.905) N, all strictly inside (0, 8): G is interior
//   (B of the five rotors has rank 4): ACAI > 0.
//  rotor 2 lost: T5 = T3 - T6, yaw T1 + T5 = T3 + T4 + T6 gives T1 = T4 + 2 T6, then (a)
//   T3 = 3 T6, T5 = 2 T6, thrust 2 T4 + 8 T6 = m g. With T6 = 1.5: T = (6.81, 0, 4.5, 3.81, 3,
//   1.5) N, interior: ACAI > 0.
//  rotors 3, 4: the map i -> 5 - i (mod 6) (1 <-> 4, 2 <-> 3, 5 <-> 6) is the reflection about
//   the axis at azimuth 120 degrees (between rotors 2 and 3, and 5 and 6), and it sends the
//   spins P P N N P N to N N P P N P, the swapped sequence. A reflection flips the sign of one
//   moment component in the rotated axes and a spin swap the sign of Mz: both are isometries of
//   the wrench space that fix G, so loss of 4 equals loss of 1, loss of 3 equals loss of 2 and
//   loss of 5 equals loss of 6 (checked below, the symmetry itself too).
// Literature: Du et al. (2015) are reported to find the PPNNPN hexarotor (consecutive numbering,
// spins indexed by the string) controllable after the failure of any of rotors 1-4 and not after
// the failure of rotor 5 or 6; the hand solutions above and the test below agree.
TEST(Hexa, PpnnpnHandHoverSolutionsBalanceTheWrench) {
  const ThrustMap map = thrust_map(hexa(kPPNNPN));
  const double q = kHexMg / 8.0;
  RotorVector t1(6), t2(6), t6(6);
  t1 << 0.0, q + 1.5 * q, q, q, q + 0.5 * q, q + q;  // rotor 1 lost
  const double t = 1.5, t4 = (kHexMg - 8.0 * t) / 2.0;
  t2 << t4 + 2.0 * t, 0.0, 3.0 * t, t4, 2.0 * t, t;      // rotor 2 lost
  t6 << kHexMg / 2.0, 0.0, 0.0, kHexMg / 2.0, 0.0, 0.0;  // rotor 6 lost
  const Wrench G(kHexMg, 0, 0, 0);
  for (const RotorVector* T : {&t1, &t2, &t6}) EXPECT_LT((map.per_thrust * *T - G).norm(), 1e-12);
  for (int i : {1, 2, 3, 4, 5}) {  // t1 and t2 strictly inside (0, T_max) apart from the lost rotor
    EXPECT_GT(t1(i), 0.0);
    EXPECT_LT(t1(i), kHexTmax);
  }
  for (int i : {0, 2, 3, 4, 5}) {
    EXPECT_GT(t2(i), 0.0);
    EXPECT_LT(t2(i), kHexTmax);
  }
  EXPECT_GT(kHexMg / 2.0, kHexTmax);  // rotor 6 lost: the only hover needs 9.81 N from two rotors
}

TEST(Hexa, PpnnpnStaysControllableAfterLosingRotor1To4ButNot5Or6) {
  const auto layout = hexa(kPPNNPN);
  const ControllabilityReport healthy = analyse(layout, ones(6), hexa_airframe());
  EXPECT_TRUE(healthy.controllable_with_yaw);
  std::vector<double> a(7, 0.0);
  for (int i = 1; i <= 6; ++i) {
    const ControllabilityReport r = analyse(layout, lost(6, i), hexa_airframe());
    a[static_cast<std::size_t>(i)] = r.acai_with_yaw;
    const bool expected = i <= 4;
    EXPECT_EQ(r.controllable_with_yaw, expected) << "rotor " << i << " acai " << r.acai_with_yaw;
    if (expected) {
      EXPECT_GT(r.acai_with_yaw, 0.05) << "rotor " << i;
      EXPECT_LT(r.acai_with_yaw, healthy.acai_with_yaw) << "rotor " << i;  // a loss never helps
    } else {
      EXPECT_LT(r.acai_with_yaw, -0.01) << "rotor " << i;
    }
    EXPECT_TRUE(r.controllable_without_yaw) << "rotor " << i;
  }
  EXPECT_NEAR(a[1], a[4], 1e-12);  // the symmetry i -> 5 - i (mod 6) with the spins swapped
  EXPECT_NEAR(a[2], a[3], 1e-12);
  EXPECT_NEAR(a[5], a[6], 1e-12);
  // No thrust margin rescues rotors 5 and 6: with T_max = 10 x 8 N the only hover has three
  // rotors at zero thrust, on the boundary of Omega.
  const auto strong = hexa(kPPNNPN, kHexSpeed * std::sqrt(10.0));
  for (int i : {5, 6})
    EXPECT_EQ(analyse(strong, lost(6, i), hexa_airframe()).acai_with_yaw, 0.0) << i;
}

TEST(Hexa, TheSymmetryUsedAboveMapsPpnnpnOntoItsSpinSwap) {
  // i -> 5 - i (mod 6), 1-based: 1 -> 4, 2 -> 3, 3 -> 2, 4 -> 1, 5 -> 6, 6 -> 5.
  for (int i = 1; i <= 6; ++i) {
    const int j = (5 - i + 6) % 6 == 0 ? 6 : (5 - i + 6) % 6;
    EXPECT_EQ(kPPNNPN[static_cast<std::size_t>(j - 1)], -kPPNNPN[static_cast<std::size_t>(i - 1)])
        << i;
  }
}

// Distances of the facets that bind, derived by hand (the library must find these and no nearer
// facet; the facet enumeration would return a smaller value if it produced a spurious normal and
// a larger one if it missed this facet).
//  PNPNPN healthy, with yaw: the three ccw columns [1, -y_i, x_i, k] (arms 120 degrees apart) are
//   all orthogonal to xi = (k, 0, 0, -1) / sqrt(1 + k^2); each cw column gives xi . g = 2 k T_max
//   / sqrt(1 + k^2), so h = 3 k T_max / sqrt(1 + k^2); the centre is (3 T_max, 0, 0, 0), hence
//   d = (3 k T_max - k (3 T_max - m g)) / sqrt(1 + k^2) = k m g / sqrt(1 + k^2) = 0.333492.
//  Healthy, without yaw (either spin pattern): two rotors 120 degrees apart, e.g. 1 and 3
//   ([1, -R/2, +-R sqrt3/2]), have the normal xi = (R/2, 1, 0) / N, N = sqrt(1 + R^2/4); the
//   other rotors project (R/2 - y_j)/N = -R/2, R, 3R/2, R (rotors 2, 4, 5, 6), so
//   h = T_max (4R) / (2N) = 2 R T_max / N and xi . (G - c) = (R/2)(m g - 3 T_max) / N:
//   d = R (T_max + m g) / (2N) = 3.76235.
//  Rotor 1 lost, without yaw: the pair 3, 5 (120 degrees apart) whose third triangle rotor is
//   the lost one; the others project R, R, R/2 (/N), h = 5 R T_max / (4N), the centre loses
//   rotor 1's half generator, xi . (G - c) = (R/2)(m g - 1.5 T_max) / N, so
//   d = R (2 T_max - m g / 2) / N = 1.68638.
TEST(Hexa, BindingFacetsHaveTheHandDerivedDistances) {
  const double N = std::sqrt(1.0 + kHexR * kHexR / 4.0);
  const ControllabilityReport h = analyse(hexa(kPNPNPN), ones(6), hexa_airframe());
  EXPECT_NEAR(h.acai_with_yaw, kHexK * kHexMg / std::sqrt(1.0 + kHexK * kHexK), 1e-12);
  EXPECT_NEAR(h.acai_without_yaw, kHexR * (kHexTmax + kHexMg) / (2.0 * N), 1e-12);
  EXPECT_NEAR(analyse(hexa(kPPNNPN), ones(6), hexa_airframe()).acai_without_yaw,
              kHexR * (kHexTmax + kHexMg) / (2.0 * N), 1e-12);
  for (const auto& spins : {kPNPNPN, kPPNNPN})
    for (int i = 1; i <= 6; ++i)
      EXPECT_NEAR(analyse(hexa(spins), lost(6, i), hexa_airframe()).acai_without_yaw,
                  kHexR * (2.0 * kHexTmax - kHexMg / 2.0) / N, 1e-12)
          << i;
}

// docs/vehicles.md gives the minimum-norm hover thrusts after a loss of PPNNPN (what an allocator
// with the pseudo-inverse converges to while holding yaw), from the hand families above:
//  rotor 1 lost: T(T4) = (0, m g/4 + T4/2, m g/4 - T4, T4, m g/4 - T4/2, m g/4); d|T|^2/dT4 = 0
//   at T4 = m g / 10: T = (0, 6, 3, 2, 4, 5) m g / 20;
//  rotor 2 lost: T(T6) = (m g/2 - 2 T6, 0, 3 T6, m g/2 - 4 T6, 2 T6, T6), minimum at
//   T6 = 3 m g / 34: T = (11, 0, 9, 5, 6, 3) m g / 34;
//  rotors 4 and 3 lost: the mirror images (rotor j takes the thrust of rotor 5 - j mod 6):
//   (2, 3, 6, 0, 5, 4) m g / 20 and (5, 9, 0, 11, 3, 6) m g / 34.
TEST(Hexa, PpnnpnMinimumNormHoverAfterALossIsThePseudoInverseSolution) {
  const ThrustMap map = thrust_map(hexa(kPPNNPN));
  const Wrench G(kHexMg, 0, 0, 0);
  struct Case {
    int lost;
    std::vector<double> hand;
  };
  const std::vector<Case> cases{{1, {0, 6, 3, 2, 4, 5}},
                                {2, {11, 0, 9, 5, 6, 3}},
                                {4, {2, 3, 6, 0, 5, 4}},
                                {3, {5, 9, 0, 11, 3, 6}}};
  const std::vector<double> scale{kHexMg / 20.0, kHexMg / 34.0, kHexMg / 20.0, kHexMg / 34.0};
  for (std::size_t c = 0; c < cases.size(); ++c) {
    Eigen::MatrixXd B5(4, 5);
    for (int i = 0, k = 0; i < 6; ++i)
      if (i != cases[c].lost - 1) B5.col(k++) = map.per_thrust.col(i);
    const Eigen::VectorXd t5 = B5.completeOrthogonalDecomposition().pseudoInverse() * G;
    for (int i = 0, k = 0; i < 6; ++i) {
      if (i == cases[c].lost - 1) continue;
      EXPECT_NEAR(t5(k++), cases[c].hand[static_cast<std::size_t>(i)] * scale[c], 1e-12)
          << c << " " << i;
    }
  }
}

// ============================================================================ invariances
double acai4(const std::vector<RotorGeometry>& r, const RotorVector& e, double mg) {
  const ThrustMap map = thrust_map(r);
  return acai(map.per_thrust, map.thrust_max_N.cwiseProduct(e), Wrench(mg, 0, 0, 0));
}

std::vector<RotorGeometry> transformed(std::vector<RotorGeometry> r, double yaw_rad, bool mirror,
                                       bool flip_spin) {
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  for (auto& x : r) {
    x.position_m = Rz * x.position_m;
    if (mirror) x.position_m.y() = -x.position_m.y();
    if (flip_spin) x.spin = -x.spin;
  }
  return r;
}

// A rotation about z turns (Mx, My) by an orthogonal 2 x 2 matrix and leaves T, Mz and G: every
// distance is kept. A mirror y -> -y flips the sign of Mx, a spin swap the sign of Mz: also
// isometries fixing G.
TEST(Invariance, RotationAboutZMirrorAndSpinSwapKeepAcai) {
  struct Case {
    std::vector<RotorGeometry> r;
    RotorVector e;
    double mg;
  };
  const std::vector<Case> cases{{x_quad(), ones(4), kMg},
                                {plus_quad(), lost(4, 2), kMg},
                                {hexa(kPPNNPN), lost(6, 2), kHexMg},
                                {hexa(kPPNNPN), lost(6, 5), kHexMg},
                                {hexa(kPNPNPN), ones(6), kHexMg}};
  for (const auto& c : cases) {
    const double ref = acai4(c.r, c.e, c.mg);
    for (double yaw : {0.7, -2.1, kPi / 3.0})
      EXPECT_NEAR(acai4(transformed(c.r, yaw, false, false), c.e, c.mg), ref, 1e-12);
    EXPECT_NEAR(acai4(transformed(c.r, 0.0, true, false), c.e, c.mg), ref, 1e-12);
    EXPECT_NEAR(acai4(transformed(c.r, 0.0, false, true), c.e, c.mg), ref, 1e-12);
  }
}

// Omega(c T_max) = c Omega(T_max), so the distance from c G scales by c. With G = 0 it is the
// degenerate case: 0 = B 0 is a vertex of Omega (the only point of least total thrust), so
// ACAI = 0 for every T_max; the non-trivial statement is with G at the centre of Omega (the
// largest inscribed ball about it scales by c) or with G = m g scaled along.
TEST(Invariance, ScalingTheThrustLimitsScalesAcaiLinearly) {
  const ThrustMap map = thrust_map(hexa(kPPNNPN));
  const RotorVector tmax = map.thrust_max_N.cwiseProduct(lost(6, 2));
  const Wrench G(kHexMg, 0, 0, 0);
  const Wrench centre = 0.5 * map.per_thrust * tmax;
  const double a = acai(map.per_thrust, tmax, G);
  const double ac = acai(map.per_thrust, tmax, centre);
  EXPECT_GT(ac, a);  // the centre is deeper inside than the hover wrench
  for (double c : {0.5, 2.0, 7.0}) {
    EXPECT_NEAR(acai(map.per_thrust, c * tmax, c * G), c * a, 1e-12 * c);
    EXPECT_NEAR(acai(map.per_thrust, c * tmax, c * centre), c * ac, 1e-12 * c);
    EXPECT_EQ(acai(map.per_thrust, c * tmax, Wrench::Zero()), 0.0);
  }
}

TEST(Invariance, ARotorAtZeroEffectivenessEqualsRemovingIt) {
  for (int i = 1; i <= 6; ++i) {
    auto fewer = hexa(kPPNNPN);
    fewer.erase(fewer.begin() + (i - 1));
    const ControllabilityReport zero = analyse(hexa(kPPNNPN), lost(6, i), hexa_airframe());
    const ControllabilityReport removed = analyse(fewer, ones(5), hexa_airframe());
    EXPECT_NEAR(zero.acai_with_yaw, removed.acai_with_yaw, 1e-12) << i;
    EXPECT_NEAR(zero.acai_without_yaw, removed.acai_without_yaw, 1e-12) << i;
    EXPECT_EQ(zero.kalman_rank_with_yaw, removed.kalman_rank_with_yaw);
    EXPECT_EQ(zero.facets_with_yaw, removed.facets_with_yaw);
    EXPECT_EQ(zero.controllable_with_yaw, removed.controllable_with_yaw);
  }
}

// The index depends on the generators g_i = u_max_i B_i (the wrench of rotor i at full effort),
// not on the unit of u: the model's matrix per Omega^2 (b, d) with Omega_max^2 gives the thrust
// map's value.
TEST(Invariance, PerRpmSquaredMapGivesThePerThrustValue) {
  const auto layout = hexa(kPPNNPN);
  const ThrustMap map = thrust_map(layout);
  EffectivenessMatrix E(4, 6);
  RotorVector w2max(6);
  for (int i = 0; i < 6; ++i) {
    const auto& r = layout[static_cast<std::size_t>(i)];
    E.col(i) << r.thrust_coeff_N_per_rpm2, -r.position_m.y() * r.thrust_coeff_N_per_rpm2,
        r.position_m.x() * r.thrust_coeff_N_per_rpm2, r.spin * r.torque_coeff_Nm_per_rpm2;
    w2max(i) = r.speed_max_rpm * r.speed_max_rpm;
  }
  const Wrench G(kHexMg, 0, 0, 0);
  for (int i = 1; i <= 6; ++i) {
    const RotorVector e = lost(6, i);
    EXPECT_NEAR(acai(E, w2max.cwiseProduct(e), G),
                acai(map.per_thrust, map.thrust_max_N.cwiseProduct(e), G), 1e-12);
    EXPECT_NEAR(acai_without_yaw(E, w2max.cwiseProduct(e), G),
                acai_without_yaw(map.per_thrust, map.thrust_max_N.cwiseProduct(e), G), 1e-12);
  }
}

// Parallel generators: splitting every rotor of a quad into two coaxial rotors of the same spin
// and half the thrust (8 rotors, repeated columns) leaves Omega unchanged (the Minkowski sum of
// two half segments on one line is the full segment), so ACAI is unchanged. Many 3-subsets are
// then dependent and must be skipped, not turned into spurious normals. Nearly parallel copies
// (hubs 1e-10 m apart) move Omega by about 1e-10 and ACAI by no more.
TEST(Degenerate, RepeatedAndNearlyParallelColumnsGiveTheUnsplitValue) {
  for (double offset : {0.0, 1e-10}) {
    std::vector<RotorGeometry> split;
    for (const auto& r : plus_quad()) {
      RotorGeometry half = r;
      half.thrust_coeff_N_per_rpm2 = r.thrust_coeff_N_per_rpm2 / 2.0;
      half.torque_coeff_Nm_per_rpm2 = r.torque_coeff_Nm_per_rpm2 / 2.0;
      split.push_back(half);
      half.position_m.x() += offset;
      split.push_back(half);
    }
    const ControllabilityReport r = analyse(split, ones(8), s500_airframe());
    EXPECT_NEAR(r.acai_with_yaw, quad_closed_form(), 1e-8) << offset;
    EXPECT_NEAR(r.acai_without_yaw, kL * kTmax, 1e-8) << offset;
    EXPECT_EQ(r.rank_with_yaw, 4);
    EXPECT_TRUE(r.controllable_with_yaw);
  }
}

TEST(Degenerate, FewerGeneratorsThanFacetsNeedGiveMinusTheDistanceToTheirSpan) {
  // Two opposite rotors of the "+" (1 right, 2 left): generators span {Mz/k = T, My = 0} in 4D;
  // G = (m g, 0, 0, 0) is off it by |(m g/2)(1, 0, 0, -1/k)| projected... computed directly:
  // the span is {a [1,-l,0,k] + c [1,l,0,k]} = {[s, l(c-a), 0, k s]}; the nearest point to G has
  // Mx = 0 and minimises (s - m g)^2 + (k s)^2: s = m g / (1 + k^2), distance m g k / sqrt(1+k^2).
  const std::vector<RotorGeometry> two{rotor(0, kL, 1), rotor(0, -kL, 1)};
  const ControllabilityReport r = analyse(two, ones(2), s500_airframe());
  EXPECT_NEAR(r.acai_with_yaw, -kMg * kK / std::sqrt(1.0 + kK * kK), 1e-12);
  EXPECT_EQ(r.facets_with_yaw, 0);
  EXPECT_EQ(r.rank_with_yaw, 2);
  EXPECT_EQ(r.kalman_rank_with_yaw, 4);
  EXPECT_FALSE(r.controllable_with_yaw);
  // Without yaw (3D) the two columns give one facet normal, e_My, through G: ACAI = -0 = 0.
  EXPECT_EQ(r.acai_without_yaw, 0.0);
  EXPECT_EQ(r.facets_without_yaw, 1);
  EXPECT_FALSE(r.controllable_without_yaw);
}

// ============================================================================ exactness
// Every unit direction xi bounds the distance from an interior G to the boundary from above,
// h(xi) - xi . (G - c) (the supporting plane with normal xi is at that distance), and the minimum
// over directions is attained at a facet normal. So no random direction may beat the index, and
// many random directions come close to it from above.
TEST(Exactness, NoDirectionGivesLessThanTheFacetMinimum) {
  std::mt19937_64 gen(12345);
  auto uniform = [&gen] { return static_cast<double>(gen() >> 11) * 0x1.0p-53 * 2.0 - 1.0; };
  struct Case {
    std::vector<RotorGeometry> r;
    RotorVector e;
    double mg;
  };
  const std::vector<Case> cases{{x_quad(), ones(4), kMg},
                                {hexa(kPPNNPN), lost(6, 1), kHexMg},
                                {hexa(kPPNNPN), lost(6, 2), kHexMg},
                                {hexa(kPNPNPN), ones(6), kHexMg}};
  for (const auto& c : cases) {
    const ThrustMap map = thrust_map(c.r);
    const RotorVector u = map.thrust_max_N.cwiseProduct(c.e);
    const Wrench G(c.mg, 0, 0, 0);
    const double index = acai(map.per_thrust, u, G);
    ASSERT_GT(index, 0.0);
    const Wrench centre = 0.5 * map.per_thrust * u;
    double best = 1e300;
    for (int k = 0; k < 200000; ++k) {
      Wrench xi(uniform(), uniform(), uniform(), uniform());
      if (xi.norm() < 1e-3) continue;
      xi.normalize();
      double h = 0.0;
      for (int j = 0; j < u.size(); ++j) h += 0.5 * std::abs(xi.dot(u(j) * map.per_thrust.col(j)));
      best = std::min(best, h - std::abs(xi.dot(G - centre)));
    }
    EXPECT_GE(best, index - 1e-12);
    EXPECT_LT(best, index * 1.5);  // sampling approaches the minimum from above
  }
}

// ============================================================================ rank
TEST(KalmanRank, DoubleIntegratorsAndUncontrolledModes) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2, 2);
  A(0, 1) = 1.0;
  Eigen::MatrixXd B(2, 1);
  B << 0.0, 1.0;
  EXPECT_EQ(kalman_rank(A, B), 2);  // force on a mass: position and velocity reachable
  B << 1.0, 0.0;
  EXPECT_EQ(kalman_rank(A, B), 1);  // pushing the position only: velocity unreachable
  EXPECT_EQ(kalman_rank(Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Identity(2, 2)), 2);
  EXPECT_THROW((void)kalman_rank(A, Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
}

// ============================================================================ canted rotors
// vehicles/hexa_canted.yaml: hexa_x with rotor i tilted about its arm by alpha_i = s_i 15 deg,
// axis a_i = sin(alpha_i) t_i - cos(alpha_i) z (t_i the tangent). Tilting alternately as the
// spins alternate scales hexa_x's rows: thrust by cos 15, roll and pitch by
// (R cos 15 - k sin 15) / R, yaw by (R sin 15 + k cos 15) / k (k = d / b). A row scaling maps the
// attainable set linearly and keeps the hover wrench on its ray, so a hover on the boundary (ACAI
// exactly 0 after any single loss of PNPNPN) stays on it; only the healthy margins change.
std::vector<RotorGeometry> hexa_canted() {
  std::vector<RotorGeometry> r = hexa(kPNPNPN);
  for (int i = 0; i < 6; ++i) {
    const double az = (30.0 + 60.0 * i) * kDeg,
                 al = kPNPNPN[static_cast<std::size_t>(i)] * 15.0 * kDeg;
    r[static_cast<std::size_t>(i)].axis =
        Vec3(-std::sin(al) * std::sin(az), std::sin(al) * std::cos(az), -std::cos(al));
  }
  return r;
}

TEST(Canted, AlternatingTiltScalesTheRowsOfPnpnpn) {
  const ThrustMap flat = thrust_map(hexa(kPNPNPN)), canted = thrust_map(hexa_canted());
  const double c = std::cos(15.0 * kDeg), s = std::sin(15.0 * kDeg);
  const double scale[4] = {c, (kHexR * c - kHexK * s) / kHexR, (kHexR * c - kHexK * s) / kHexR,
                           (kHexR * s + kHexK * c) / kHexK};
  for (int i = 0; i < 6; ++i)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(canted.per_thrust(r, i), scale[r] * flat.per_thrust(r, i), 1e-15) << r << i;
}

TEST(Canted, EverySingleLossKeepsAcaiWithYawAtZeroAsPnpnpn) {
  const ControllabilityReport healthy = analyse(hexa_canted(), ones(6), hexa_airframe());
  // The tilt multiplies the yaw authority by 5.15: the healthy index grows (yaw was the limit).
  EXPECT_GT(healthy.acai_with_yaw,
            4.0 * analyse(hexa(kPNPNPN), ones(6), hexa_airframe()).acai_with_yaw);
  for (int i = 1; i <= 6; ++i) {
    const ControllabilityReport r = analyse(hexa_canted(), lost(6, i), hexa_airframe());
    EXPECT_EQ(r.acai_with_yaw, 0.0) << i;
    EXPECT_FALSE(r.controllable_with_yaw) << i;
    EXPECT_GT(r.acai_without_yaw, 1.0) << i;
  }
}

}  // namespace
}  // namespace rotorftc::analysis
