// Rotor geometry -> effectiveness matrix, bounds and hover speeds, for the paper's "+" S500 (Eq.
// 7-10) and every shipped vehicle, against values derived by hand here (not read from the code).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/rotor_vector.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/model/airframe.hpp"

namespace rotorftc::model {
namespace {

using rotorftc::testing::rv;

// Numbers the paper states (Sec. 2e, Eq. 9-10).
constexpr double kMaxSpeedRpm = 6250.0;
constexpr double kMaxThrustPerMotorN = 7.89;
constexpr double kPaperThrustMaxN = 31.56;
constexpr double kPaperMxyMaxNm = 1.917;
constexpr double kPaperMzMaxNm = 0.33;
constexpr double kG = 9.81;

VehicleParams load(const char* name) {
  return io::load_vehicle_file(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
}

TEST(Airframe, PlusLayoutBoundsEqualThePapersEq9And10) {
  const Airframe a{VehicleParams{}};
  EXPECT_NEAR(a.thrust_max_N(), kPaperThrustMaxN, 1e-9);
  EXPECT_NEAR(a.moment_max_Nm()[0], kPaperMxyMaxNm, 5e-4);  // paper rounds to 3 decimals
  EXPECT_NEAR(a.moment_max_Nm()[1], kPaperMxyMaxNm, 5e-4);
  EXPECT_NEAR(a.moment_max_Nm()[2], kPaperMzMaxNm, 5e-3);  // paper rounds 0.3266 to 0.33
  EXPECT_NEAR(VehicleParams{}.thrust_coeff_N_per_rpm2 * kMaxSpeedRpm * kMaxSpeedRpm,
              kMaxThrustPerMotorN, 1e-12);
}

TEST(Airframe, PlusLayoutEffectivenessIsThePapersEq7) {
  // Eq. 7: [b b b b; -bl bl 0 0; 0 0 bl -bl; d d -d -d] with l = 0.243 m.
  const VehicleParams p = load("s500");
  const double b = 2.019840e-7, d = 4.181069e-9, l = 0.243;
  EffectivenessMatrix K(4, 4);
  K << b, b, b, b, -b * l, b * l, 0, 0, 0, 0, b * l, -b * l, d, d, -d, -d;
  EXPECT_LT((Airframe(p).B() - K).cwiseAbs().maxCoeff(), 1e-20);
  EXPECT_FALSE(p.rotor_reaction_torque);  // the paper's experiments stay the paper's
}

TEST(Airframe, MomentsMatchCrossProductsOfTheRotorPositions) {
  // r x F with F = T_i a_i (a_i = (0, 0, -1) unless the file tilts the rotor), plus the drag
  // reaction along the axis: a counter-clockwise rotor (seen from above, i.e. about -z_B)
  // pushes the body about +z_B, -d Omega^2 a.
  for (const char* name : {"s500", "s500_x", "hexa_x", "hexa_ppnnpn", "hexa_canted"}) {
    const VehicleParams p = load(name);
    const Airframe a(p);
    RotorVector speeds(p.n_rotors());
    for (int i = 0; i < p.n_rotors(); ++i) speeds[i] = 3000.0 + 400.0 * i;
    Vec3 M = Vec3::Zero();
    double T = 0;
    for (int i = 0; i < p.n_rotors(); ++i) {
      const RotorSpec& r = p.rotors[static_cast<std::size_t>(i)];
      const double Ti = p.thrust_coeff_N_per_rpm2 * speeds[i] * speeds[i];
      const double Qi = p.torque_coeff_Nm_per_rpm2 * speeds[i] * speeds[i];
      const Vec3 ax = r.axis.normalized();
      T += -ax.z() * Ti;
      M += r.position_m.cross(Ti * ax);
      M += -(r.spin == Spin::kCcw ? 1.0 : -1.0) * Qi * ax;
    }
    const Wrench U = a.wrench(speeds);
    EXPECT_NEAR(U[0], T, 1e-9) << name;
    EXPECT_NEAR((U.tail<3>() - M).norm(), 0.0, 1e-12) << name;
  }
}

TEST(Airframe, QuadXHasPx4NumberingAndSqrt2LargerRollAuthority) {
  // PX4 quad X: 1 front-right ccw, 2 rear-left ccw, 3 front-left cw, 4 rear-right cw, hubs at
  // (+-l/sqrt2, +-l/sqrt2). About x two rotors push each way at the arm's lateral offset
  // l/sqrt2: Mx_max = 2 b Omega_max^2 l / sqrt2 = sqrt2 * (b l Omega_max^2) = sqrt2 * 1.917 N m.
  const VehicleParams p = load("s500_x");
  ASSERT_EQ(p.n_rotors(), 4);
  const double a = 0.243 / std::sqrt(2.0);
  const double xs[4] = {a, -a, a, -a}, ys[4] = {a, -a, -a, a};
  const Spin spins[4] = {Spin::kCcw, Spin::kCcw, Spin::kCw, Spin::kCw};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(p.rotors[i].position_m.x(), xs[i], 1e-12);
    EXPECT_NEAR(p.rotors[i].position_m.y(), ys[i], 1e-12);
    EXPECT_EQ(p.rotors[i].spin, spins[i]);
  }
  const Airframe af(p);
  EXPECT_NEAR(af.moment_max_Nm()[0], std::sqrt(2.0) * 7.89 * 0.243, 1e-9);
  EXPECT_NEAR(af.moment_max_Nm()[1], std::sqrt(2.0) * 7.89 * 0.243, 1e-9);
  EXPECT_TRUE(p.rotor_reaction_torque);
}

TEST(Airframe, HoverSpeedsOfEveryShippedVehicle) {
  // Symmetric layouts with sum x_i = sum y_i = sum s_i = 0: the thrust row is orthogonal to the
  // moment rows, so the minimum-norm hover is Omega_i = sqrt(m g / (n b)) on every rotor.
  // The canted hexarotor's rotors lift with b cos 15 deg each.
  struct Case {
    const char* name;
    int n;
    double m, b, tilt_deg;
  };
  for (const Case& c :
       {Case{"s500", 4, 1.6, 2.019840e-7, 0}, Case{"s500_x", 4, 1.6, 2.019840e-7, 0},
        Case{"hexa_x", 6, 2.0, 1.25e-7, 0}, Case{"hexa_ppnnpn", 6, 2.0, 1.25e-7, 0},
        Case{"hexa_canted", 6, 2.0, 1.25e-7, 15}}) {
    const VehicleParams p = load(c.name);
    ASSERT_EQ(p.n_rotors(), c.n) << c.name;
    const RotorVector h = Airframe(p).hover_speed_rpm(p.mass_kg * p.gravity_mps2);
    const double expected =
        std::sqrt(c.m * kG / (c.n * c.b * std::cos(c.tilt_deg * 3.14159265358979323846 / 180)));
    for (int i = 0; i < c.n; ++i) EXPECT_NEAR(h[i], expected, 1e-6) << c.name << " rotor " << i + 1;
  }
  // Hand values: S500 4408 rpm (the paper's "near 4400"), hexarotor 5114.7 rpm (64% of 8000).
  EXPECT_NEAR(std::sqrt(1.6 * kG / (4 * 2.019840e-7)), 4408.0, 0.5);
  EXPECT_NEAR(std::sqrt(2.0 * kG / (6 * 1.25e-7)), 5114.7, 0.1);
}

TEST(Airframe, HexaLayoutsPutRotorIAt30Plus60iDegreesWithTheirSpinStrings) {
  // Rotor i at azimuth 30 + 60 (i - 1) deg from the nose, clockwise from above (towards +y).
  const char* spins_x = "PNPNPN";
  const char* spins_ppnnpn = "PPNNPN";
  for (auto [name, spins] : {std::pair{"hexa_x", spins_x}, std::pair{"hexa_ppnnpn", spins_ppnnpn},
                             std::pair{"hexa_canted", spins_x}}) {
    const VehicleParams p = load(name);
    for (int i = 0; i < 6; ++i) {
      const double az = (30.0 + 60.0 * i) * 3.14159265358979323846 / 180.0;
      EXPECT_NEAR(p.rotors[i].position_m.x(), 0.275 * std::cos(az), 1e-9) << name << i;
      EXPECT_NEAR(p.rotors[i].position_m.y(), 0.275 * std::sin(az), 1e-9) << name << i;
      EXPECT_EQ(p.rotors[i].spin, spins[i] == 'P' ? Spin::kCcw : Spin::kCw) << name << i;
    }
  }
}

TEST(Airframe, HoverWithHalfLossOnRotor1Needs6233RpmOnRotor1) {
  // Roll balance gives Omega2^2 = Omega1^2 / 2 (e1 = 0.5), yaw balance
  // Omega3^2 + Omega4^2 = Omega1^2 (e1 Omega1^2 + Omega2^2), so thrust 2 b Omega1^2 = m g.
  const Airframe a{VehicleParams{}};
  const RotorVector h = a.hover_speed_rpm(1.6 * kG, rv({0.5, 1, 1, 1}));
  EXPECT_NEAR(h[0], std::sqrt(2.0) * std::sqrt(1.6 * kG / (4 * 2.019840e-7)), 1e-6);
  EXPECT_NEAR(h[0], 6233.0, 1.0);
}

TEST(Airframe, PerRotorOverridesReplaceTheVehicleWideCoefficients) {
  VehicleParams p;
  p.rotors[2].thrust_coeff_N_per_rpm2 = 1e-7;
  p.rotors[2].speed_max_rpm = 5000.0;
  const Airframe a(p);
  EXPECT_DOUBLE_EQ(a.B()(0, 2), 1e-7);
  EXPECT_DOUBLE_EQ(a.B()(2, 2), 0.243 * 1e-7);  // front rotor: My = x b
  EXPECT_DOUBLE_EQ(a.speed_max_rpm()[2], 5000.0);
  EXPECT_DOUBLE_EQ(a.speed_max_rpm()[0], 6250.0);
  EXPECT_NEAR(a.thrust_max_N(), 3 * 7.89 + 1e-7 * 5000.0 * 5000.0, 1e-9);
}

TEST(Airframe, ValidateRejectsNoRotorsAndTooMany) {
  VehicleParams p;
  p.rotors.clear();
  EXPECT_THROW(Airframe{p}, std::invalid_argument);
  p.rotors.assign(kMaxRotors + 1, RotorSpec{});
  EXPECT_THROW(Airframe{p}, std::invalid_argument);
  p = VehicleParams{};
  p.rotors[1].speed_max_rpm = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rotors.1.speed_max_rpm = -1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rotorftc::model
