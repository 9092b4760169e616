#include "rotorftc/scenario/keys.hpp"

#include <cmath>
#include <sstream>

#include "rotorftc/io/error.hpp"
#include "rotorftc/io/text_file.hpp"
#include "rotorftc/io/yaml_util.hpp"

namespace rotorftc::scenario {

std::string Origin::where() const { return line > 0 ? file + ":" + std::to_string(line) : file; }

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

[[noreturn]] void fail(const Origin& o, const std::string& key, const YAML::Node& n,
                       const std::string& expected) {
  throw io::InputError(o.where() + ": " + key + " = " + io::describe(n) + ": expected " + expected);
}

double in_range(const KeySpec& k, const std::string& key, const YAML::Node& n, const Origin& o,
                double v) {
  const bool lo_ok = k.lo_open ? v > k.lo : v >= k.lo;
  const bool hi_ok = k.hi_open ? v < k.hi : v <= k.hi;
  if (!lo_ok || !hi_ok || std::isnan(v)) {
    std::string unit = k.unit.empty() ? "" : " " + k.unit;
    fail(o, key, n, "a value in " + k.range_text() + unit);
  }
  return v;
}

double read_number(const KeySpec& k, const std::string& key, const YAML::Node& n, const Origin& o) {
  if (!n.IsScalar()) fail(o, key, n, "a number in " + k.range_text());
  const std::string& s = n.Scalar();
  double v = 0.0;
  if (s == ".inf" || s == "inf") v = kInf;
  else if (s == "-.inf" || s == "-inf") v = -kInf;
  else if (!io::parse_finite_double(s, &v)) fail(o, key, n, "a number in " + k.range_text());
  return in_range(k, key, n, o, v);
}

YAML::Node num_node(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(v);
}

YAML::Node vec_node(const Vec3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int i = 0; i < 3; ++i) n.push_back(v[i]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

using Accessor = std::function<double&(Scenario&, int)>;
using VecAccessor = std::function<Vec3&(Scenario&, int)>;

struct Builder {
  std::vector<KeySpec> keys;

  KeySpec& number(std::string path, std::string unit, double lo, double hi, std::string desc,
                  Accessor acc, bool lo_open = false, bool hi_open = false) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kNumber;
    k.unit = std::move(unit);
    k.lo = lo;
    k.hi = hi;
    k.lo_open = lo_open;
    k.hi_open = hi_open;
    k.description = std::move(desc);
    const KeySpec copy = k;
    k.set = [acc, copy](Scenario& s, int i, const YAML::Node& n, const Origin& o) {
      acc(s, i) = read_number(copy, copy.path, n, o);
    };
    k.get = [acc](const Scenario& s, int i) { return num_node(acc(const_cast<Scenario&>(s), i)); };
    keys.push_back(std::move(k));
    return keys.back();
  }

  KeySpec& integer(std::string path, std::string unit, double lo, double hi, std::string desc,
                   std::function<void(Scenario&, int, long)> set,
                   std::function<long(const Scenario&, int)> get) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kInteger;
    k.unit = std::move(unit);
    k.lo = lo;
    k.hi = hi;
    k.description = std::move(desc);
    const KeySpec copy = k;
    k.set = [set, copy](Scenario& s, int i, const YAML::Node& n, const Origin& o) {
      const double v = read_number(copy, copy.path, n, o);
      if (v != std::floor(v)) fail(o, copy.path, n, "an integer in " + copy.range_text());
      set(s, i, static_cast<long>(v));
    };
    k.get = [get](const Scenario& s, int i) { return YAML::Node(get(s, i)); };
    keys.push_back(std::move(k));
    return keys.back();
  }

