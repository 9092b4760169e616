// The baseline controllers (pid, ndi) flown as users fly them, through run_scenario and the real
// metrics on the paper's helix, and the model-error keys (model_error.*): they change what the
// controller is built from and sees, never the plant.
//
// Targets (issue 10): the healthy helix in calm air within 10 cm RMSE and the 40% rotor-1 loss
// within 15 cm RMSE after the fault, for every controller; the hover speed of the S500 is
// sqrt(m g / 4 b) = 4408 rpm, the hexarotors' sqrt(m g / 6 b), the canted hexarotor's
// sqrt(m g / (6 b cos 15 deg)). The healthy helix is flown on every shipped vehicle by the
// baselines and by the paper's indi and ftc_indi.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/model_error.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/text/error.hpp"

namespace rotorftc::scenario {
namespace {

#ifdef ROTORFTC_SANITIZE
constexpr double kDuration = 20.0;
#else
constexpr double kDuration = 40.0;
#endif
const std::string kRoot = ROTORFTC_SOURCE_DIR;
const std::string kPaper = kRoot + "/scenarios/paper/";

/// Mean rotor speeds over the flight (control steps).
class RotorMean final : public sim::Observer {
 public:
  void on_step(const sim::StepContext& ctx) override {
    if (!ctx.control_step) return;
    if (sum.size() == 0) sum = RotorVector::Zero(ctx.state.rotor_speed_rpm.size());
    sum += ctx.state.rotor_speed_rpm;
    ++n;
  }
  RotorVector mean() const { return sum / std::max(n, 1.0); }
  RotorVector sum;
  double n = 0;
};

struct Flight {
  Metrics metrics;
  RotorVector mean_rpm;
  double hover_rpm = 0;
};

Flight fly(const std::string& file, std::vector<std::string> sets) {
  sets.push_back("duration_s=" + std::to_string(kDuration));
  sets.push_back("log.rate_hz=0");
  const Scenario s = load_scenario(kPaper + file, sets);
  RotorMean probe;
  RunOptions ro;
  ro.observer = &probe;
  Flight f;
  f.metrics = run_scenario(s, ro).metrics;
  f.mean_rpm = probe.mean();
  // Every rotor lifts b_i times the cosine of its tilt (its axis's -z component).
  const model::VehicleParams& v = s.vehicle;
  double lift = 0.0;
  for (int i = 0; i < v.n_rotors(); ++i) {
    const Vec3& a = v.rotors[static_cast<std::size_t>(i)].axis;
    lift += v.thrust_coeff(i) * -a.z() / a.norm();
  }
  f.hover_rpm = std::sqrt(v.mass_kg * v.gravity_mps2 / lift);
  return f;
}

using TypeVehicle = std::tuple<std::string, std::string>;
class BaselineHealthy : public ::testing::TestWithParam<TypeVehicle> {};

TEST_P(BaselineHealthy, HelixInCalmAirWithinTenCentimetresNearHoverSpeed) {
  const auto& [type, vehicle] = GetParam();
  const Flight f = fly("healthy.yaml", {"controller.type=" + type,
                                        "vehicle=" + kRoot + "/vehicles/" + vehicle + ".yaml"});
  ASSERT_EQ(f.metrics.status, "completed");
  EXPECT_LT(f.metrics.position_rmse_m, 0.10);
  // The helix needs about the weight (0.5 m/s^2 of turn is 0.1% more thrust): every rotor
  // near its hover speed on average.
  for (int i = 0; i < f.mean_rpm.size(); ++i)
    EXPECT_NEAR(f.mean_rpm[i], f.hover_rpm, 0.03 * f.hover_rpm);
}

INSTANTIATE_TEST_SUITE_P(Vehicles, BaselineHealthy,
                         ::testing::Combine(::testing::Values("pid", "ndi", "indi", "ftc_indi"),
                                            ::testing::Values("s500", "s500_x", "hexa_x",
                                                              "hexa_ppnnpn", "hexa_canted")),
                         [](const ::testing::TestParamInfo<TypeVehicle>& i) {
                           return std::get<0>(i.param) + "_" + std::get<1>(i.param);
                         });

class BaselineFault : public ::testing::TestWithParam<std::string> {};

TEST_P(BaselineFault, FortyPercentLossOnRotorOneWithinFifteenCentimetres) {
  const Flight f = fly("fault40.yaml", {"controller.type=" + GetParam()});
  ASSERT_EQ(f.metrics.status, "completed");
  EXPECT_LT(f.metrics.position_rmse_after_fault_m, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Types, BaselineFault, ::testing::Values("pid", "ndi"));

// ---------------------------------------------------------------------------------------------
// Model error.

TEST(ModelError, ControllerModelIsTheVehicleTimesTheScales) {
  model::VehicleParams v;
  v.rotors[1].thrust_coeff_N_per_rpm2 = 3e-7;  // one rotor with its own coefficients
  v.rotors[2].motor_bandwidth_radps = 40.0;
  ModelErrorParams e;
  e.inertia_scale = 0.5;
  e.mass_scale = 1.2;
  e.motor_bandwidth_scale = 2.0;
  e.thrust_coeff_scale = 0.8;
  e.torque_coeff_scale = 1.5;
  const model::VehicleParams m = controller_model(e, v);
  EXPECT_EQ(m.inertia_kgm2, 0.5 * v.inertia_kgm2);
  EXPECT_EQ(m.mass_kg, 1.2 * v.mass_kg);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(m.motor_bandwidth(i), 2.0 * v.motor_bandwidth(i));
    EXPECT_DOUBLE_EQ(m.thrust_coeff(i), 0.8 * v.thrust_coeff(i));
    EXPECT_DOUBLE_EQ(m.torque_coeff(i), 1.5 * v.torque_coeff(i));
  }
  // Everything else is the vehicle's.
  EXPECT_EQ(m.rotor_speed_max_rpm, v.rotor_speed_max_rpm);
  EXPECT_EQ(m.gravity_mps2, v.gravity_mps2);
  EXPECT_EQ(m.drag_translational_Nspm, v.drag_translational_Nspm);
}

// Per-rotor factors multiply the vehicle-wide ones for their rotor only, and a centre-of-mass
// offset c moves every rotor of the model by +c, so the modelled moment of rotor i is
// (r_i + c) x thrust_i: checked against the cross product by hand.
TEST(ModelError, PerRotorScalesAndTheCentreOfMassOffset) {
  model::VehicleParams v;
  v.rotors[1].thrust_coeff_N_per_rpm2 = 3e-7;
  ModelErrorParams e;
  e.thrust_coeff_scale = 0.8;
  e.rotors.resize(3);
  e.rotors[1].thrust_coeff_scale = 1.1;   // rotor 2: its own b
  e.rotors[2].thrust_coeff_scale = 0.95;  // rotor 3: inherits the vehicle's b
  e.rotors[2].torque_coeff_scale = 1.05;
  e.rotors[2].motor_bandwidth_scale = 0.5;
  e.com_offset_x_m = 0.004;
  e.com_offset_y_m = -0.006;
  e.com_offset_z_m = 0.002;
  EXPECT_FALSE(e.none());
  const model::VehicleParams m = controller_model(e, v);
  EXPECT_DOUBLE_EQ(m.thrust_coeff(0), 0.8 * v.thrust_coeff(0));
  EXPECT_DOUBLE_EQ(m.thrust_coeff(1), 0.8 * 1.1 * 3e-7);
  EXPECT_DOUBLE_EQ(m.thrust_coeff(2), 0.8 * 0.95 * v.thrust_coeff_N_per_rpm2);
  EXPECT_DOUBLE_EQ(m.torque_coeff(2), 1.05 * v.torque_coeff(2));
  EXPECT_DOUBLE_EQ(m.motor_bandwidth(2), 0.5 * v.motor_bandwidth(2));
  EXPECT_DOUBLE_EQ(m.thrust_coeff(3), 0.8 * v.thrust_coeff(3));  // no item: vehicle-wide only
  EXPECT_DOUBLE_EQ(m.motor_bandwidth(3), v.motor_bandwidth(3));
  const Vec3 c(0.004, -0.006, 0.002);
  for (int i = 0; i < 4; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(m.rotors[k].position_m, v.rotors[k].position_m + c) << i;
  }
  // Rotor 1 (right, +y 0.243 m) thrusting 1 N up (-z): the model's moment is
  // (r + c) x (0, 0, -1) = (-(r_y + c_y), r_x + c_x, 0).
  const Vec3 r1 = m.rotors[0].position_m;
  const Vec3 moment = r1.cross(Vec3(0, 0, -1));
  EXPECT_NEAR(moment.x(), -(0.243 - 0.006), 1e-15);
  EXPECT_NEAR(moment.y(), 0.004, 1e-15);
  EXPECT_TRUE(ModelErrorParams{}.none());
}

TEST(ModelError, MoreRotorItemsThanRotorsAreRefused) {
  try {
    (void)load_scenario(std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/paper/fault40.yaml",
                        {"model_error.rotors=[{}, {}, {}, {}, {thrust_coeff_scale: 1.1}]"});
    ADD_FAILURE() << "five items accepted for four rotors";
  } catch (const std::exception& ex) {
    const std::string what = ex.what();
    EXPECT_NE(what.find("model_error.rotors = 5 items"), std::string::npos) << what;
    EXPECT_NE(what.find("has 4 rotors"), std::string::npos) << what;
    EXPECT_NE(what.find("--set model_error.rotors="), std::string::npos) << what;
  }
}

/// Records what the plant does at every physics step and the commands it was given.
class PlantRecorder final : public sim::Observer {
 public:
  void on_step(const sim::StepContext& ctx) override {
    if (ctx.control_step) commands.push_back(ctx.input.rotor_cmd_rpm);
    model::PlantState s = ctx.state;
    states.push_back(model::pack(s));
  }
  std::vector<RotorVector> commands;
  std::vector<model::StateVector> states;
};

/// Plays recorded rotor commands back, one per control step.
class Playback final : public control::Controller {
 public:
  Playback(const std::vector<RotorVector>& cmds, double dt) : cmds_(cmds), dt_(dt) {}
  void reset(const control::ControllerObservation&) override { k_ = 0; }
  RotorVector update(const control::ControllerObservation&) override {
    return cmds_[std::min(k_++, cmds_.size() - 1)];
  }
  double dt_s() const override { return dt_; }
  int n_rotors() const override { return static_cast<int>(cmds_.front().size()); }
  Vec3 attitude_cmd_rad() const override { return Vec3::Zero(); }
  std::vector<std::string> telemetry_names() const override { return {}; }
  void write_telemetry(double*) const override {}

