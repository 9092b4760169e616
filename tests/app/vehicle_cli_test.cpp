// rotorftc vehicle from-px4: a PX4 parameter file (QGroundControl's format) and the vehicle keys
// PX4 does not hold become a vehicle file whose effectiveness matrix is PX4's
// (ActuatorEffectivenessRotors: thrust CT a, moment CT (r x a) - CT KM a per unit u^2), whose
// hover speed is the analytic one, and which flies. The fixture examples/px4/x500.params holds
// PX4's x500 (airframe 4001_gz_x500: positions, spin signs, SIM_GZ_EC_MIN/MAX 150/1000 rad/s;
// Gazebo x500 motor plugin: CT = 8.54858e-6 N/(rad/s)^2 * (1000 rad/s)^2 = 8.54858 N,
// |KM| = momentConstant 0.016).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"
#include "rotorftc/io/px4_params.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::TempDir;
using testing::write_file;

const std::string kRoot = ROTORFTC_SOURCE_DIR;
const std::string kParams = kRoot + "/examples/px4/x500.params";
const std::string kKeys = kRoot + "/examples/px4/x500_keys.yaml";

std::string error_of(const std::string& text) {
  try {
    io::parse_px4_params(text, "t.params");
  } catch (const text::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Px4Params, ReadsQGroundControlsFormatWithCommentsTabsAndSpaces) {
  const auto p = io::parse_px4_params(
      "# Onboard parameters for Vehicle 1\n#\n1\t1\tCA_ROTOR_COUNT\t4\t6\n"
      "1 1 CA_ROTOR0_PX 0.130000001 9\r\n\n  1\t1  MPC_THR_HOVER\t0.6\t9\n",
      "t.params");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.at("CA_ROTOR_COUNT").value, 4.0);
  EXPECT_EQ(p.at("CA_ROTOR_COUNT").line, 3);
  EXPECT_DOUBLE_EQ(p.at("CA_ROTOR0_PX").value, 0.130000001);
  EXPECT_EQ(p.at("MPC_THR_HOVER").line, 6);
}

TEST(Px4Params, BadLinesNameTheFileLineParameterAndWhatWasExpected) {
  EXPECT_NE(error_of("1\t1\tCA_ROTOR_COUNT\t4\n").find("t.params:1"), std::string::npos);
  EXPECT_NE(error_of("1\t1\tCA_ROTOR_COUNT\t4\n").find("expected 5"), std::string::npos);
  const std::string nan = error_of("#\n1\t1\tCA_ROTOR0_PX\tnan\t9\n");
  EXPECT_NE(nan.find("t.params:2"), std::string::npos) << nan;
  EXPECT_NE(nan.find("CA_ROTOR0_PX = 'nan': expected a finite number"), std::string::npos) << nan;
  const std::string twice = error_of(
      "1 1 CA_ROTOR0_PX 0.1 9\n1 1 CA_ROTOR0_PY 0.1 9\n"
      "1 1 CA_ROTOR0_PX 0.2 9\n");
  EXPECT_NE(twice.find("t.params:3"), std::string::npos) << twice;
  EXPECT_NE(twice.find("lines 1 and 3"), std::string::npos) << twice;
  EXPECT_NE(error_of("# only comments\n").find("no parameters"), std::string::npos);
}

io::Px4Vehicle x500() {
  return io::vehicle_from_px4(io::read_px4_params(kParams), kParams, io::load_yaml_file(kKeys),
                              kKeys, "");
}

