// The rotor thrust axis (RotorSpec::axis, `axis:` in a vehicle file) against first principles:
// a rotor tilted by an angle gives its thrust in components (sin, cos), the moment r x F plus
// its drag torque along the axis, its angular momentum along the axis; the default axis
// [0, 0, -1] is today's matrix bit for bit; the vehicle file refuses an axis that is zero, not
// finite or points down, naming the file and the key. And the canted hexarotor
// (vehicles/hexa_canted.yaml): its effectiveness worked out by hand from the geometry, its hover.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc::model {
namespace {

constexpr double kB = 2e-7, kD = 4e-9, kJt = 6e-5;

// One rotor at `pos`, tilted by `tilt` about the body x axis (right-handed: -z_B turns towards
// +y_B): a = (0, sin tilt, -cos tilt).
VehicleParams one_rotor(const Vec3& pos, double tilt, Spin spin) {
  VehicleParams p;
  p.rotors.assign(1, RotorSpec{});
  p.rotors[0].position_m = pos;
  p.rotors[0].axis = Vec3(0.0, std::sin(tilt), -std::cos(tilt));
  p.rotors[0].spin = spin;
  p.thrust_coeff_N_per_rpm2 = kB;
  p.torque_coeff_Nm_per_rpm2 = kD;
  p.rotor_inertia_kgm2 = kJt;
  return p;
}

TEST(RotorAxis, TiltedRotorGivesSinCosThrustAndRCrossFPlusDragAlongTheAxis) {
  const double tilt = 0.3, w = 5000.0, w2 = w * w;
  const Vec3 r(0.1, -0.2, 0.05);
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    const double s = spin == Spin::kCcw ? 1.0 : -1.0;
    const Airframe a(one_rotor(r, tilt, spin));
    // Thrust b w^2 along a = (0, sin, -cos): T along -z_B is b w^2 cos, F_y = b w^2 sin.
    EXPECT_NEAR(a.B()(0, 0) * w2, kB * w2 * std::cos(tilt), 1e-12);
    EXPECT_NEAR(a.lateral_B()(0, 0), 0.0, 1e-24);
    EXPECT_NEAR(a.lateral_B()(1, 0) * w2, kB * w2 * std::sin(tilt), 1e-12);
    EXPECT_TRUE(a.has_lateral_force());
    EXPECT_FALSE(a.axial());
    // r x F, written out: F = (0, Fy, Fz) with Fy = b w2 sin, Fz = -b w2 cos.
    const double Fy = kB * w2 * std::sin(tilt), Fz = -kB * w2 * std::cos(tilt);
    const Vec3 rxF(r.y() * Fz - r.z() * Fy, -r.x() * Fz, r.x() * Fy);
    // Drag torque: the air turns a ccw rotor's reaction against its spin, -s d w^2 a.
    const Vec3 drag = -s * kD * w2 * Vec3(0.0, std::sin(tilt), -std::cos(tilt));
    const Vec3 M = a.B().col(0).tail<3>() * w2;
    EXPECT_NEAR((M - (rxF + drag)).norm(), 0.0, 1e-12) << s;
    // Angular momentum s J_T Omega (rad/s) along the axis.
    RotorVector rpm(1);
    rpm[0] = w;
    const Vec3 h = a.rotor_momentum(rpm);
    const Vec3 h_expected =
        s * kJt * w * 2.0 * kPi / 60.0 * Vec3(0.0, std::sin(tilt), -std::cos(tilt));
    EXPECT_NEAR((h - h_expected).norm(), 0.0, 1e-15);
  }
}

TEST(RotorAxis, PlantAcceleratesAlongTheTiltedThrust) {
  // At rest and level, the specific force and the linear acceleration follow the tilted thrust;
  // the angular acceleration is J^-1 (r x F + drag torque).
  const double tilt = 0.25, w = 6000.0;
  VehicleParams p = one_rotor(Vec3(0.0, 0.0, 0.0), tilt, Spin::kCcw);
  p.drag_translational_Nspm.setZero();
  const MultirotorPlant plant(p);
  PlantState st;
  st.rotor_speed_rpm = RotorVector::Constant(1, w);
  PlantInput in;
  in.rotor_cmd_rpm = st.rotor_speed_rpm;
  const double F = kB * w * w;
  const Vec3 f = plant.specific_force_B(st, in);
  EXPECT_NEAR(f.x(), 0.0, 1e-12);
  EXPECT_NEAR(f.y(), F * std::sin(tilt) / p.mass_kg, 1e-12);
  EXPECT_NEAR(f.z(), -F * std::cos(tilt) / p.mass_kg, 1e-12);
  const StateVector dx = plant.derivative(pack(st), in);
  EXPECT_NEAR(dx[kVelocity + 1], F * std::sin(tilt) / p.mass_kg, 1e-12);
  EXPECT_NEAR(dx[kVelocity + 2], p.gravity_mps2 - F * std::cos(tilt) / p.mass_kg, 1e-12);
  // Hub at the centre: only the drag torque, -d w^2 a.
  const Vec3 M = -kD * w * w * Vec3(0.0, std::sin(tilt), -std::cos(tilt));
  EXPECT_NEAR((dx.segment<3>(kRate) - M.cwiseQuotient(p.inertia_kgm2)).norm(), 0.0, 1e-12);
}