  KeySpec& boolean(std::string path, std::string desc, std::function<bool&(Scenario&, int)> acc) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kBool;
    k.description = std::move(desc);
    const std::string key = k.path;
    k.set = [acc, key](Scenario& s, int i, const YAML::Node& n, const Origin& o) {
      if (n.IsScalar()) {
        const std::string& v = n.Scalar();
        if (v == "true" || v == "false") {
          acc(s, i) = v == "true";
          return;
        }
      }
      fail(o, key, n, "true or false");
    };
    k.get = [acc](const Scenario& s, int i) { return YAML::Node(acc(const_cast<Scenario&>(s), i)); };
    keys.push_back(std::move(k));
    return keys.back();
  }

  KeySpec& string(std::string path, std::string desc, std::function<std::string&(Scenario&)> acc) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kString;
    k.description = std::move(desc);
    const std::string key = k.path;
    k.set = [acc, key](Scenario& s, int, const YAML::Node& n, const Origin& o) {
      if (!n.IsScalar()) fail(o, key, n, "a string");
      acc(s) = n.Scalar();
    };
    k.get = [acc](const Scenario& s, int) { return YAML::Node(acc(const_cast<Scenario&>(s))); };
    keys.push_back(std::move(k));
    return keys.back();
  }

  KeySpec& vec3(std::string path, std::string unit, double lo, double hi, std::string desc,
                VecAccessor acc, bool lo_open = false) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kVec3;
    k.unit = std::move(unit);
    k.lo = lo;
    k.hi = hi;
    k.lo_open = lo_open;
    k.description = std::move(desc);
    const KeySpec copy = k;
    k.set = [acc, copy](Scenario& s, int i, const YAML::Node& n, const Origin& o) {
      if (!n.IsSequence() || n.size() != 3)
        fail(o, copy.path, n, "a list of 3 numbers [a, b, c], each in " + copy.range_text());
      Vec3 v;
      for (std::size_t j = 0; j < 3; ++j)
        v[static_cast<int>(j)] = read_number(copy, copy.path + "[" + std::to_string(j) + "]", n[j], o);
      acc(s, i) = v;
    };
    k.get = [acc](const Scenario& s, int i) { return vec_node(acc(const_cast<Scenario&>(s), i)); };
    keys.push_back(std::move(k));
    return keys.back();
  }

  template <class E>
  KeySpec& enumeration(std::string path, std::string desc,
                       std::vector<std::pair<std::string, E>> names,
                       std::function<E&(Scenario&, int)> acc) {
    KeySpec k;
    k.path = std::move(path);
    k.type = KeyType::kEnum;
    for (const auto& [n, e] : names) k.choices.push_back(n);
    k.description = std::move(desc);
    const KeySpec copy = k;
    k.set = [acc, names, copy](Scenario& s, int i, const YAML::Node& n, const Origin& o) {
      if (n.IsScalar())
        for (const auto& [name, e] : names)
          if (n.Scalar() == name) {
            acc(s, i) = e;
            return;
          }
      fail(o, copy.path, n, "one of " + copy.range_text());
    };
    k.get = [acc, names](const Scenario& s, int i) {
      const E v = acc(const_cast<Scenario&>(s), i);
      for (const auto& [name, e] : names)
        if (e == v) return YAML::Node(name);
      return YAML::Node("?");
    };
    keys.push_back(std::move(k));
    return keys.back();
  }
};

#define ACC(expr) [](Scenario & s, [[maybe_unused]] int i) -> auto& { return expr; }