// PX4's column of rotor i per unit u^2 (u = Omega / Omega_max): thrust F = CT a and moment
// M = CT (r x a) - CT KM a. For a = (0, 0, -1) and r = (x, y, 0): r x a = (y*(-1) - 0*0,
// 0*0 - x*(-1), x*0 - y*0) = (-y, x, 0), so M = CT (-y, x, KM) and the thrust along -z is CT.
// rotorftc's B is per rpm^2 in the rows (T, Mx, My, Mz): B Omega_max^2 must be
// CT (1, -y, x, KM), worked out here for the x500's four rotors.
TEST(Px4Vehicle, X500EffectivenessIsPx4sDefinitionWorkedByHand) {
  const io::Px4Vehicle v = x500();
  const model::Airframe af(v.params);
  ASSERT_EQ(af.n_rotors(), 4);
  const double ct = 8.54858, km = 0.016;
  const double expected[4][4] = {
      {ct, -0.22 * ct, 0.13 * ct, km * ct},    // PX4 rotor 0: front right, KM > 0 (ccw)
      {ct, 0.20 * ct, -0.13 * ct, km * ct},    // rotor 1: rear left, ccw
      {ct, 0.22 * ct, 0.13 * ct, -km * ct},    // rotor 2: front left, KM < 0 (cw)
      {ct, -0.20 * ct, -0.13 * ct, -km * ct},  // rotor 3: rear right, cw
  };
  const double omega_max_rpm = 1000.0 * 60.0 / (2.0 * M_PI);  // SIM_GZ_EC_MAX = 1000 rad/s
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(af.speed_max_rpm()[i], omega_max_rpm, 1e-9);
    for (int row = 0; row < 4; ++row)
      EXPECT_NEAR(af.B()(row, i) * omega_max_rpm * omega_max_rpm, expected[i][row], 1e-12)
          << "rotor " << i + 1 << ", row " << row;
  }
  EXPECT_EQ(v.params.rotors[0].spin, model::Spin::kCcw);
  EXPECT_EQ(v.params.rotors[2].spin, model::Spin::kCw);
  // SIM_GZ_EC_MIN = 150 rad/s is the idle speed.
  EXPECT_NEAR(af.speed_min_rpm()[0], 150.0 * 60.0 / (2.0 * M_PI), 1e-9);
  EXPECT_EQ(v.params.mass_kg, 2.0);
}

// A rotor tilted 15 degrees towards +x (CA_ROTOR0_AX = sin 15, AZ = -cos 15) at r = (0.1, 0.2, 0):
// PX4's moment CT (r x a) - CT KM a with r x a = (0.2*(-c) - 0*0, 0*s - 0.1*(-c), 0.1*0 - 0.2*s)
// = (-0.2 c, 0.1 c, -0.2 s), so M = CT (-0.2 c - KM s, 0.1 c, -0.2 s + KM c); the thrust along
// -z is CT c. Worked out here, against rotorftc's B at full speed.
TEST(Px4Vehicle, ATiltedRotorHasPx4sMomentAndThrustAlongItsAxis) {
  const double s = std::sin(15.0 * M_PI / 180.0), c = std::cos(15.0 * M_PI / 180.0);
  const double ct = 6.0, km = 0.02;
  std::ostringstream p;
  p.precision(17);
  p << "1 1 CA_ROTOR_COUNT 1 6\n1 1 CA_ROTOR0_PX 0.1 9\n1 1 CA_ROTOR0_PY 0.2 9\n"
    << "1 1 CA_ROTOR0_AX " << s << " 9\n1 1 CA_ROTOR0_AZ " << -c << " 9\n"
    << "1 1 CA_ROTOR0_CT " << ct << " 9\n1 1 CA_ROTOR0_KM " << km << " 9\n";
  const io::Px4Vehicle v = io::vehicle_from_px4(
      io::parse_px4_params(p.str(), "t.params"), "t.params",
      YAML::Load("{mass_kg: 0.3, inertia_kgm2: [0.001, 0.001, 0.002], rotor_speed_max_rpm: 8000}"),
      "k.yaml", "");
  const model::Airframe af(v.params);
  const double w2 = 8000.0 * 8000.0;
  const double expected[4] = {ct * c, ct * (-0.2 * c - km * s), ct * 0.1 * c,
                              ct * (-0.2 * s + km * c)};
  for (int row = 0; row < 4; ++row)
    EXPECT_NEAR(af.B()(row, 0) * w2, expected[row], 1e-9) << "row " << row;
}