TEST(RotorAxis, GyroscopicMomentFollowsTheAxis) {
  // A rotor whose axis is the body x axis (tilted 90 deg would point sideways, so take 60 deg
  // about y: a = (-sin 60, 0, -cos 60)) spinning at w; body rate q about y: the gyroscopic
  // moment -omega x h, written out, with h = s J_T w (2 pi/60) a.
  VehicleParams p = one_rotor(Vec3::Zero(), 0.0, Spin::kCcw);
  const double t = kPi / 3.0, w = 4000.0, q = 2.0;
  p.rotors[0].axis = Vec3(-std::sin(t), 0.0, -std::cos(t));
  p.drag_rotational_Nms2.setZero();
  p.torque_coeff_Nm_per_rpm2 = 1e-30;       // no drag torque to speak of
  p.inertia_kgm2 = Vec3(0.02, 0.02, 0.02);  // no Euler terms
  const MultirotorPlant plant(p);
  PlantState st;
  st.omega_B_radps = Vec3(0.0, q, 0.0);
  st.rotor_speed_rpm = RotorVector::Constant(1, w);
  PlantInput in;
  in.rotor_cmd_rpm = st.rotor_speed_rpm;
  const double hm = kJt * w * 2.0 * kPi / 60.0;
  const Vec3 h = hm * Vec3(-std::sin(t), 0.0, -std::cos(t));
  // -(0, q, 0) x (hx, 0, hz) = -(q hz, 0, -q hx) = (-q hz, 0, q hx)
  const Vec3 M(-q * h.z(), 0.0, q * h.x());
  const StateVector dx = plant.derivative(pack(st), in);
  EXPECT_NEAR((dx.segment<3>(kRate) - M / 0.02).norm(), 0.0, 1e-9);
  EXPECT_GT(std::abs(M.z()), 0.1 * std::abs(M.x()));  // the tilt gives a yaw component
}