std::vector<KeySpec> build_keys() {
  Builder b;
  // --- identity and run
  b.string("name", "scenario name (titles, summaries)", [](Scenario& s) -> std::string& { return s.name; });
  b.string("description", "free text", [](Scenario& s) -> std::string& { return s.description; });
  b.string("vehicle", "vehicle file, relative to the scenario file; empty = built-in S500",
           [](Scenario& s) -> std::string& { return s.vehicle_file; });
  b.integer("seed", "", 0, 1e15, "master seed of turbulence and sensor noise",
            [](Scenario& s, int, long v) { s.seed = static_cast<std::uint64_t>(v); },
            [](const Scenario& s, int) { return static_cast<long>(s.seed); });
  b.number("duration_s", "s", 0, 1e6, "flight duration", ACC(s.duration_s), true);
  b.number("sim.dt_s", "s", 1e-6, 0.1, "physics step", ACC(s.dt_s));
  b.enumeration<sim::Integrator>("sim.integrator", "fixed-step integrator",
                                 {{"rk4", sim::Integrator::kRk4}, {"euler", sim::Integrator::kEuler}},
                                 ACC(s.integrator));
  b.number("sim.crash_altitude_m", "m", -kInf, 1e6,
           "the run stops as crashed when the altitude -z drops below this (-inf: no ground)",
           ACC(s.crash_altitude_m));
  b.number("uncertainty.mass_scale", "", 0.1, 10, "true mass / the controller's model mass",
           ACC(s.mass_scale));
  b.number("uncertainty.inertia_scale", "", 0.1, 10,
           "true inertia / the controller's model inertia (all three axes)", ACC(s.inertia_scale));
  b.vec3("initial.offset_m", "m", -1e3, 1e3, "initial position minus the trajectory's start (NED)",
         ACC(s.initial_offset_m));
  b.boolean("sensors.measured_rotor_speed",
            "the controller reads the true rotor speeds (ESC telemetry) instead of its actuator model",
            ACC(s.measured_rotor_speed));
  b.number("sensors.gyro.noise_density_radps_rthz", "rad/s/sqrt(Hz)", 0, 10,
           "gyro white noise density (sigma per sample = density / sqrt(dt))",
           ACC(s.imu.gyro_noise_density_radps_rthz));
  b.vec3("sensors.gyro.bias_radps", "rad/s", -10, 10, "constant gyro bias", ACC(s.imu.gyro_bias_radps));
  b.number("sensors.accel.noise_density_mps2_rthz", "m/s^2/sqrt(Hz)", 0, 10,
           "accelerometer white noise density", ACC(s.imu.accel_noise_density_mps2_rthz));
  b.vec3("sensors.accel.bias_mps2", "m/s^2", -10, 10, "constant accelerometer bias",
         ACC(s.imu.accel_bias_mps2));
  b.number("log.rate_hz", "Hz", 0, 1e6, "log rows per second; 0 = no log (metrics only)",
           ACC(s.log_rate_hz));
  b.number("metrics.recovery_band_m", "m", 0, 1e3,
           "recovered once the windowed RMS position error stays below this band", ACC(s.metrics.recovery_band_m), true);
  b.number("metrics.recovery_window_s", "s", 0, 100,
           "recovery is judged on the RMS position error over this sliding window (0: instantaneous)",
           ACC(s.metrics.recovery_window_s));
  b.number("metrics.settle_time_s", "s", 0, 1e6, "position_rmse_m ignores the first settle_time_s",
           ACC(s.metrics.settle_time_s));

  // --- wind
  b.vec3("wind.mean_mps", "m/s", -100, 100, "constant mean wind, NED (the air's velocity)",
         ACC(s.wind.mean_W_mps));
  b.boolean("wind.dryden.enabled", "Dryden turbulence on", ACC(s.wind.dryden.enabled));
  b.number("wind.dryden.w20_mps", "m/s", 0, 100, "wind speed at 20 ft: low-altitude intensity (sigma_w = 0.1 W20)",
           ACC(s.wind.dryden.w20_mps));
  b.number("wind.dryden.prob_exceedance", "", 0, 1, "high-altitude intensity table row",
           ACC(s.wind.dryden.prob_exceedance), true, true);
  b.number("wind.dryden.scale_length_high_m", "m", 0, 1e5, "scale length above 2000 ft",
           ACC(s.wind.dryden.scale_length_high_m), true);
  b.number("wind.dryden.min_airspeed_mps", "m/s", 0, 100, "floor on the airspeed V in the shaping filters",
           ACC(s.wind.dryden.min_airspeed_mps), true);
  b.number("wind.dryden.sample_rate_hz", "Hz", 0, 1e6, "turbulence update rate (held in between)",
           ACC(s.wind.dryden.sample_rate_hz), true);
  b.number("wind.dryden.ground_altitude_m", "m", -1e4, 1e5, "height of the NED origin above ground",
           ACC(s.wind.dryden.ground_altitude_m));

  // --- trajectory
  b.enumeration<TrajectoryType>("trajectory.type", "reference trajectory",
                                {{"helix", TrajectoryType::kHelix}, {"hover", TrajectoryType::kHover},
                                 {"waypoints", TrajectoryType::kWaypoints}},
                                ACC(s.trajectory.type));
  b.vec3("trajectory.helix.centre_m", "m", -1e4, 1e4, "helix axis point at the start altitude (NED)",
         ACC(s.trajectory.helix.centre_W_m));
  b.number("trajectory.helix.radius_m", "m", 0, 1e3, "helix radius", ACC(s.trajectory.helix.radius_m));
  b.number("trajectory.helix.angular_rate_radps", "rad/s", -10, 10,
           "angular rate about +z (down): positive is clockwise seen from above",
           ACC(s.trajectory.helix.angular_rate_radps));
  b.number("trajectory.helix.climb_rate_mps", "m/s", -20, 20, "climb rate, positive up",
           ACC(s.trajectory.helix.climb_rate_mps));
  b.number("trajectory.helix.start_angle_rad", "rad", -10, 10, "angle of the start point on the circle",
           ACC(s.trajectory.helix.start_angle_rad));
  b.number("trajectory.helix.t_start_s", "s", 0, 1e6, "hold the start point at rest until this time",
           ACC(s.trajectory.helix.t_start_s));
  b.number("trajectory.helix.ramp_s", "s", 0, 1e3, "smooth ramp-up of the rates (quintic)",
           ACC(s.trajectory.helix.ramp_s));
  b.enumeration<control::YawMode>("trajectory.helix.yaw_mode", "heading reference",
                                  {{"constant", control::YawMode::kConstant},
                                   {"tangent", control::YawMode::kTangent}},
                                  ACC(s.trajectory.helix.yaw_mode));
  b.number("trajectory.helix.yaw_rad", "rad", -10, 10, "constant heading (tangent: offset)",
           ACC(s.trajectory.helix.yaw_rad));
  b.vec3("trajectory.hover.position_m", "m", -1e4, 1e4, "hover point (NED)", ACC(s.trajectory.hover.p_W_m));
  b.number("trajectory.hover.yaw_rad", "rad", -10, 10, "hover heading", ACC(s.trajectory.hover.yaw_rad));
  b.number("trajectory.waypoints.cruise_speed_mps", "m/s", 0, 100, "peak speed of each segment",
           ACC(s.trajectory.waypoints.cruise_speed_mps), true);
  b.number("trajectory.waypoints.yaw_rate_max_radps", "rad/s", 0, 10, "peak yaw rate of each segment",
           ACC(s.trajectory.waypoints.yaw_rate_max_radps), true);
  b.number("trajectory.waypoints.min_segment_s", "s", 0, 1e3, "shortest segment duration",
           ACC(s.trajectory.waypoints.min_segment_s), true);
  b.number("trajectory.waypoints.t_start_s", "s", 0, 1e6, "hold the first waypoint until this time",
           ACC(s.trajectory.waypoints.t_start_s));
  b.vec3("trajectory.waypoints.points[].position_m", "m", -1e4, 1e4, "waypoint position (NED)",
         ACC(s.trajectory.waypoints.waypoints[i].p_W_m));
  b.number("trajectory.waypoints.points[].yaw_rad", "rad", -10, 10, "heading at the waypoint",
           ACC(s.trajectory.waypoints.waypoints[i].yaw_rad));

  // --- faults
  b.integer("faults[].rotor", "", 1, 4, "rotor: 1 right, 2 left, 3 front, 4 rear",
            [](Scenario& s, int i, long v) { s.faults[i].rotor = static_cast<int>(v) - 1; },
            [](const Scenario& s, int i) { return static_cast<long>(s.faults[i].rotor + 1); });
  b.enumeration<model::FaultKind>("faults[].type", "step (Eq. 12), linear ramp, or intermittent on/off",
                                  {{"step", model::FaultKind::kStep}, {"ramp", model::FaultKind::kRamp},
                                   {"intermittent", model::FaultKind::kIntermittent}},
                                  ACC(s.faults[i].kind));
  b.number("faults[].loss", "", 0, 1, "loss of effectiveness f (thrust and torque), 1 = rotor lost",
           ACC(s.faults[i].loss));
  b.number("faults[].t_start_s", "s", 0, 1e6, "onset time t_f", ACC(s.faults[i].t_start_s));
  b.number("faults[].t_end_s", "s", 0, kInf, "the fault clears at this time (.inf: never)",
           ACC(s.faults[i].t_end_s), true);
  b.number("faults[].loss_start", "", 0, 1, "ramp: loss at t_start_s", ACC(s.faults[i].loss_start));
  b.number("faults[].ramp_s", "s", 0, 1e6, "ramp: duration from loss_start to loss", ACC(s.faults[i].ramp_s));
  b.number("faults[].period_s", "s", 0, 1e6, "intermittent: period", ACC(s.faults[i].period_s), true);
  b.number("faults[].duty", "", 0, 1, "intermittent: fraction of each period the fault is on",
           ACC(s.faults[i].duty), true);

  // --- controller
  auto& C = b;
  C.number("controller.rate_hz", "Hz", 1, 1e5, "rate of every controller loop (1 / (rate dt) must be an integer)",
           ACC(s.controller.rate_hz));
  C.vec3("controller.position.kp_1ps2", "1/s^2", 0, 1e4, "position PID Kp per axis (NED x, y, z; Eq. 26)",
         ACC(s.controller.position.kp_1ps2));
  C.vec3("controller.position.ki_1ps3", "1/s^3", 0, 1e4, "position PID Ki", ACC(s.controller.position.ki_1ps3));
  C.vec3("controller.position.kd_1ps", "1/s", 0, 1e4, "position PID Kd (on the measurement)",
         ACC(s.controller.position.kd_1ps));
  C.vec3("controller.position.integral_limit_mps2", "m/s^2", 0, 1e3, "limit of |Ki int(e)| per axis",
         ACC(s.controller.position.integral_limit_mps2));
  C.enumeration<control::AntiWindup>("controller.position.anti_windup", "integral anti-windup (Fig. 5)",
                                     {{"none", control::AntiWindup::kNone},
                                      {"conditional", control::AntiWindup::kConditional},
                                      {"back_calculation", control::AntiWindup::kBackCalculation}},
                                     ACC(s.controller.position.anti_windup));
  C.number("controller.position.back_calculation_gain_1ps", "1/s", 0, 1e4, "back-calculation gain k_aw",
           ACC(s.controller.position.back_calculation_gain_1ps));
  C.boolean("controller.position.velocity_feedforward", "Kd acts on v_ref - v (else on -v only)",
            ACC(s.controller.position.velocity_feedforward));
  C.boolean("controller.position.drag_feedforward", "add the model's drag (k/m) v to a_d",
            ACC(s.controller.position.drag_feedforward));
  C.number("controller.position.tilt_max_rad", "rad", 0, 1.5, "tilt limit of the thrust vector",
           ACC(s.controller.position.tilt_max_rad), true);
  C.number("controller.position.thrust_min_N", "N", 0, 1e3, "lower thrust limit", ACC(s.controller.position.thrust_min_N), true);
  C.number("controller.position.thrust_max_fraction", "", 0, 1, "upper thrust limit, fraction of Eq. 9",
           ACC(s.controller.position.thrust_max_fraction), true);
  C.number("controller.position.min_vertical_accel_mps2", "m/s^2", 0, 100,
           "the thrust's vertical part never asks for less than this (g - zdd)",
           ACC(s.controller.position.min_vertical_accel_mps2));
  C.number("controller.position.horizontal_priority_accel_mps2", "m/s^2", 0, 100,
           "under the thrust limit, this much horizontal acceleration keeps priority over the vertical demand",
           ACC(s.controller.position.horizontal_priority_accel_mps2));
  C.vec3("controller.attitude.gain_1ps", "1/s", 0, 1e3, "Euler-angle P gains (roll, pitch, yaw)",
         ACC(s.controller.attitude.gain_1ps));
  C.vec3("controller.attitude.rate_limit_radps", "rad/s", 0, 100, "body-rate command limits",
         ACC(s.controller.attitude.rate_limit_radps), true);
  C.boolean("controller.attitude.euler_rate_feedforward", "add the commanded Euler rates",
            ACC(s.controller.attitude.euler_rate_feedforward));
  C.enumeration<control::IndiFeedback>("controller.indi.feedback",
                                       "U_fb in Eq. 18: previous commanded moment (paper) or filtered actuator moment (Smeur et al.)",
                                       {{"commanded_moment", control::IndiFeedback::kCommandedMoment},
                                        {"filtered_actuator", control::IndiFeedback::kFilteredActuator}},
                                       ACC(s.controller.indi.feedback));
  C.number("controller.indi.filter.natural_freq_radps", "rad/s", 0, 1e4, "omega_n of C(s) (Eq. 17)",
           ACC(s.controller.indi.filter.natural_freq_radps), true);
  C.number("controller.indi.filter.damping", "", 0, 10, "zeta of C(s) (Eq. 17)",
           ACC(s.controller.indi.filter.damping), true);
  C.boolean("controller.indi.use_measured_rotor_speed",
            "filtered_actuator: use measured rotor speeds when sensors.measured_rotor_speed is on",
            ACC(s.controller.indi.use_measured_rotor_speed));
  C.boolean("controller.mrac.enabled", "robust MRAC on (false: INDI alone, v = A_m x + k_g R)",
            ACC(s.controller.mrac.enabled));
  C.enumeration<control::OmegaMode>("controller.mrac.omega_mode", "omega estimate: the paper's scalar or per axis",
                                    {{"scalar", control::OmegaMode::kScalar},
                                     {"per_axis", control::OmegaMode::kPerAxis}},
                                    ACC(s.controller.mrac.omega_mode));
  C.vec3("controller.mrac.reference_poles_radps", "rad/s", 0, 1e3, "a in A_m = -diag(a) (Eq. 20)",
         ACC(s.controller.mrac.reference_poles_radps), true);
  C.vec3("controller.mrac.lyapunov_q", "", 0, 1e6, "Q = diag(q) in A_m^T P + P A_m = -Q",
         ACC(s.controller.mrac.lyapunov_q), true);
  C.number("controller.mrac.gamma_theta", "", 0, 1e7, "adaptation gain of theta_hat (Eq. 23)",
           ACC(s.controller.mrac.gamma_theta));
  C.number("controller.mrac.gamma_sigma", "", 0, 1e7, "adaptation gain of sigma_hat", ACC(s.controller.mrac.gamma_sigma));
  C.number("controller.mrac.gamma_omega", "", 0, 1e7, "adaptation gain of omega_hat", ACC(s.controller.mrac.gamma_omega));
  C.number("controller.mrac.theta_max_1ps", "1/s^2", 0, 1e6, "projection bound of theta_hat",
           ACC(s.controller.mrac.theta_max_1ps), true);
  C.number("controller.mrac.sigma_max_radps2", "rad/s^2", 0, 1e6, "projection bound of sigma_hat",
           ACC(s.controller.mrac.sigma_max_radps2), true);
  C.number("controller.mrac.omega_min", "", 0, 1e3, "omega_L", ACC(s.controller.mrac.omega_min), true);
  C.number("controller.mrac.omega_max", "", 0, 1e3, "omega_U", ACC(s.controller.mrac.omega_max), true);
  C.number("controller.mrac.omega_init", "", 0, 1e3, "initial omega_hat", ACC(s.controller.mrac.omega_init), true);
  C.number("controller.mrac.projection_tolerance", "", 0, 1e3, "epsilon of Eq. 24",
           ACC(s.controller.mrac.projection_tolerance), true);
  C.enumeration<control::AllocationMode>("controller.allocation.mode",
                                         "what gives way when the rotors saturate: clamp each rotor (the paper), "
                                         "thrust last, or yaw last",
                                         {{"clamp", control::AllocationMode::kClamp},
                                          {"thrust_last", control::AllocationMode::kThrustLast},
                                          {"yaw_last", control::AllocationMode::kYawLast}},
                                         ACC(s.controller.allocation.mode));
  C.number("controller.allocation.yaw_error_budget_rad", "rad", 0, 3.2,
           "yaw_last: yaw error at which yaw takes full priority again",
           ACC(s.controller.allocation.yaw_error_budget_rad), true);
  C.boolean("controller.thrust_limit_from_allocation",
            "the thrust that fits with the last moments limits the next step's thrust",
            ACC(s.controller.thrust_limit_from_allocation));
  C.number("controller.thrust_available_filter_s", "s", 0, 10,
           "low-pass time constant of the available-thrust estimate fed to the position loop",
           ACC(s.controller.thrust_available_filter_s));
  return b.keys;
}

}  // namespace