// Hover: four equal thrusts carry m g, so CT u^2 = m g / 4 and Omega_h = Omega_max sqrt(m g / 4
// CT).
TEST(Px4Vehicle, HoverSpeedIsTheAnalyticOne) {
  const io::Px4Vehicle v = x500();
  const model::Airframe af(v.params);
  const double weight = 2.0 * 9.81;
  const double omega_h = 1000.0 * 60.0 / (2.0 * M_PI) * std::sqrt(weight / (4.0 * 8.54858));
  const RotorVector h = af.hover_speed_rpm(weight);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(h[i], omega_h, 1e-6 * omega_h) << "rotor " << i + 1;
}

TEST(Px4Vehicle, EveryValueSaysWhereItCameFrom) {
  const io::Px4Vehicle v = x500();
  EXPECT_NE(v.yaml.find("x500.params:49"), std::string::npos)  // CA_ROTOR_COUNT's line
      << v.yaml.substr(0, 400);
  EXPECT_NE(v.yaml.find("base_link mass (" + kKeys + ":6)"), std::string::npos);
  EXPECT_NE(v.yaml.find("SIM_GZ_EC_MAX1 = 1000 rad/s"), std::string::npos);
  EXPECT_NE(v.yaml.find("rotorftc's default"), std::string::npos);  // gravity, drag
  // The written file reads back as the same vehicle.
  TempDir d("px4prov");
  write_file(d.path() / "v.yaml", v.yaml);
  const model::VehicleParams back = io::load_vehicle_file((d.path() / "v.yaml").string());
  EXPECT_EQ(model::Airframe(back).B(), model::Airframe(v.params).B());
}