 private:
  const std::vector<RotorVector>& cmds_;
  double dt_;
  std::size_t k_ = 0;
};

const std::vector<std::string> kEveryError = {
    "model_error.inertia_scale=0.5",       "model_error.mass_scale=1.1",
    "model_error.motor_bandwidth_scale=2", "model_error.thrust_coeff_scale=0.9",
    "model_error.torque_coeff_scale=1.2",  "model_error.gyro_delay_steps=2"};

// Every key at once, mild enough that every controller still completes the faulty helix (an
// over-estimated motor bandwidth together with a gyro delay loses indi_mrac and ftc_indi:
// docs/baselines.md).
const std::vector<std::string> kCombinedError = {
    "model_error.inertia_scale=0.8",         "model_error.mass_scale=1.05",
    "model_error.motor_bandwidth_scale=0.8", "model_error.thrust_coeff_scale=0.95",
    "model_error.torque_coeff_scale=1.1",    "model_error.gyro_delay_steps=2"};

TEST(ModelError, PlantRespondsToIdenticalCommandsIdentically) {
  // Fly a faulty helix with every model error on, then play the commands the plant received
  // back, open loop, into the scenario without model error: if any key had touched the plant
  // (its inertia, mass, rotors) or its sensors' effect on it, the two state histories would
  // part. They must agree to the bit.
  for (const std::string type : {"indi_mrac", "ndi", "pid", "ftc_indi"}) {
    std::vector<std::string> sets = {"controller.type=" + type, "duration_s=12", "log.rate_hz=0"};
    std::vector<std::string> with_error = sets;
    with_error.insert(with_error.end(), kCombinedError.begin(), kCombinedError.end());
    const Scenario erroneous = load_scenario(kPaper + "fault40.yaml", with_error);
    const Scenario exact = load_scenario(kPaper + "fault40.yaml", sets);

    PlantRecorder closed;
    RunOptions ro;
    ro.observer = &closed;
    const RunOutput a = run_scenario(erroneous, ro);
    ASSERT_EQ(a.metrics.status, "completed") << type;

    PlantRecorder open;
    Playback playback(closed.commands, exact.controller.dt_s());
    RunOptions rb;
    rb.controller = &playback;
    rb.observer = &open;
    run_scenario(exact, rb);
    ASSERT_EQ(open.states.size(), closed.states.size()) << type;
    for (std::size_t k = 0; k < open.states.size(); ++k)
      ASSERT_EQ(open.states[k], closed.states[k]) << type << " at physics step " << k;

    // ... while the controller did fly differently: the model error reached it.
    PlantRecorder nominal;
    RunOptions rn;
    rn.observer = &nominal;
    run_scenario(exact, rn);
    double max_diff = 0;
    for (std::size_t k = 0; k < nominal.commands.size(); ++k)
      max_diff =
          std::max(max_diff, (nominal.commands[k] - closed.commands[k]).cwiseAbs().maxCoeff());
    EXPECT_GT(max_diff, 1.0) << type << ": the model error must change the commands (rpm)";
  }
}

/// A synthetic flight segment: off the reference, rotating, rates changing every step.
std::vector<control::ControllerObservation> observations() {
  std::vector<control::ControllerObservation> obs(40);
  for (std::size_t k = 0; k < obs.size(); ++k) {
    auto& o = obs[k];
    const double x = static_cast<double>(k);
    o.t_s = 0.002 * x;
    o.p_W_m = Vec3(0.1, -0.05, -2.0);
    o.v_W_mps = Vec3(0.2, 0.1, 0.0);
    o.euler_rad = Vec3(0.02, -0.01, 0.05);
    o.q_WB = Quat(Eigen::AngleAxisd(0.05, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.01, Vec3::UnitY()) *
                  Eigen::AngleAxisd(0.02, Vec3::UnitX()));
    o.gyro_B_radps = Vec3(0.3 * std::sin(0.3 * x), -0.2 * std::cos(0.2 * x), 0.1);
    o.accel_B_mps2 = Vec3(0.0, 0.0, -9.81);
    o.ref.p_W_m = Vec3(0.0, 0.0, -2.0);
    o.ref.v_W_mps = Vec3(0.5, 0.0, 0.0);
  }
  return obs;
}

/// The scenario's controller, reset at the first of `obs` with the rotors at hover speed.
std::unique_ptr<control::Controller> started_controller(
    const Scenario& s, const std::vector<control::ControllerObservation>& obs) {
  auto c = make_controller(s, s.vehicle);
  control::ControllerObservation start = obs.front();
  start.rotor_speed_rpm = model::Airframe(s.vehicle).hover_speed_rpm(s.vehicle.mass_kg * 9.81);
  start.has_rotor_speed = true;
  c->reset(start);
  return c;
}

std::vector<RotorVector> commands_of(const Scenario& s) {
  const auto obs = observations();
  auto c = started_controller(s, obs);
  std::vector<RotorVector> out;
  for (const auto& o : obs) out.push_back(c->update(o));
  return out;
}

TEST(ModelError, EveryKeyReachesEveryControllersModel) {
  // Identical observations, one key off its default: the commands change, because each key is
  // part of what every controller is built from. The exceptions are by design: pid has no
  // actuator model, so the motor bandwidth cannot reach it; the gyro delay is the IMU sensor
  // stage's (Flight.ControllerSeesTheGyroStageWithItsDelayNotTheTrueRates), so identical
  // observations stay identical.
  for (const auto& type : controller_type_names()) {
    const Scenario exact = default_scenario({"controller.type=" + type});
    const std::vector<RotorVector> base = commands_of(exact);
    for (const auto& key : kEveryError) {
      const Scenario s = default_scenario({"controller.type=" + type, key});
      const std::vector<RotorVector> c = commands_of(s);
      double diff = 0;
      for (std::size_t k = 0; k < c.size(); ++k)
        diff = std::max(diff, (c[k] - base[k]).cwiseAbs().maxCoeff());
      if ((type == "pid" && key.find("motor_bandwidth") != std::string::npos) ||
          key.find("gyro_delay") != std::string::npos)
        EXPECT_EQ(diff, 0.0) << type << " " << key;  // the delay is the IMU stage's, not the
                                                     // controller's (flight_test.cpp)
      else
        EXPECT_GT(diff, 1e-6) << type << " " << key;
    }
  }
}

TEST(Telemetry, EveryControllerWritesExactlyTheColumnsItNames) {
  // Every slot named is written with a finite number, nothing past them; names are unique; the
  // controllers with a position loop share their 13 leading columns, and those hold the
  // reference and the commands the controller reports elsewhere.
  const std::vector<std::string> leading = {
      "x_ref_m",     "y_ref_m",     "z_ref_m",     "phi_cmd_rad", "theta_cmd_rad",
      "psi_cmd_rad", "p_cmd_radps", "q_cmd_radps", "r_cmd_radps", "thrust_cmd_N",
      "mx_cmd_Nm",   "my_cmd_Nm",   "mz_cmd_Nm"};
  constexpr double kUnwritten = -123456.789;
  for (const auto& type : controller_type_names()) {
    const Scenario s = default_scenario({"controller.type=" + type});
    const auto obs = observations();
    auto c = started_controller(s, obs);
    for (const auto& o : obs) c->update(o);
    const std::vector<std::string> names = c->telemetry_names();
    ASSERT_FALSE(names.empty()) << type;
    std::vector<double> v(names.size() + 8, kUnwritten);
    c->write_telemetry(v.data());
    for (std::size_t i = 0; i < names.size(); ++i)
      EXPECT_TRUE(std::isfinite(v[i]) && v[i] != kUnwritten) << type << " " << names[i];
    for (std::size_t i = names.size(); i < v.size(); ++i) EXPECT_EQ(v[i], kUnwritten) << type;
    std::vector<std::string> sorted = names;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << type;
    if (type == "ftc_indi") continue;  // its own layout (docs/ftc.md)
    ASSERT_GE(names.size(), leading.size()) << type;
    EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 13), leading) << type;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(v[static_cast<std::size_t>(k)], obs.back().ref.p_W_m[k]) << type;
      EXPECT_EQ(v[static_cast<std::size_t>(3 + k)], c->attitude_cmd_rad()[k]) << type;
    }
  }
}

TEST(ModelError, KeysHaveNoErrorAsDefaultAndAreRangeChecked) {
  const Scenario s = default_scenario();
  EXPECT_TRUE(s.model_error.none());
  EXPECT_THROW(default_scenario({"model_error.inertia_scale=0"}), text::InputError);
  EXPECT_THROW(default_scenario({"model_error.gyro_delay_steps=-1"}), text::InputError);
  EXPECT_THROW(default_scenario({"model_error.gyro_delay_steps=1.5"}), text::InputError);
  EXPECT_THROW(default_scenario({"model_error.gyro_delay_steps=21"}), text::InputError);
}

}  // namespace
}  // namespace rotorftc::scenario