TEST(RotorAxis, DefaultAxisIsTodaysMatrixBitForBit) {
  // [b, -y b, x b, s d] per column, compared exactly; the plant uses the axial forms.
  VehicleParams p;
  p.rotors[0].position_m = Vec3(0.013, 0.2431, -0.021);
  const Airframe a(p);
  for (int i = 0; i < p.n_rotors(); ++i) {
    const RotorSpec& r = p.rotors[static_cast<std::size_t>(i)];
    const double b = p.thrust_coeff(i), d = p.torque_coeff(i);
    EXPECT_EQ(a.B()(0, i), b);
    EXPECT_EQ(a.B()(1, i), -r.position_m.y() * b);
    EXPECT_EQ(a.B()(2, i), r.position_m.x() * b);
    EXPECT_EQ(a.B()(3, i), (r.spin == Spin::kCcw ? 1.0 : -1.0) * d);
    EXPECT_EQ(a.axis(i), Vec3(0.0, 0.0, -1.0));
  }
  EXPECT_TRUE(a.axial());
  EXPECT_FALSE(a.has_lateral_force());
  // A tilt of 1e-9 rad is continuous with it (the general formula, not the axial shortcut).
  VehicleParams q = p;
  q.rotors[2].axis = Vec3(0.0, 1e-9, -1.0);
  const Airframe c(q);
  EXPECT_FALSE(c.axial());
  EXPECT_LT((c.B() - a.B()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(RotorAxis, AxisIsNormalised) {
  VehicleParams p = one_rotor(Vec3(0.2, 0.0, 0.0), 0.0, Spin::kCcw);
  p.rotors[0].axis = Vec3(0.0, 0.5, -0.5);
  const Airframe a(p);
  EXPECT_NEAR((a.axis(0) - Vec3(0.0, std::sqrt(0.5), -std::sqrt(0.5))).norm(), 0.0, 1e-15);
  EXPECT_NEAR(a.B()(0, 0), kB * std::sqrt(0.5), 1e-20);
}

std::string write_vehicle(const std::string& name, const std::string& axis) {
  const std::string path = ::testing::TempDir() + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nrotors:\n  value:\n"
                      << "    - {position_m: [0.2, 0.0, 0.0], spin: ccw}\n"
                      << "    - {position_m: [-0.2, 0.0, 0.0], axis: " << axis << ", spin: cw}\n"
                      << "  unit: m\n  provenance: test\n";
  return path;
}

TEST(RotorAxis, VehicleFileReadsTheAxisAndRefusesBadOnesNamingFileAndKey) {
  const VehicleParams ok = io::load_vehicle_file(write_vehicle("axis_ok", "[0.0, 0.6, -0.8]"));
  EXPECT_EQ(ok.rotors[0].axis, Vec3(0.0, 0.0, -1.0));  // default
  EXPECT_EQ(ok.rotors[1].axis, Vec3(0.0, 0.6, -0.8));
  struct Bad {
    const char* axis;
    const char* what;
  };
  for (const Bad& b : {Bad{"[0, 0, 0]", "rotors.1.axis = [0, 0, 0]: expected a non-zero"},
                       Bad{"[0, 0, .nan]", "rotors.1.axis[2] = '.nan': expected a list of 3"},
                       Bad{"[0, 0, -.inf]", "rotors.1.axis[2] = '-.inf': expected"},
                       Bad{"[0, 0.3, 1]",
                           "rotors.1.axis = [0, 0.3, 1]: expected a thrust "
                           "direction with an upward component"},
                       Bad{"[0, 2, -1]", "rotors.1.axis[1] = '2': expected a list of 3 numbers"}}) {
    const std::string path = write_vehicle("axis_bad", b.axis);
    try {
      (void)io::load_vehicle_file(path);
      ADD_FAILURE() << b.axis;
    } catch (const text::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(b.what), std::string::npos) << m;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// vehicles/hexa_canted.yaml: hexa_x's hubs (R = 0.275 m, azimuth 30 + 60 (i - 1) deg, PNPNPN)
// with rotor i tilted about its arm by alpha_i = +15 deg (ccw) / -15 deg (cw). By hand: the arm
// u = (cos az, sin az, 0), the tangent t = (-sin az, cos az, 0), a = sin(alpha) t - cos(alpha) z;
// r x a = R u x (sin(alpha) t - cos(alpha) z) = R (sin(alpha) z + cos(alpha) t), so per Omega^2
//   T  = b cos 15
//   Mx, My = (R b cos 15 - d sin 15) t     (alpha_i = s_i 15 deg: -s_i d sin(alpha_i) = -d sin 15)
//   Mz = s_i (R b sin 15 + d cos 15)
//   F_x, F_y = b sin(alpha_i) t
TEST(HexaCanted, EffectivenessWorkedOutByHandFromTheGeometry) {
  const VehicleParams p =
      io::load_vehicle_file(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/hexa_canted.yaml");
  ASSERT_EQ(p.n_rotors(), 6);
  const double R = 0.275, b = 1.25e-7, d = 2.125e-9, al = 15.0 * kPi / 180.0;
  const Airframe a(p);
  for (int i = 0; i < 6; ++i) {
    const double az = (30.0 + 60.0 * i) * kPi / 180.0, s = i % 2 == 0 ? 1.0 : -1.0;
    const Vec3 t(-std::sin(az), std::cos(az), 0.0);
    const double rp = R * b * std::cos(al) - d * std::sin(al);
    EXPECT_NEAR(a.B()(0, i), b * std::cos(al), 1e-18) << i;
    EXPECT_NEAR(a.B()(1, i), rp * t.x(), 1e-18) << i;
    EXPECT_NEAR(a.B()(2, i), rp * t.y(), 1e-18) << i;
    EXPECT_NEAR(a.B()(3, i), s * (R * b * std::sin(al) + d * std::cos(al)), 1e-18) << i;
    EXPECT_NEAR(a.lateral_B()(0, i), b * s * std::sin(al) * t.x(), 1e-18) << i;
    EXPECT_NEAR(a.lateral_B()(1, i), b * s * std::sin(al) * t.y(), 1e-18) << i;
  }
  // The tilt multiplies the yaw authority by (R b sin 15 + d cos 15) / d = 5.15.
  EXPECT_NEAR((R * b * std::sin(al) + d * std::cos(al)) / d, 5.15, 0.01);
}

TEST(HexaCanted, HoversLevelAt5204RpmWithNoSideForce) {
  // Six rotors give m g with b cos15 each: Omega = sqrt(m g / (6 b cos 15)) = 5204.1 rpm; the
  // tangential forces of the ccw rotors (azimuth 30, 150, 270) and of the cw ones (90, 210,
  // 330) are three vectors 120 deg apart each: they cancel.
  const VehicleParams p =
      io::load_vehicle_file(std::string(ROTORFTC_SOURCE_DIR) + "/vehicles/hexa_canted.yaml");
  const double hover = std::sqrt(2.0 * 9.81 / (6.0 * 1.25e-7 * std::cos(15.0 * kPi / 180.0)));
  EXPECT_NEAR(hover, 5204.1, 0.05);
  const MultirotorPlant plant(p);
  const PlantState s = plant.hover_state(Vec3(0, 0, -5));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.rotor_speed_rpm[i], hover, 1e-6) << i;
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  const StateVector dx = plant.derivative(pack(s), in);
  EXPECT_LT(dx.segment<3>(kVelocity).norm(), 1e-12);
  EXPECT_LT(dx.segment<3>(kRate).norm(), 1e-12);
}

}  // namespace
}  // namespace rotorftc::model