std::string convert_error(const std::string& params, const std::string& keys) {
  try {
    io::vehicle_from_px4(io::parse_px4_params(params, "p.params"), "p.params", YAML::Load(keys),
                         "k.yaml", "");
  } catch (const text::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Px4Vehicle, MissingOrBadValuesNameTheParameterOrKey) {
  const std::string keys =
      "{mass_kg: 1.0, inertia_kgm2: [0.01, 0.01, 0.02], "
      "rotor_speed_max_rpm: 8000}";
  const std::string one = "1 1 CA_ROTOR_COUNT 1 6\n1 1 CA_ROTOR0_PX 0 9\n1 1 CA_ROTOR0_PY 0 9\n";
  EXPECT_NE(convert_error("1 1 CA_ROTOR0_PX 0 9\n", keys).find("no CA_ROTOR_COUNT"),
            std::string::npos);
  EXPECT_NE(convert_error("1 1 CA_ROTOR_COUNT 9 6\n", keys).find("p.params:1: CA_ROTOR_COUNT = 9"),
            std::string::npos);
  EXPECT_NE(
      convert_error("1 1 CA_ROTOR_COUNT 1 6\n1 1 CA_ROTOR0_PX 0 9\n", keys).find("no CA_ROTOR0_PY"),
      std::string::npos);
  EXPECT_NE(
      convert_error(one + "1 1 CA_ROTOR0_KM 0 9\n", keys).find("p.params:4: CA_ROTOR0_KM = 0"),
      std::string::npos);
  EXPECT_NE(convert_error(one + "1 1 CA_ROTOR0_AZ 0 9\n", keys).find("has no direction"),
            std::string::npos);
  EXPECT_NE(convert_error(one + "1 1 CA_ROTOR0_CT -1 9\n", keys).find("CA_ROTOR0_CT = -1"),
            std::string::npos);
  EXPECT_NE(convert_error(one, "{inertia_kgm2: [0.01, 0.01, 0.02]}").find("no mass_kg"),
            std::string::npos);
  EXPECT_NE(convert_error(one, "{mass_kg: 1.0, inertia_kgm2: [0.01, 0.01, 0.02]}")
                .find("rotor speed at full command unknown"),
            std::string::npos);
  EXPECT_NE(convert_error(one,
                          "{mass_kg: 1.0, inertia_kgm2: [0.01, 0.01, 0.02], "
                          "rotor_speed_max_rpm: 8000, rotors: []}")
                .find("comes from the PX4 parameter file"),
            std::string::npos);
  // A value the vehicle file refuses is refused with the vehicle file's message.
  EXPECT_NE(convert_error(one,
                          "{mass_kg: -1.0, inertia_kgm2: [0.01, 0.01, 0.02], "
                          "rotor_speed_max_rpm: 8000}")
                .find("mass_kg"),
            std::string::npos);
}

TEST(VehicleCli, FromPx4WritesTheFileAndNeverOverwritesWithoutForce) {
  TempDir d("px4cli");
  const std::string out = (d.path() / "x500.yaml").string();
  auto r = run_cli("vehicle from-px4 " + kParams + " --keys " + kKeys + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("hover at 7233 rpm"), std::string::npos) << r.output;
  write_file(out, "mine\n");
  r = run_cli("vehicle from-px4 " + kParams + " --keys " + kKeys + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out), "mine\n");
  r = run_cli("vehicle from-px4 " + kParams + " --set mass_kg=2.0 --set " +
              "inertia_kgm2=[0.02166666666666667,0.02166666666666667,0.04] --set "
              "motor_bandwidth_radps=80 --set rotor_inertia_kgm2=6.5e-5 --set "
              "rotor_reaction_torque=true --name x500 --force --out " +
              out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(model::Airframe(io::load_vehicle_file(out)).B(), model::Airframe(x500().params).B());
  r = run_cli("vehicle from-px4 " + (d.path() / "none.params").string() + " --keys " + kKeys +
              " --out " + (d.path() / "y.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d.path() / "y.yaml"));
}

nlohmann::json fly(const std::string& vehicle, const std::string& sets, const TempDir& d,
                   const std::string& name) {
  const std::string out = (d.path() / name).string();
  const auto r =
      run_cli("run " + kRoot + "/scenarios/ftc/complete_loss.yaml --set vehicle=" + vehicle + " " +
              sets + " --set log.rate_hz=0 --no-plot --out " + out);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  return nlohmann::json::parse(read_file(std::filesystem::path(out) / "metrics.json"));
}

// The imported x500 flies the helix at 10 m healthy with ftc_indi, and, 1.7 kg (thrust-to-weight
// 2.05, the S500's is 2.01), through the complete loss of rotor 2 (docs/vehicles.md measures the
// mass at which each rotor's loss is still survived).
TEST(VehicleCli, TheImportedX500FliesHealthyAndThroughACompleteLoss) {
  TempDir d("px4fly");
  const std::string vehicle = (d.path() / "x500.yaml").string();
  ASSERT_EQ(
      run_cli("vehicle from-px4 " + kParams + " --keys " + kKeys + " --out " + vehicle).exit_code,
      0);
  const auto healthy = fly(vehicle, "--set faults=[]", d, "healthy");
  EXPECT_EQ(healthy["status"], "completed");
  EXPECT_LT(healthy["position_rmse_m"].get<double>(), 0.05);
  const auto lost =
      fly(vehicle, "--set vehicle_overrides.mass_kg=1.7 --set faults.0.rotor=2", d, "lost");
  EXPECT_EQ(lost["status"], "completed");
  EXPECT_EQ(lost["detected_rotor"], 2);
  EXPECT_LT(lost["position_rmse_settled_m"].get<double>(), 0.3);
  EXPECT_LT(lost["max_altitude_loss_m"].get<double>(), 6.0);
}

}  // namespace
}  // namespace rotorftc