std::string KeySpec::type_text() const {
  switch (type) {
    case KeyType::kNumber: return "number";
    case KeyType::kInteger: return "integer";
    case KeyType::kBool: return "bool";
    case KeyType::kString: return "string";
    case KeyType::kVec3: return "[x, y, z]";
    case KeyType::kEnum: return "enum";
  }
  return "?";
}

std::string KeySpec::range_text() const {
  if (type == KeyType::kEnum) {
    std::string s;
    for (const auto& c : choices) s += (s.empty() ? "" : ", ") + c;
    return s;
  }
  if (type == KeyType::kBool) return "true, false";
  if (type == KeyType::kString) return "";
  return std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
}

std::string KeySpec::default_text() const {
  const Scenario def;
  Scenario s = def;
  int index = -1;
  if (is_list_item()) {
    // Defaults of list items: a default-constructed item.
    s.faults.assign(1, model::FaultEvent{});
    s.trajectory.waypoints.waypoints.assign(1, control::Waypoint{});
    index = 0;
  }
  YAML::Emitter e;
  e << YAML::Flow << get(s, index);
  return e.c_str();
}

const std::vector<KeySpec>& scenario_keys() {
  static const std::vector<KeySpec> keys = build_keys();
  return keys;
}

const std::vector<ListSpec>& scenario_lists() {
  static const std::vector<ListSpec> lists = {
      {"faults", "rotor faults; each item takes the faults[] keys; default: none"},
      {"trajectory.waypoints.points", "waypoints; each item takes the points[] keys; default: none"},
  };
  return lists;
}

const KeySpec* find_key(const std::string& path, int* index) {
  *index = -1;
  for (const auto& k : scenario_keys()) {
    if (!k.is_list_item()) {
      if (k.path == path) return &k;
      continue;
    }
    // "faults[].loss" matches "faults.3.loss".
    const auto br = k.path.find("[]");
    const std::string prefix = k.path.substr(0, br) + ".";
    const std::string suffix = k.path.substr(br + 2);
    if (path.rfind(prefix, 0) != 0 || path.size() <= prefix.size() + suffix.size()) continue;
    if (path.compare(path.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string idx = path.substr(prefix.size(), path.size() - prefix.size() - suffix.size());
    if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos || idx.size() > 4) continue;
    *index = std::stoi(idx);
    return &k;
  }
  return nullptr;
}

}  // namespace rotorftc::scenario
