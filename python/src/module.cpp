// The C++ half of the Python module `rotorftc` (python/rotorftc/__init__.py is the other half):
// scenarios, run_scenario (with a built-in or a Python controller), the key schema, a
// step-by-step Simulation and a threaded BatchSimulation. docs/python.md.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <cstring>
#include <exception>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "inner_loops.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/campaign/executor.hpp"
#include "rotorftc/campaign/parallel.hpp"
#include "rotorftc/campaign/work_pool.hpp"
#include "rotorftc/campaign/sampler.hpp"
#include "rotorftc/io/output_dir.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/report/log_table.hpp"
#include "rotorftc/scenario/controllers.hpp"
#include "rotorftc/scenario/keys.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/flight.hpp"
#include "rotorftc/scenario/reference.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/text/error.hpp"
#include "rotorftc/text/format.hpp"
#include "rotorftc/text/text_file.hpp"

namespace py = pybind11;

namespace rotorftc::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array vec_array(const double* data, py::ssize_t n) {
  Array a(n);
  std::memcpy(a.mutable_data(), data, static_cast<std::size_t>(n) * sizeof(double));
  return a;
}
Array vec3(const Vec3& v) { return vec_array(v.data(), 3); }
Array rotor_array(const RotorVector& v) { return vec_array(v.data(), v.size()); }
Array quat_wxyz(const Quat& q) {
  const double d[4] = {q.w(), q.x(), q.y(), q.z()};
  return vec_array(d, 4);
}

/// A Python sequence of numbers -> rotor vector of exactly n entries (ValueError otherwise).
RotorVector to_rotor_vector(const py::handle& h, int n, const char* what) {
  const Array a = Array::ensure(h);
  if (!a || a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) +
                          " rotor speed commands (rpm), one per rotor");
  RotorVector v(n);
  for (int i = 0; i < n; ++i) v[i] = a.data()[i];
  return v;
}

// ------------------------------------------------------------------------------------------
// Scenario helpers

scenario::Scenario load(const std::string& path, const std::vector<std::string>& overrides) {
  return path.empty() ? scenario::default_scenario(overrides)
                      : scenario::load_scenario(path, overrides);
}

py::dict vehicle_info(const scenario::Scenario& s) {
  // The controller's model of the vehicle (the scenario's vehicle, before model_error.*).
  const model::Airframe af(s.vehicle);
  const auto& B = af.B();
  Array b({static_cast<py::ssize_t>(4), static_cast<py::ssize_t>(B.cols())});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < B.cols(); ++c) b.mutable_at(r, c) = B(r, c);
  py::dict d;
  d["name"] = s.vehicle.name;
  d["n_rotors"] = af.n_rotors();
  d["mass_kg"] = s.vehicle.mass_kg;
  d["gravity_mps2"] = s.vehicle.gravity_mps2;
  d["inertia_kgm2"] = vec3(s.vehicle.inertia_kgm2);
  d["effectiveness_matrix"] = b;
  d["speed_min_rpm"] = rotor_array(af.speed_min_rpm());
  d["speed_max_rpm"] = rotor_array(af.speed_max_rpm());
  d["spin"] = rotor_array(af.spin());
  d["hover_speed_rpm"] =
      rotor_array(af.hover_speed_rpm(s.vehicle.mass_kg * s.vehicle.gravity_mps2));
  return d;
}

py::list key_table() {
  py::list out;
  const scenario::Scenario def;
  for (const auto& l : scenario::scenario_keys().lists) {
    py::dict d;
    d["key"] = l.path;
    d["type"] = "list";
    d["unit"] = "";
    d["default"] = std::to_string(l.size(def)) + " items";
    d["range"] = "at most " + std::to_string(l.max_items) + " items";
    d["doc"] = l.doc;
    out.append(d);
  }
  for (const auto& k : scenario::scenario_keys().fields) {
    py::dict d;
    d["key"] = k.path;
    d["type"] = k.type_text();
    d["unit"] = k.unit;
    d["default"] = scenario::default_text(k);
    d["range"] = k.range_text();
    d["doc"] = k.doc;
    d["choices"] = k.choices;
    out.append(d);
  }
  return out;
}

// ------------------------------------------------------------------------------------------
// A controller written in Python, flown by run_scenario like a built-in one.

py::dict controller_obs(const control::ControllerObservation& o) {
  py::dict d;
  d["t_s"] = o.t_s;
  d["position_m"] = vec3(o.p_W_m);
  d["velocity_mps"] = vec3(o.v_W_mps);
  d["quaternion_wxyz"] = quat_wxyz(o.q_WB);
  d["euler_rad"] = vec3(o.euler_rad);
  d["gyro_radps"] = vec3(o.gyro_B_radps);
  d["accel_mps2"] = vec3(o.accel_B_mps2);
  if (o.has_rotor_speed)
    d["rotor_speed_rpm"] = rotor_array(o.rotor_speed_rpm);
  else
    d["rotor_speed_rpm"] = py::none();
  d["ref_position_m"] = vec3(o.ref.p_W_m);
  d["ref_velocity_mps"] = vec3(o.ref.v_W_mps);
  d["ref_acceleration_mps2"] = vec3(o.ref.a_W_mps2);
  d["ref_yaw_rad"] = o.ref.yaw_rad;
  d["ref_yaw_rate_radps"] = o.ref.yaw_rate_radps;
  return d;
}

class PyController final : public control::Controller {
 public:
  PyController(py::object obj, double dt_s, int n_rotors)
      : obj_(std::move(obj)), dt_s_(dt_s), n_(n_rotors) {
    has_update_ = py::hasattr(obj_, "update");
    has_reset_ = py::hasattr(obj_, "reset");
    if (!has_update_ && !PyCallable_Check(obj_.ptr()))
      throw py::type_error(
          "controller: expected a callable obs -> rotor commands, or an object with update(obs) "
          "(and optionally reset(obs))");
  }
  void reset(const control::ControllerObservation& obs) override {
    if (has_reset_) obj_.attr("reset")(controller_obs(obs));
  }
  // Exceptions raised in Python propagate out of run_scenario (nothing is left half-done).
  RotorVector update(const control::ControllerObservation& obs) override {
    const py::object r =
        has_update_ ? obj_.attr("update")(controller_obs(obs)) : obj_(controller_obs(obs));
    return to_rotor_vector(r, n_, "controller");
  }
  double dt_s() const override { return dt_s_; }
  int n_rotors() const override { return n_; }
  Vec3 attitude_cmd_rad() const override {
    return Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  std::vector<std::string> telemetry_names() const override { return {}; }
  void write_telemetry(double*) const override {}

 private:
  py::object obj_;
  double dt_s_;
  int n_;
  bool has_update_ = false, has_reset_ = false;
};

py::dict run(const scenario::Scenario& s, const std::string& log_path, py::object controller) {
  scenario::RunOptions opt;
  opt.log_path = log_path;
  scenario::RunOutput out;
  if (controller.is_none()) {
    py::gil_scoped_release release;
    out = scenario::run_scenario(s, opt);
  } else {
    PyController c(controller, 1.0 / s.controller.rate_hz, s.vehicle.n_rotors());
    opt.controller = &c;
    out = scenario::run_scenario(s, opt);
  }
  const model::Airframe af(scenario::true_vehicle(s));
  py::dict d;
  d["status"] = std::string(sim::to_string(out.result.status));
  d["end_time_s"] = out.result.end_time_s;
  d["steps"] = out.result.steps;
  d["message"] = out.result.message;
  d["metrics_json"] = scenario::metrics_json(out.metrics, s.name, af);
  py::list events;
  for (const auto& e : out.events) events.append(py::make_tuple(e.t_s, e.kind, e.detail));
  d["events"] = events;
  return d;
}

/// log.csv as column name -> array (std::from_chars reads back exactly what CsvLog wrote).
py::dict read_log(const std::string& path) {
  const report::LogTable t = report::LogTable::read_csv(path);
  py::dict d;
  for (const auto& name : t.names()) {
    const std::vector<double>& c = *t.column(name);
    d[py::str(name)] = vec_array(c.data(), static_cast<py::ssize_t>(c.size()));
  }
  return d;
}

// ------------------------------------------------------------------------------------------
// Simulation: one flight, one control step per call.

/// The flight's truth, its sensors' readings (gyro_radps, accel_mps2: the IMU as the controller
/// gets it, delay included), the fault state and the wind.
py::dict flight_obs(const scenario::Flight& f) {
  const sim::Stepper& st = f.stepper();
  const auto& x = st.state();
  py::dict d;
  d["t_s"] = st.t_s();
  d["position_m"] = vec3(x.p_W_m);
  d["velocity_mps"] = vec3(x.v_W_mps);
  d["quaternion_wxyz"] = quat_wxyz(x.q_WB);
  d["euler_rad"] = vec3(math::euler_from_quat(x.q_WB));
  d["rates_radps"] = vec3(x.omega_B_radps);
  d["rotor_speed_rpm"] = rotor_array(x.rotor_speed_rpm);
  d["gyro_radps"] = vec3(f.sensors().imu.gyro_B_radps);
  d["accel_mps2"] = vec3(f.sensors().imu.accel_B_mps2);
  d["effectiveness"] = rotor_array(st.input().effectiveness);
  d["wind_mps"] = vec3(st.input().wind_W_mps);
  return d;
}

Vec3 to_vec3(const py::handle& h, const char* what) {
  const Array a = Array::ensure(h);
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw py::value_error(std::string(what) + ": expected three numbers");
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

class PySimulation {
 public:
  explicit PySimulation(const scenario::Scenario& s)
      : builder_(std::make_unique<scenario::FlightBuilder>(s)),
        flight_(std::make_unique<scenario::Flight>(*builder_, scenario::Pilot::kCaller)),
        inner_(*builder_) {
    reset(s.seed);
  }
  py::dict reset(std::optional<std::uint64_t> seed) {
    flight_->reset(seed.value_or(builder_->scenario().seed));
    inner_.reset(flight_->sensors().imu.gyro_B_radps, builder_->initial_state().rotor_speed_rpm);
    return flight_obs(*flight_);
  }
  py::tuple step(const py::handle& cmd) {
    const RotorVector c = to_rotor_vector(cmd, n_rotors(), "step");
    flight_->step(c);
    return py::make_tuple(flight_obs(*flight_), flight_->done());
  }
  /// The scenario's inner loops (attitude, MRAC, INDI, allocation) fly the setpoint.
  py::tuple step_attitude(double thrust_N, const py::handle& euler_cmd) {
    const RotorVector c =
        inner_.attitude(thrust_N, to_vec3(euler_cmd, "step_attitude: euler_cmd_rad"), *flight_);
    flight_->step(c);
    return py::make_tuple(flight_obs(*flight_), flight_->done());
  }
  py::tuple step_rates(double thrust_N, const py::handle& rates_cmd) {
    const RotorVector c =
        inner_.rates(thrust_N, to_vec3(rates_cmd, "step_rates: rates_cmd_radps"), *flight_);
    flight_->step(c);
    return py::make_tuple(flight_obs(*flight_), flight_->done());
  }
  py::dict observation() const { return flight_obs(*flight_); }
  int n_rotors() const { return builder_->plant().n_rotors(); }
  double dt_s() const { return builder_->control_period_s(); }
  double physics_dt_s() const { return builder_->sim_config().dt_s; }
  std::string status() const { return sim::to_string(flight_->stepper().status()); }
  std::string message() const { return flight_->stepper().message(); }
  double t_s() const { return flight_->stepper().t_s(); }
  const scenario::Scenario& scenario() const { return builder_->scenario(); }

 private:
  std::unique_ptr<scenario::FlightBuilder> builder_;
  std::unique_ptr<scenario::Flight> flight_;
  InnerLoops inner_;
};

// ------------------------------------------------------------------------------------------
// BatchSimulation: n flights of one scenario, stepped together on threads, GIL released.

using campaign::WorkPool;  // persistent threads, src/rotorftc/campaign/work_pool.hpp

/// Bytes one flight of a batch takes: what a probe Flight allocates (glibc's count of heap bytes
/// in use, mallinfo2; at least the object's size), in campaign mode with its own scenario and
/// plant, plus its rows of the observation and command arrays.
double bytes_per_flight(const scenario::FlightBuilder& shared, bool own_scenario) {
  const auto in_use = [] { return static_cast<double>(::mallinfo2().uordblks); };
  double measured = 0.0;
  {
    const double before = in_use();
    const auto probe = std::make_unique<scenario::Flight>(shared, scenario::Pilot::kCaller);
    const auto own =
        own_scenario ? std::make_unique<scenario::FlightBuilder>(shared.scenario()) : nullptr;
    measured = in_use() - before;
  }
  const double object = static_cast<double>(sizeof(scenario::Flight)) +
                        (own_scenario ? static_cast<double>(sizeof(scenario::FlightBuilder)) : 0.0);
  const int nr = shared.plant().n_rotors();
  const double rows = static_cast<double>((1 + 7 * 3 + 4 + 3 * nr) * sizeof(double) + sizeof(bool) +
                                          sizeof(int) + 3 * sizeof(void*));
  return std::max(measured, object) + rows;
}

/// The memory this process may still take (bytes): MemAvailable, lowered by its cgroup's limit
/// (cgroup v2 memory.max - memory.current) and by RLIMIT_AS; infinite when none is known.
double available_memory_bytes() {
  double avail = std::numeric_limits<double>::infinity();
  const auto first_word = [](const std::string& path) {
    std::ifstream f(path);
    std::string w;
    f >> w;
    return w;
  };
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key, unit; meminfo >> key;) {
    double kb = 0.0;
    meminfo >> kb;
    std::getline(meminfo, unit);
    if (key == "MemAvailable:") avail = kb * 1024.0;
  }
  std::ifstream cg("/proc/self/cgroup");
  for (std::string line; std::getline(cg, line);)
    if (line.rfind("0::", 0) == 0) {
      const std::string dir = "/sys/fs/cgroup" + line.substr(3);
      double max = 0.0, current = 0.0;
      if (text::parse_finite_double(first_word(dir + "/memory.max"), &max) &&
          text::parse_finite_double(first_word(dir + "/memory.current"), &current))
        avail = std::min(avail, max - current);
    }
  rlimit rl{};
  double pages = 0.0;
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY &&
      text::parse_finite_double(first_word("/proc/self/statm"), &pages))
    avail = std::min(avail, static_cast<double>(rl.rlim_cur) -
                                pages * static_cast<double>(::sysconf(_SC_PAGESIZE)));
  return std::max(avail, 0.0);
}

/// One row of BatchSimulation.reset's fault table: rotor (0-based; < 0: the flight's own
/// faults), type (0 step, 1 ramp, 2 intermittent), loss, t_start_s, ramp_s, period_s, duty.
struct FaultRow {
  model::FaultEvent fault = [] {
    model::FaultEvent e;
    e.rotor = -1;
    return e;
  }();
};
constexpr int kFaultColumns = 7;

std::vector<FaultRow> fault_rows(const py::handle& faults, std::size_t m) {
  const Array a = Array::ensure(faults);
  if (!a || a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(m) ||
      a.shape(1) != kFaultColumns)
    throw py::value_error("BatchSimulation.reset: faults: expected an array of shape (" +
                          std::to_string(m) + ", " + std::to_string(kFaultColumns) +
                          "): rotor, type, loss, t_start_s, ramp_s, period_s, duty per flight");
  std::vector<FaultRow> rows(m);
  for (std::size_t j = 0; j < m; ++j) {
    const double* r = a.data() + j * kFaultColumns;
    model::FaultEvent& e = rows[j].fault;
    if (!(r[0] == std::floor(r[0]) && std::abs(r[0]) <= 1e6) ||
        !(r[1] == 0.0 || r[1] == 1.0 || r[1] == 2.0))
      throw py::value_error("BatchSimulation.reset: faults row " + std::to_string(j) +
                            ": expected a whole rotor index and a type 0 (step), 1 (ramp) or "
                            "2 (intermittent)");
    e.rotor = static_cast<int>(r[0]);
    e.kind = r[1] == 0.0 ? model::FaultKind::kStep
                         : (r[1] == 1.0 ? model::FaultKind::kRamp : model::FaultKind::kIntermittent);
    e.loss = r[2];
    e.t_start_s = r[3];
    e.ramp_s = r[4];
    e.period_s = r[5];
    e.duty = r[6];
  }
  return rows;
}

/// Arrays of doubles carved out of one allocation: one malloc per call instead of one per
/// array (each array a view whose base keeps the block alive). At n = 4096 the 15 arrays of an
/// observation were 15 allocations of up to 128 kB each, whose memory glibc gave back to the
/// system and faulted in again at every step (about 300 page faults, 1.2 MB, per step).
class DoubleBlock {
 public:
  explicit DoubleBlock(py::ssize_t total) : block_(total) {}
  /// The next rows x cols doubles (cols 0: a 1-D array of rows).
  Array take(py::ssize_t rows, py::ssize_t cols) {
    double* p = block_.mutable_data() + used_;
    used_ += rows * std::max<py::ssize_t>(cols, 1);
    const auto d = static_cast<py::ssize_t>(sizeof(double));
    if (cols == 0) return Array({rows}, {d}, p, block_);
    return Array({rows, cols}, {cols * d, d}, p, block_);
  }

 private:
  Array block_;
  py::ssize_t used_ = 0;
};

/// The Euler angles of flight f's true attitude now. The `truth` estimator (truth_estimator) has
/// them already: euler_from_quat of the same quaternion at its last update, the same bits, and
/// that update saw the current state unless the flight ended at this step (no update after the
/// last physics step: the estimate's time is then older than the stepper's).
inline Vec3 true_euler(const scenario::Flight& f, bool truth_estimator) {
  const sim::Stepper& st = f.stepper();
  if (truth_estimator && f.estimate().t_s == st.t_s()) return f.estimate().euler_rad;
  return math::euler_from_quat(st.state().q_WB);
}

/// The observation arrays of a batch (one row per flight), written by the pool's threads.
struct ObsArrays {
  ObsArrays(py::ssize_t n, int nr, bool expert)
      : mem_(n * (1 + 3 * 10 + 4 + 2 * nr + (expert ? nr : 0))), t(mem_.take(n, 0)),
        pos(mem_.take(n, 3)), vel(mem_.take(n, 3)), quat(mem_.take(n, 4)), eul(mem_.take(n, 3)),
        rates(mem_.take(n, 3)), rotor(mem_.take(n, nr)), gyro(mem_.take(n, 3)),
        acc(mem_.take(n, 3)), eff(mem_.take(n, nr)), est_pos(mem_.take(n, 3)),
        est_vel(mem_.take(n, 3)), est_eul(mem_.take(n, 3)), ref_pos(mem_.take(n, 3)),
        expert_rpm(mem_.take(expert ? n : py::ssize_t{0}, nr)), done(n), status(n), nr_(nr) {}

  /// Row i from flight f (and the expert's command for its observation, when there is one).
  void write(int i, const scenario::Flight& f, const double* expert_cmd, bool truth_estimator) {
    const sim::Stepper& st = f.stepper();
    const auto& x = st.state();
    const auto put3 = [i](Array& a, const Vec3& v) {
      double* p = a.mutable_data() + 3 * i;
      p[0] = v[0], p[1] = v[1], p[2] = v[2];
    };
    t.mutable_data()[i] = st.t_s();
    put3(pos, x.p_W_m);
    put3(vel, x.v_W_mps);
    put3(eul, true_euler(f, truth_estimator));
    put3(rates, x.omega_B_radps);
    put3(gyro, f.sensors().imu.gyro_B_radps);
    put3(acc, f.sensors().imu.accel_B_mps2);
    put3(est_pos, f.estimate().p_W_m);
    put3(est_vel, f.estimate().v_W_mps);
    put3(est_eul, f.estimate().euler_rad);
    put3(ref_pos, f.observation().ref.p_W_m);
    double* q = quat.mutable_data() + 4 * i;
    q[0] = x.q_WB.w(), q[1] = x.q_WB.x(), q[2] = x.q_WB.y(), q[3] = x.q_WB.z();
    for (int r = 0; r < nr_; ++r) {
      rotor.mutable_data()[nr_ * i + r] = x.rotor_speed_rpm[r];
      eff.mutable_data()[nr_ * i + r] = st.input().effectiveness[r];
      if (expert_cmd != nullptr) expert_rpm.mutable_data()[nr_ * i + r] = expert_cmd[r];
    }
    done.mutable_data()[i] = st.done();
    status.mutable_data()[i] = static_cast<int>(st.status());
  }

  py::tuple result(bool expert) {
    py::dict obs;
    obs["t_s"] = t;
    obs["position_m"] = pos;
    obs["velocity_mps"] = vel;
    obs["quaternion_wxyz"] = quat;
    obs["euler_rad"] = eul;
    obs["rates_radps"] = rates;
    obs["rotor_speed_rpm"] = rotor;
    obs["gyro_radps"] = gyro;
    obs["accel_mps2"] = acc;
    obs["effectiveness"] = eff;
    obs["status"] = status;
    obs["est_position_m"] = est_pos;
    obs["est_velocity_mps"] = est_vel;
    obs["est_euler_rad"] = est_eul;
    obs["ref_position_m"] = ref_pos;
    if (expert) obs["expert_rpm"] = expert_rpm;
    return py::make_tuple(obs, done);
  }

  DoubleBlock mem_;  // first: the arrays below are views of it
  Array t, pos, vel, quat, eul, rates, rotor, gyro, acc, eff, est_pos, est_vel, est_eul, ref_pos,
      expert_rpm;
  py::array_t<bool> done;
  py::array_t<int> status;
  int nr_;
};

/// What the learning environments (python/rotorftc/envs.py) read of a batch at every step,
/// computed per flight on the pool's threads right after it was stepped (its state still in
/// cache) instead of in numpy afterwards: the observation features, the built-in rewards, the
/// outcome, and the infos' arrays. Each value is computed with the same double operations in the
/// same order as the numpy code it replaces (envs.py's _features, _outcome, REWARDS; numpy's
/// norm along an axis of 3 is sqrt((x0 x0 + x1 x1) + x2 x2)), so the numbers are bit-identical.
struct EnvSpec {
  bool sensed = false;  // observation "sensed" (else "truth")
  int reward = -1;      // 0 survival, 1 tracking, 2 sparse; -1: reward_fn in Python (parts out)
  int action_size = 0;
  double max_position_error_m = 5.0;
  double dt_s = 0.0, duration_s = 0.0;
  std::vector<double> lo, hi;  // the rotors' speed limits (rpm)
  // The action mapping (set_actions; envs.py's action_to_rpm and setpoints, in their operations'
  // order): kind 0 rotor speeds, 1 thrust and rates, 2 thrust and Euler angles.
  int kind = -1;  // -1: not set
  bool residual = false;
  double residual_scale = 0.0, hover_thrust_N = 0.0;
  double limit[3] = {0.0, 0.0, 0.0};  // rate_limit_radps or attitude_limit_rad
  int size(int nr) const { return (sensed ? 15 : 12 + nr) + action_size; }
};

inline double norm3_numpy(const Vec3& v) {
  return std::sqrt((v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]);
}

struct EnvArrays {
  EnvArrays(const EnvSpec& spec, py::ssize_t n, int nr, bool expert)
      : features({n, static_cast<py::ssize_t>(spec.size(nr))}), reward(n), terminated(n),
        truncated(n), status(n), t(n), eff({n, py::ssize_t{nr}}),
        expert_rpm({expert ? n : py::ssize_t{0}, py::ssize_t{nr}}),
        e_p({parts(spec) ? n : py::ssize_t{0}, py::ssize_t{3}}),
        vel({parts(spec) ? n : py::ssize_t{0}, py::ssize_t{3}}),
        eul({parts(spec) ? n : py::ssize_t{0}, py::ssize_t{3}}),
        rates({parts(spec) ? n : py::ssize_t{0}, py::ssize_t{3}}),
        spec_(spec), nr_(nr), size_(spec.size(nr)) {}
  static bool parts(const EnvSpec& s) { return s.reward < 0; }

  /// Row i from flight f; last_action: its row of the previous action (action_size floats).
  void write(int i, const scenario::Flight& f, const float* last_action, const double* expert_cmd,
             bool truth_estimator) {
    const sim::Stepper& st = f.stepper();
    const auto& x = st.state();
    const Vec3& ref = f.observation().ref.p_W_m;
    const Vec3 e_true = x.p_W_m - ref;
    const Vec3 euler = true_euler(f, truth_estimator);
    float* o = features.mutable_data() + static_cast<std::ptrdiff_t>(size_) * i;
    const auto put3 = [&o](const Vec3& v) {
      o[0] = static_cast<float>(v[0]), o[1] = static_cast<float>(v[1]),
      o[2] = static_cast<float>(v[2]);
      o += 3;
    };
    if (spec_.sensed) {
      put3(f.estimate().p_W_m - ref);
      put3(f.estimate().v_W_mps);
      put3(f.estimate().euler_rad);
      put3(f.sensors().imu.gyro_B_radps);
      put3(f.sensors().imu.accel_B_mps2);
    } else {
      put3(e_true);
      put3(x.v_W_mps);
      put3(euler);
      put3(x.omega_B_radps);
      for (int r = 0; r < nr_; ++r) {
        const auto k = static_cast<std::size_t>(r);
        *o++ = static_cast<float>(2.0 * (x.rotor_speed_rpm[r] - spec_.lo[k]) /
                                      (spec_.hi[k] - spec_.lo[k]) -
                                  1.0);
      }
    }
    for (int a = 0; a < spec_.action_size; ++a) *o++ = last_action[a];
    // The outcome (envs.py _outcome): terminated when diverged, crashed, lost control or too far.
    const int s = static_cast<int>(st.status());
    const bool far = norm3_numpy(e_true) > spec_.max_position_error_m;
    const bool term = s >= 2 || far;
    terminated.mutable_data()[i] = term;
    truncated.mutable_data()[i] = s == 1 && !term;
    status.mutable_data()[i] = s;
    t.mutable_data()[i] = st.t_s();
    double alive = 0.0;
    switch (spec_.reward) {
      case 0: {  // survival
        const double e = std::min(norm3_numpy(e_true), 1.0);
        const double v = std::min(norm3_numpy(x.v_W_mps), 1.0);
        alive = spec_.dt_s * (1.0 - 0.5 * e - 0.25 * v);
        break;
      }
      case 1: {  // tracking
        const double e2 = (e_true[0] * e_true[0] + e_true[1] * e_true[1]) + e_true[2] * e_true[2];
        alive = spec_.dt_s * std::exp(-e2 / 0.25);
        break;
      }
      case 2:  // sparse
        alive = spec_.dt_s;
        break;
      default: {  // reward_fn: its inputs
        const auto put = [i](Array& a, const Vec3& v) {
          double* p = a.mutable_data() + 3 * i;
          p[0] = v[0], p[1] = v[1], p[2] = v[2];
        };
        put(e_p, e_true);
        put(vel, x.v_W_mps);
        put(eul, euler);
        put(rates, x.omega_B_radps);
      }
    }
    reward.mutable_data()[i] = term ? -spec_.duration_s : alive;
    for (int r = 0; r < nr_; ++r) {
      eff.mutable_data()[nr_ * i + r] = st.input().effectiveness[r];
      if (expert_cmd != nullptr) expert_rpm.mutable_data()[nr_ * i + r] = expert_cmd[r];
    }
  }

  py::dict result(bool expert) {
    py::dict d;
    d["features"] = features;
    d["terminated"] = terminated;
    d["truncated"] = truncated;
    d["status"] = status;
    d["t_s"] = t;
    d["effectiveness"] = eff;
    if (spec_.reward >= 0) {
      d["reward"] = reward;
    } else {
      d["position_error_m"] = e_p;
      d["velocity_mps"] = vel;
      d["euler_rad"] = eul;
      d["rates_radps"] = rates;
    }
    if (expert) d["expert_rpm"] = expert_rpm;
    return d;
  }

  py::array_t<float> features;
  Array reward;
  py::array_t<bool> terminated, truncated;
  py::array_t<int> status;
  Array t, eff, expert_rpm, e_p, vel, eul, rates;
  const EnvSpec& spec_;
  int nr_, size_;
};

class PyBatch {
 public:
  /// n flights of one scenario; flight i has seed s.seed + i.
  PyBatch(const scenario::Scenario& s, long long n, std::optional<long long> threads)
      : shared_(std::make_unique<scenario::FlightBuilder>(s)), n_(checked_n(n, *shared_, false)) {
    start(n, threads);
    for (int i = 0; i < n; ++i) {
      flights_.push_back(std::make_unique<scenario::Flight>(*shared_, scenario::Pilot::kCaller));
      flights_.back()->reset(s.seed + static_cast<std::uint64_t>(i));
    }
    for (int i = 0; i < n; ++i) note_hot(i);
  }

  /// Campaign mode: flight i is run i of the campaign (its scenario: the base, `set:`, its grid
  /// and sampled values, its seed), exactly what `rotorftc run BASE --set <run_overrides(i)>`
  /// flies. The flights step together, so every run must keep the base's time step, control
  /// rate and rotor count.
  PyBatch(const campaign::CampaignSpec& c, long long n, std::optional<long long> threads)
      : shared_(std::make_unique<scenario::FlightBuilder>(c.base)),
        n_(checked_n(std::min<long long>(n, c.runs()), *shared_, true)),
        campaign_(c) {
    if (n > c.runs())
      throw py::value_error("BatchSimulation: n = " + std::to_string(n) + ": the campaign " +
                            c.file + " has only " + std::to_string(c.runs()) + " runs");
    start(n, threads);
    own_.resize(static_cast<std::size_t>(n));
    run_of_.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) flights_.push_back(nullptr);
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::vector<std::int64_t> runs(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
      idx[static_cast<std::size_t>(i)] = i, runs[static_cast<std::size_t>(i)] = i;
    assign_runs(idx, runs, c.seed, std::vector<FaultRow>(static_cast<std::size_t>(n)));
  }

  /// Resets the flights at `indices` with the given seeds and (optionally) one fault each: row j
  /// of `faults` is kFaultColumns numbers (fault_from_row; rotor < 0: the scenario's faults).
  py::tuple reset(const std::vector<int>& indices, const std::vector<std::uint64_t>& seeds,
                  const py::handle& faults) {
    const std::size_t m = indices.size();
    const std::vector<FaultRow> rows = fault_rows(faults, m);
    if (seeds.size() != m)
      throw py::value_error("BatchSimulation.reset: indices, seeds and faults differ in length");
    for (std::size_t j = 0; j < m; ++j) {
      const int i = indices[j];
      if (i < 0 || i >= n_)
        throw py::index_error("BatchSimulation.reset: flight " + std::to_string(i) +
                              " out of range [0, " + std::to_string(n_) + ")");
      reset_flight(*flights_[static_cast<std::size_t>(i)], i, seeds[j], rows[j]);
      prepare_env(i);
    }
    return observe([](int) {});
  }

  /// Campaign mode: the flights at `indices` become the campaign's runs `runs` (0-based), with
  /// the campaign seed `campaign_seed` (every run's seed and sampled values derive from it), and
  /// optionally one fault each instead of the run's (rotor 0-based; rotor < 0: the run's).
  py::tuple reset_runs(const std::vector<int>& indices, const std::vector<std::int64_t>& runs,
                       std::uint64_t campaign_seed, const py::handle& faults) {
    if (!campaign_)
      throw py::value_error(
          "BatchSimulation.reset: runs are given only to a batch made from a "
          "campaign (BatchSimulation.from_campaign or sample=)");
    assign_runs(indices, runs, campaign_seed, fault_rows(faults, indices.size()));
    for (const int i : indices) prepare_env(i);
    return observe([](int) {});
  }

  /// Campaign mode: the --set overrides of flight i's run (base sets, varied values, seed).
  std::vector<std::string> run_overrides(int i) const {
    check_campaign_flight(i, "run_overrides");
    return campaign::run_overrides(
        *campaign_, campaign::run_spec(*campaign_, run_of_[static_cast<std::size_t>(i)]));
  }
  /// Campaign mode: the run flight i flies, and its scenario.
  std::int64_t run_of(int i) const {
    check_campaign_flight(i, "run_of");
    return run_of_[static_cast<std::size_t>(i)];
  }
  const scenario::Scenario& scenario_of(int i) const {
    if (i < 0 || i >= n_)
      throw py::index_error("BatchSimulation.scenario_of: flight " + std::to_string(i) +
                            " out of range [0, " + std::to_string(n_) + ")");
    return flights_[static_cast<std::size_t>(i)]->builder().scenario();
  }
  bool from_campaign() const { return campaign_.has_value(); }
  std::int64_t campaign_runs() const { return campaign_ ? campaign_->runs() : 0; }
  std::uint64_t campaign_seed() const { return campaign_ ? campaign_->seed : 0; }

  py::tuple step(const py::handle& commands) {
    const int nr = n_rotors();
    const Array cmd = Array::ensure(commands);
    if (!cmd || cmd.ndim() != 2 || cmd.shape(0) != n_ || cmd.shape(1) != nr)
      throw py::value_error("BatchSimulation.step: expected rotor commands of shape (" +
                            std::to_string(n_) + ", " + std::to_string(nr) + ") (rpm)");
    const double* c = cmd.data();
    return observe([&](int i) { step_rotors(i, c); });
  }

  /// Thrust (N) and body rates (rad/s) or Euler angles (rad) per flight, shape (n, 4), flown
  /// through each flight's inner loops (InnerLoops: attitude P, MRAC, INDI, allocation).
  py::tuple step_setpoints(const py::handle& setpoints, bool attitude) {
    if (!inner_on_)
      throw py::value_error("BatchSimulation.step_setpoints: call enable_inner_loops() first");
    const Array sp = Array::ensure(setpoints);
    if (!sp || sp.ndim() != 2 || sp.shape(0) != n_ || sp.shape(1) != 4)
      throw py::value_error("BatchSimulation.step_setpoints: expected setpoints of shape (" +
                            std::to_string(n_) + ", 4): thrust (N) and three " +
                            (attitude ? "Euler angles (rad)" : "body rates (rad/s)"));
    const double* c = sp.data();
    return observe([&](int i) { step_inner(i, c, attitude); });
  }

  /// The learning environments' view (EnvArrays): set_env once, then env_step (one control step
  /// of every flight: kind 0 rotor commands (n, n_rotors) rpm, 1 thrust and body rates, 2
  /// thrust and Euler angles (n, 4)) or env_view (no step); last_action (n, action_size)
  /// float32 fills the features' last columns.
  void set_env(bool sensed, int reward, int action_size, double max_position_error_m,
               double dt_s, double duration_s, const std::vector<double>& lo,
               const std::vector<double>& hi) {
    const auto nr = static_cast<std::size_t>(n_rotors());
    if (reward < -1 || reward > 2 || action_size < 1 || lo.size() != nr || hi.size() != nr)
      throw py::value_error("BatchSimulation.set_env: bad environment settings");
    env_ = EnvSpec{sensed, reward, action_size, max_position_error_m, dt_s, duration_s, lo, hi};
  }

  py::dict env_step(const py::handle& commands, int kind, const py::handle& last_action) {
    if (!env_) throw py::value_error("BatchSimulation.env_step: call set_env() first");
    if (kind < 0 || kind > 2)
      throw py::value_error("BatchSimulation.env_step: kind " + std::to_string(kind) +
                            ": expected 0 (rotor commands), 1 (thrust and rates) or 2 (thrust "
                            "and Euler angles)");
    if (kind == 0) {
      const int nr = n_rotors();
      const Array cmd = Array::ensure(commands);
      if (!cmd || cmd.ndim() != 2 || cmd.shape(0) != n_ || cmd.shape(1) != nr)
        throw py::value_error("BatchSimulation.env_step: expected rotor commands of shape (" +
                              std::to_string(n_) + ", " + std::to_string(nr) + ") (rpm)");
      const double* c = cmd.data();
      return observe_env(last_action, [&](int i) { step_rotors(i, c); });
    }
    if (!inner_on_)
      throw py::value_error("BatchSimulation.env_step: call enable_inner_loops() first");
    const Array sp = Array::ensure(commands);
    if (!sp || sp.ndim() != 2 || sp.shape(0) != n_ || sp.shape(1) != 4)
      throw py::value_error("BatchSimulation.env_step: expected setpoints of shape (" +
                            std::to_string(n_) + ", 4)");
    const double* c = sp.data();
    const bool attitude = kind == 2;
    return observe_env(last_action, [&](int i) { step_inner(i, c, attitude); });
  }

  py::dict env_view(const py::handle& last_action) {
    if (!env_) throw py::value_error("BatchSimulation.env_view: call set_env() first");
    return observe_env(last_action, [](int) {});
  }

  /// The environments' action mapping (after set_env): kind 0 rotor speeds (lo + (a + 1) / 2
  /// (hi - lo), or with `residual` the expert's command + residual_scale a (hi - lo) / 2), 1
  /// thrust and body rates, 2 thrust and Euler angles (hover_thrust_N (1 + a0), a1..a3 times
  /// `limits`).
  void set_actions(int kind, bool residual, double residual_scale, double hover_thrust_N,
                   const std::vector<double>& limits) {
    if (!env_) throw py::value_error("BatchSimulation.set_actions: call set_env() first");
    if (kind < 0 || kind > 2 || limits.size() != 3 || (residual && kind != 0) ||
        (residual && expert_type_.empty()) ||
        env_->action_size != (kind == 0 ? n_rotors() : 4))
      throw py::value_error("BatchSimulation.set_actions: bad action settings");
    if (kind != 0 && !inner_on_)
      throw py::value_error("BatchSimulation.set_actions: call enable_inner_loops() first");
    env_->kind = kind;
    env_->residual = residual;
    env_->residual_scale = residual_scale;
    env_->hover_thrust_N = hover_thrust_N;
    for (int j = 0; j < 3; ++j) env_->limit[j] = limits[static_cast<std::size_t>(j)];
  }

  /// One control step of every flight from the environments' actions (n, action_size), float32
  /// or float64 and finite (envs.py checks them): each row clipped to [-1, 1] and mapped
  /// (set_actions) on the pool's threads, with the numpy code's double operations in its order
  /// (the same bits); the clipped actions are written to last_action (n, action_size) float32,
  /// which the features' last columns read. Returns env_step's arrays.
  py::dict env_act(const py::array& actions, const py::array& last_action) {
    if (!env_ || env_->kind < 0)
      throw py::value_error("BatchSimulation.env_act: call set_env() and set_actions() first");
    const int na = env_->action_size;
    const bool f64 = actions.dtype().is(py::dtype::of<double>());
    if (!(f64 || actions.dtype().is(py::dtype::of<float>())) || actions.ndim() != 2 ||
        actions.shape(0) != n_ || actions.shape(1) != na ||
        !(actions.flags() & py::array::c_style))
      throw py::value_error("BatchSimulation.env_act: expected C-contiguous float32 or float64 "
                            "actions of shape (" + std::to_string(n_) + ", " +
                            std::to_string(na) + ")");
    if (!last_action.dtype().is(py::dtype::of<float>()) || last_action.ndim() != 2 ||
        last_action.shape(0) != n_ || last_action.shape(1) != na || !last_action.writeable() ||
        !(last_action.flags() & py::array::c_style))
      throw py::value_error("BatchSimulation.env_act: expected a writable float32 last_action "
                            "of shape (" + std::to_string(n_) + ", " + std::to_string(na) + ")");
    const void* raw = actions.data();
    auto* last = static_cast<float*>(const_cast<void*>(last_action.data()));
    const EnvSpec& e = *env_;
    const int nr = n_rotors();
    return observe_env(last_action, [&, raw, last](int i) {
      // c = min(max(a, -1), 1) in double (envs.py: _clip1(a.astype(float64))); the float32
      // last action is the same clip in a's own dtype, exact for float32 (widening commutes
      // with the clip) and rounded once for float64, as astype(float32).
      double c[kMaxRotors];
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(na) * i;
      for (int j = 0; j < na; ++j) {
        const double a = f64 ? static_cast<const double*>(raw)[row + j]
                             : static_cast<double>(static_cast<const float*>(raw)[row + j]);
        c[j] = std::min(std::max(a, -1.0), 1.0);
        last[row + j] = static_cast<float>(c[j]);
      }
      double cmd[kMaxRotors];
      if (e.kind == 0) {
        for (int r = 0; r < nr; ++r) {
          const auto k = static_cast<std::size_t>(r);
          if (e.residual) {  // expert_rpm + residual_scale * c * (0.5 * (hi - lo))
            const double half = 0.5 * (e.hi[k] - e.lo[k]);
            cmd[r] = expert_cmd_[static_cast<std::size_t>(nr) * static_cast<std::size_t>(i) + k] +
                     (e.residual_scale * c[r]) * half;
          } else {  // lo + 0.5 * (c + 1) * (hi - lo)
            cmd[r] = e.lo[k] + (0.5 * (c[r] + 1.0)) * (e.hi[k] - e.lo[k]);
          }
        }
        step_rotor_row(i, cmd);
      } else {
        cmd[0] = e.hover_thrust_N * (1.0 + c[0]);
        for (int j = 1; j < 4; ++j) cmd[j] = c[j] * e.limit[j - 1];
        step_inner_row(i, cmd, e.kind == 2);
      }
    });
  }

  /// The observation of every flight now (what reset and step return), without stepping.
  py::tuple observation() {
    return observe([](int) {});
  }

  /// The environments' inner loops, one per flight (step_setpoints).
  void enable_inner_loops() {
    inner_on_ = true;
    const auto count = static_cast<std::size_t>(n_ > 0 ? n_ : 0);  // n_ >= 1 (checked_n)
    inner_ = std::make_unique<std::optional<InnerLoops>[]>(count);
    for (int i = 0; i < n_; ++i) prepare_env(i);
  }

  /// An expert beside every flight: the controller `type` (a controller.type name) built from
  /// each flight's scenario, asked at every control step; obs["expert_rpm"] is its command.
  void set_expert(const std::string& type) {
    const std::vector<std::string> names = scenario::controller_type_names();
    if (std::find(names.begin(), names.end(), type) == names.end()) {
      std::string all;
      for (const auto& x : names) all += (all.empty() ? "" : ", ") + x;
      throw text::InputError("expert = '" + type + "': expected a controller type (" + all + ")");
    }
    expert_type_ = type;
    expert_.resize(static_cast<std::size_t>(n_));
    expert_cmd_.assign(static_cast<std::size_t>(n_ * n_rotors()), 0.0);
    for (int i = 0; i < n_; ++i) prepare_env(i);
  }

  int n() const { return n_; }
  int n_rotors() const { return shared_->plant().n_rotors(); }
  int threads() const { return threads_; }
  double dt_s() const { return shared_->control_period_s(); }
  double physics_dt_s() const { return shared_->sim_config().dt_s; }
  int control_decimation() const { return shared_->sim_config().control_decimation; }
  std::vector<std::string> messages() const {
    std::vector<std::string> m;
    for (const auto& f : flights_) m.push_back(f->stepper().message());
    return m;
  }

 private:
  /// n flights, refused (ValueError) before any is allocated when it is below 1 or when they
  /// would not fit in the memory this process can have (a probe flight is measured).
  static int checked_n(long long n, const scenario::FlightBuilder& shared, bool own_scenarios) {
    if (n < 1)
      throw py::value_error("BatchSimulation: n = " + std::to_string(n) +
                            ": expected at least one flight");
    const double each = bytes_per_flight(shared, own_scenarios);
    const double available = available_memory_bytes();
    const double need = static_cast<double>(n) * each;
    if (n > std::numeric_limits<int>::max() || need > available)
      throw py::value_error("BatchSimulation: n = " + std::to_string(n) +
                            ": the flights need about " + text::fixed_text(need / 1e9, 1) +
                            " GB of memory (" + text::fixed_text(each / 1e3, 1) +
                            " kB each), more than the " + text::fixed_text(available / 1e9, 1) +
                            " GB available; use at most " +
                            std::to_string(static_cast<long long>(std::min(
                                available / each, double{std::numeric_limits<int>::max()}))) +
                            " flights per batch");
    return static_cast<int>(n);
  }

  void start(long long n, std::optional<long long> threads) {
    const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (threads && *threads < 1)
      throw py::value_error("BatchSimulation: threads = " + std::to_string(*threads) +
                            ": expected at least 1 (None: one per core)");
    // More threads than cores (or flights) only add switching: capped at both.
    threads_ = static_cast<int>(std::min<long long>({threads.value_or(hw), hw, n}));
    threads_ = 1 + pool_.start(threads_ - 1);
    flights_.reserve(static_cast<std::size_t>(n));
    hot_.resize(static_cast<std::size_t>(n));
  }

  /// Resets flight `index` with `seed` and, when the row's rotor >= 0 (0-based), that one fault
  /// instead of its own; a bad fault is a ValueError naming the flight.
  static void reset_flight(scenario::Flight& f, int index, std::uint64_t seed, const FaultRow& row) {
    const int nr = f.builder().plant().n_rotors();
    if (row.fault.rotor < -1 || row.fault.rotor >= nr)  // -1: the flight's own faults
      throw py::value_error("BatchSimulation.reset: fault of flight " + std::to_string(index) +
                            ": rotor " + std::to_string(row.fault.rotor + 1) +
                            ": expected a rotor number from 1 to " + std::to_string(nr));
    try {
      f.reset(seed, row.fault.rotor >= 0 ? &row.fault : nullptr);
    } catch (const std::invalid_argument& e) {
      throw py::value_error(std::string("BatchSimulation.reset: fault of flight ") +
                            std::to_string(index) + ": " + e.what());
    }
  }

  void check_campaign_flight(int i, const char* what) const {
    if (!campaign_)
      throw py::value_error(std::string("BatchSimulation.") + what +
                            ": only for a batch made from a campaign");
    if (i < 0 || i >= n_)
      throw py::index_error(std::string("BatchSimulation.") + what + ": flight " +
                            std::to_string(i) + " out of range [0, " + std::to_string(n_) + ")");
  }

  /// Builds flight indices[j] from run runs[j] of the campaign (seed campaign_seed). Everything
  /// is checked and built first; the flights change only when every one succeeded.
  void assign_runs(const std::vector<int>& indices, const std::vector<std::int64_t>& runs,
                   std::uint64_t campaign_seed, const std::vector<FaultRow>& faults) {
    const std::size_t m = indices.size();
    if (runs.size() != m || faults.size() != m)
      throw py::value_error("BatchSimulation.reset: indices, runs and faults differ in length");
    campaign::CampaignSpec c = *campaign_;
    c.seed = campaign_seed;
    for (std::size_t j = 0; j < m; ++j) {
      if (indices[j] < 0 || indices[j] >= n_)
        throw py::index_error("BatchSimulation.reset: flight " + std::to_string(indices[j]) +
                              " out of range [0, " + std::to_string(n_) + ")");
      if (runs[j] < 0 || runs[j] >= c.runs())
        throw py::index_error("BatchSimulation.reset: run " + std::to_string(runs[j]) +
                              " out of range [0, " + std::to_string(c.runs()) + ")");
    }
    // The scenarios and plants are built on the pool's threads (about 0.5 ms each); the first
    // failure in index order is the one reported, whatever the threads did.
    std::vector<std::unique_ptr<scenario::FlightBuilder>> shared(m);
    std::vector<std::unique_ptr<scenario::Flight>> flights(m);
    std::vector<std::exception_ptr> errors(m);
    const auto build = [&](std::size_t j) {
      shared[j] = std::make_unique<scenario::FlightBuilder>(
          campaign::make_scenario(c, campaign::run_spec(c, runs[j])));
      const scenario::FlightBuilder& fb = *shared[j];
      const scenario::FlightBuilder& bb = *shared_;
      const sim::SimConfig& f = fb.sim_config();
      const sim::SimConfig& b = bb.sim_config();
      if (f.dt_s != b.dt_s || f.control_decimation != b.control_decimation ||
          fb.plant().n_rotors() != bb.plant().n_rotors())
        throw py::value_error(
            "BatchSimulation: run " + std::to_string(runs[j]) + " of " + c.file +
            " has sim.dt_s = " + campaign::number_text(f.dt_s) + " s, " +
            std::to_string(f.control_decimation) + " physics steps per control step and " +
            std::to_string(fb.plant().n_rotors()) + " rotors; the base has " +
            campaign::number_text(b.dt_s) + " s, " + std::to_string(b.control_decimation) +
            " and " + std::to_string(bb.plant().n_rotors()) +
            ": the flights of a batch step together, so vary neither sim.dt_s, "
            "controller.rate_hz nor the vehicle's rotors");
      flights[j] = std::make_unique<scenario::Flight>(fb, scenario::Pilot::kCaller);
      reset_flight(*flights[j], indices[j], fb.scenario().seed, faults[j]);
    };
    {
      py::gil_scoped_release release;
      pool_.run(static_cast<int>(m), [&](int lo, int hi) {
        for (int j = lo; j < hi; ++j) {
          try {
            build(static_cast<std::size_t>(j));
          } catch (...) {
            errors[static_cast<std::size_t>(j)] = std::current_exception();
          }
        }
      });
    }
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    campaign_->seed = campaign_seed;
    for (std::size_t j = 0; j < m; ++j) {
      const auto i = static_cast<std::size_t>(indices[j]);
      flights_[i] = std::move(flights[j]);  // the old flight goes before the scenario it flew
      own_[i] = std::move(shared[j]);
      run_of_[i] = runs[j];
      note_hot(indices[j]);
    }
  }

  /// Flight i flies row i of the rotor commands c (n x n_rotors, rpm) for one control step.
  void step_rotors(int i, const double* c) {
    step_rotor_row(i, c + static_cast<std::ptrdiff_t>(n_rotors()) * i);
  }
  /// Flight i flies the rotor commands row (n_rotors, rpm) for one control step.
  void step_rotor_row(int i, const double* row) {
    scenario::Flight& f = *flights_[static_cast<std::size_t>(i)];
    if (f.done()) return;
    const int nr = n_rotors();
    RotorVector u(nr);
    for (int r = 0; r < nr; ++r) u[r] = row[r];
    f.step(u);
    update_expert(i);
  }
  /// Flight i flies row i of the setpoints c (n x 4) through its inner loops.
  void step_inner(int i, const double* c, bool attitude) {
    step_inner_row(i, c + 4 * i, attitude);
  }
  /// Flight i flies the setpoint row (4: thrust, then rates or Euler angles) for one control step.
  void step_inner_row(int i, const double* row, bool attitude) {
    const auto k = static_cast<std::size_t>(i);
    scenario::Flight& f = *flights_[k];
    if (f.done()) return;
    const Vec3 v(row[1], row[2], row[3]);
    f.step(attitude ? inner_[k]->attitude(row[0], v, f) : inner_[k]->rates(row[0], v, f));
    update_expert(i);
  }
  /// observe() for the environments: advance(i), then flight i's EnvArrays row.
  template <class Advance>
  py::dict observe_env(const py::handle& last_action, Advance&& advance) {
    using F32 = py::array_t<float, py::array::c_style | py::array::forcecast>;
    const F32 la = F32::ensure(last_action);
    if (!la || la.ndim() != 2 || la.shape(0) != n_ || la.shape(1) != env_->action_size)
      throw py::value_error("BatchSimulation.env_step: expected the last actions of shape (" +
                            std::to_string(n_) + ", " + std::to_string(env_->action_size) + ")");
    const bool expert = !expert_type_.empty();
    const int nr = n_rotors();
    EnvArrays out(*env_, static_cast<py::ssize_t>(n_), nr, expert);
    const float* a = la.data();
    const int na = env_->action_size;
    {
      py::gil_scoped_release release;
      sweep([&](int i) {
        advance(i);
        const float* last = a + static_cast<std::ptrdiff_t>(na) * i;
        out.write(i, *flights_[static_cast<std::size_t>(i)], last,
                  expert ? expert_cmd_.data() + static_cast<std::size_t>(nr * i) : nullptr,
                  hot_[static_cast<std::size_t>(i)].truth_estimator);
      });
    }
    return out.result(expert);
  }

  template <class Fn>
  void parallel(Fn&& fn) {
    pool_.run(n_, [&](int lo, int hi) {
      for (int i = lo; i < hi; ++i) fn(i);
    });
  }

  /// parallel() over every flight, in the opposite order from the last sweep: a step touches
  /// about 4 kB of each flight (6 kB with the inner loops), so thousands of flights exceed the
  /// caches, and in the same order every time each flight would have left them just before its
  /// turn (at n = 4096 nearly every line missed the last-level cache). Reversed, the flights
  /// stepped last are stepped first again, from the cache. Each thread's range of the pool
  /// (WorkPool::run) is reversed in itself, so a thread keeps its flights and its core's cache.
  /// While a flight steps, the next one's memory (hot_) is asked of the caches, so that its
  /// lines arrive while this one computes instead of one miss at a time when it starts.
  /// The flights share nothing, so the order changes no number.
  template <class Fn>
  void sweep(Fn&& fn) {
    const bool back = backward_;
    backward_ = !backward_;
    const long long parts = threads_;
    const long long n = n_;
    pool_.run(n_, [&](int lo, int hi) {
      if (!back) {
        for (int i = lo; i < hi; ++i) {
          if (i + 1 < n_) prefetch_flight(i + 1);
          fn(i);
        }
        return;
      }
      // The pool hands out [lo, hi) from one thread's range [n r / parts, n (r + 1) / parts)
      // (WorkPool::run): its mirror image in that range, last flight first.
      long long r = (static_cast<long long>(lo) * parts) / n;
      while (r > 0 && lo < n * r / parts) --r;
      while (r + 1 < parts && lo >= n * (r + 1) / parts) ++r;
      const auto first = static_cast<int>(n * r / parts);
      const auto mirror = static_cast<int>(n * r / parts + n * (r + 1) / parts - 1);
      for (int j = lo; j < hi; ++j) {
        const int i = mirror - j;
        if (i > first) prefetch_flight(i - 1);
        fn(i);
      }
    });
  }

  /// Asks the caches for flight i's hot memory (Flight::hot_memory, its inner loops, its
  /// expert), two lines per turn: no result depends on it.
  void prefetch_flight(int i) const {
    const HotMemory& h = hot_[static_cast<std::size_t>(i)];
    for (int k = 0; k < h.n; ++k) {
      const char* p = h.line[k];
      for (int m = h.lines[k]; m > 0; m -= 2, p += 128) {
        __builtin_prefetch(p, 1, 3);
        __builtin_prefetch(p + 64, 1, 3);
      }
    }
  }

  /// Flight i's entry of hot_, after it or its inner loops or expert were (re)built.
  void note_hot(int i) {
    const auto k = static_cast<std::size_t>(i);
    scenario::Flight::MemoryRange r[scenario::Flight::kHotRanges + 2];
    int m = flights_[k] ? flights_[k]->hot_memory(r) : 0;
    if (inner_on_ && inner_[k]) r[m++] = {&*inner_[k], sizeof(InnerLoops)};
    if (k < expert_.size() && expert_[k]) r[m++] = {expert_[k].get(), 1024};
    HotMemory& h = hot_[k];
    h.n = m;
    for (int j = 0; j < m; ++j) {  // whole 64-byte lines
      const auto a = reinterpret_cast<std::uintptr_t>(r[j].begin);
      const std::uintptr_t start = a & ~std::uintptr_t{63};
      h.line[j] = reinterpret_cast<const char*>(start);
      h.lines[j] = static_cast<int>((a + r[j].bytes - start + 63) / 64);
    }
    h.truth_estimator = flights_[k] && std::strcmp(flights_[k]->estimator().name(), "truth") == 0;
  }

  /// Runs `advance(i)` for every flight and then fills the observation arrays, in one parallel
  /// region (threads started once per call) with the GIL released.
  template <class Advance>
  py::tuple observe(Advance&& advance) {
    const bool expert = !expert_type_.empty();
    ObsArrays out(static_cast<py::ssize_t>(n_), n_rotors(), expert);
    const int nr = n_rotors();
    {
      py::gil_scoped_release release;
      sweep([&](int i) {
        advance(i);
        out.write(i, *flights_[static_cast<std::size_t>(i)],
                  expert ? expert_cmd_.data() + static_cast<std::size_t>(nr * i) : nullptr,
                  hot_[static_cast<std::size_t>(i)].truth_estimator);
      });
    }
    return out.result(expert);
  }

  /// After flight i was reset (or rebuilt from its run): its inner loops and its expert start
  /// again, built anew from its scenario so that an episode does not depend on the ones before.
  void prepare_env(int i) {
    const auto k = static_cast<std::size_t>(i);
    const scenario::Flight& f = *flights_[k];
    if (inner_on_) {
      inner_[k].emplace(f.builder());  // in place: the inner loops stay one array
      inner_[k]->reset(f.sensors().imu.gyro_B_radps, f.builder().initial_state().rotor_speed_rpm);
    }
    if (!expert_type_.empty()) {
      scenario::Scenario s = f.builder().scenario();
      s.controller_type = expert_type_;
      expert_[k] = scenario::make_controller(s, s.vehicle);
      expert_[k]->reset(f.reset_observation());
      update_expert(i);
    }
    note_hot(i);
  }

  /// The expert's command for flight i's current observation (as Flight::fly would ask it).
  void update_expert(int i) {
    const auto k = static_cast<std::size_t>(i);
    const scenario::Flight& f = *flights_[k];
    if (expert_type_.empty() || f.done()) return;
    const RotorVector u = expert_[k]->update(f.observation());
    const int nr = n_rotors();
    for (int r = 0; r < nr; ++r) expert_cmd_[k * static_cast<std::size_t>(nr) + static_cast<std::size_t>(r)] = u[r];
  }

  std::unique_ptr<scenario::FlightBuilder> shared_;  // the scenario (campaign mode: the base)
  int n_;
  int threads_ = 1;
  std::optional<campaign::CampaignSpec> campaign_;
  std::vector<std::unique_ptr<scenario::FlightBuilder>> own_;  // campaign mode: each run
  std::vector<std::int64_t> run_of_;
  std::vector<std::unique_ptr<scenario::Flight>> flights_;  // after own_: destroyed first
  // The learning environments' parts (python/rotorftc/envs.py): the scenario's inner loops per
  // flight (thrust and rate or attitude setpoints) and an expert controller beside each flight.
  bool inner_on_ = false;
  std::unique_ptr<std::optional<InnerLoops>[]> inner_;  // n, contiguous
  std::string expert_type_;
  std::vector<std::unique_ptr<control::Controller>> expert_;
  std::vector<double> expert_cmd_;  // n x n_rotors: the expert's command for each observation
  std::optional<EnvSpec> env_;  // set_env: the environments' settings
  bool backward_ = false;  // sweep(): the next sweep's order
  struct HotMemory {  // the stretches, as their first 64-byte line and their number of lines
    const char* line[scenario::Flight::kHotRanges + 2] = {};
    int lines[scenario::Flight::kHotRanges + 2] = {};
    int n = 0;
    bool truth_estimator = false;  // the flight's estimator is `truth` (true_euler)
  };
  std::vector<HotMemory> hot_;  // per flight: what sweep() prefetches (note_hot)
  WorkPool pool_;
};

// ------------------------------------------------------------------------------------------
// Campaigns in this process: what `rotorftc campaign` does, with Ctrl-C stopping it cleanly.

py::dict run_campaign(const std::string& path, const std::string& out, unsigned jobs, bool resume,
                      bool force, bool plot, bool progress, const std::string& shard,
                      const std::string& keep_logs, const std::string& style,
                      bool allow_large_log) {
  // Everything is checked before anything is written, in the CLI's order and words.
  if (resume && force)
    throw text::InputError(
        "--resume and --force exclude each other (resume finishes a campaign, "
        "force starts it over)");
  campaign::CampaignOptions co;
  co.shard = campaign::parse_shard(shard);
  co.keep_logs = campaign::parse_keep_logs(keep_logs);
  const campaign::CampaignSpec spec = campaign::load_campaign(path);
  campaign::check_kept_log_size(spec, co.keep_logs, allow_large_log);
  io::check_output_path(out);
  co.out_dir = out;
  co.jobs = campaign::checked_jobs(jobs);
  co.resume = resume;
  co.force = force;
  co.plot = plot;
  co.progress = progress;
  if (style != "default" && style != "paper")
    throw text::InputError("--style " + style + ": expected default or paper");
  co.paper_figures = style == "paper";

  // The campaign flies on its own thread; this one waits with the GIL released and looks for
  // signals every 50 ms. Ctrl-C (KeyboardInterrupt) lets the runs in flight finish, keeps every
  // written row, and raises: resume=True finishes the campaign.
  std::atomic<bool> cancel{false};
  co.cancel = &cancel;
  campaign::CampaignResult r;
  std::exception_ptr error;
  bool interrupted = false;
  {
    std::mutex mutex;
    std::condition_variable cv;
    bool finished = false;
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        r = campaign::run_campaign(spec, co);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      finished = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) interrupted = true;  // the Python error stays set
      }
      if (interrupted) cancel = true;
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
  py::dict d;
  d["shard_runs"] = r.shard_runs;
  d["resumed"] = r.resumed;
  d["flown"] = r.flown;
  d["errors"] = r.errors;
  d["dropped"] = r.dropped;
  d["wall_s"] = r.wall_s;
  d["fly_s"] = r.fly_s;
  d["messages"] = r.messages;
  d["cancelled"] = r.cancelled;
  return d;
}

void bind_scenario(py::module_& m) {
  py::class_<scenario::Scenario>(m, "Scenario")
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("seed", &scenario::Scenario::seed)
      .def_readonly("duration_s", &scenario::Scenario::duration_s)
      .def_readonly("dt_s", &scenario::Scenario::dt_s)
      .def_readonly("log_rate_hz", &scenario::Scenario::log_rate_hz)
      .def_readonly("controller_type", &scenario::Scenario::controller_type)
      .def_property_readonly("controller_rate_hz",
                             [](const scenario::Scenario& s) { return s.controller.rate_hz; })
      .def_property_readonly("n_rotors",
                             [](const scenario::Scenario& s) { return s.vehicle.n_rotors(); })
      .def_property_readonly("vehicle", &vehicle_info)
      .def("to_yaml", &scenario::to_yaml);

  m.def("load_scenario", &load, py::arg("path"), py::arg("overrides"));
  m.def("run", &run, py::arg("scenario"), py::arg("log_path"), py::arg("controller"));
  m.def("read_log", &read_log, py::arg("path"));
  m.def("key_table", &key_table);
  m.def("key_reference_markdown", &scenario::key_reference_markdown);
  m.def("controller_types", &scenario::controller_type_names);
}

void bind_simulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const scenario::Scenario&>(), py::arg("scenario"))
      .def("reset", &PySimulation::reset, py::arg("seed") = py::none())
      .def("step", &PySimulation::step, py::arg("rotor_cmd_rpm"))
      .def("step_attitude", &PySimulation::step_attitude, py::arg("thrust_N"),
           py::arg("euler_cmd_rad"))
      .def("step_rates", &PySimulation::step_rates, py::arg("thrust_N"), py::arg("rates_cmd_radps"))
      .def("observation", &PySimulation::observation)
      .def_property_readonly("n_rotors", &PySimulation::n_rotors)
      .def_property_readonly("dt_s", &PySimulation::dt_s)
      .def_property_readonly("physics_dt_s", &PySimulation::physics_dt_s)
      .def_property_readonly("status", &PySimulation::status)
      .def_property_readonly("message", &PySimulation::message)
      .def_property_readonly("t_s", &PySimulation::t_s)
      .def_property_readonly("scenario", &PySimulation::scenario);
}

void bind_campaign(py::module_& m) {
  py::class_<campaign::CampaignSpec>(m, "CampaignSpec")
      .def_readonly("file", &campaign::CampaignSpec::file)
      .def_readonly("name", &campaign::CampaignSpec::name)
      .def_readonly("base_path", &campaign::CampaignSpec::base_path)
      .def_readonly("seed", &campaign::CampaignSpec::seed)
      .def_readonly("seeds", &campaign::CampaignSpec::seeds)
      .def_readonly("samples", &campaign::CampaignSpec::samples)
      .def_readonly("base", &campaign::CampaignSpec::base)
      .def_property_readonly("runs", &campaign::CampaignSpec::runs)
      .def_property_readonly("varied_keys", &campaign::CampaignSpec::varied_keys);
  m.def("load_campaign", &campaign::load_campaign, py::arg("path"));
  m.attr("MAX_SEED") = campaign::max_scenario_seed();  // the largest scenario seed
  m.def("run_campaign", &run_campaign, py::arg("path"), py::arg("out"), py::arg("jobs"),
        py::arg("resume"), py::arg("force"), py::arg("plot"), py::arg("progress"), py::arg("shard"),
        py::arg("keep_logs"), py::arg("style"), py::arg("allow_large_log"));
}

void bind_batch(py::module_& m) {
  py::class_<PyBatch>(m, "BatchSimulation")
      .def(py::init<const scenario::Scenario&, long long, std::optional<long long>>(),
           py::arg("scenario"), py::arg("n"), py::arg("threads") = py::none())
      .def(py::init<const campaign::CampaignSpec&, long long, std::optional<long long>>(),
           py::arg("campaign"), py::arg("n"), py::arg("threads") = py::none())
      .def("reset", &PyBatch::reset)
      .def("reset_runs", &PyBatch::reset_runs)
      .def("run_overrides", &PyBatch::run_overrides, py::arg("i"))
      .def("run_of", &PyBatch::run_of, py::arg("i"))
      .def("scenario_of", &PyBatch::scenario_of, py::arg("i"))
      .def_property_readonly("from_campaign", &PyBatch::from_campaign)
      .def_property_readonly("campaign_runs", &PyBatch::campaign_runs)
      .def_property_readonly("campaign_seed", &PyBatch::campaign_seed)
      .def("step", &PyBatch::step, py::arg("rotor_cmd_rpm"))
      .def("step_setpoints", &PyBatch::step_setpoints, py::arg("setpoints"), py::arg("attitude"))
      .def("enable_inner_loops", &PyBatch::enable_inner_loops)
      .def("set_env", &PyBatch::set_env, py::arg("sensed"), py::arg("reward"),
           py::arg("action_size"), py::arg("max_position_error_m"), py::arg("dt_s"),
           py::arg("duration_s"), py::arg("lo"), py::arg("hi"))
      .def("env_step", &PyBatch::env_step, py::arg("commands"), py::arg("kind"),
           py::arg("last_action"))
      .def("env_view", &PyBatch::env_view, py::arg("last_action"))
      .def("set_actions", &PyBatch::set_actions, py::arg("kind"), py::arg("residual"),
           py::arg("residual_scale"), py::arg("hover_thrust_N"), py::arg("limits"))
      .def("env_act", &PyBatch::env_act, py::arg("actions"), py::arg("last_action"))
      .def("observation", &PyBatch::observation)
      .def("set_expert", &PyBatch::set_expert, py::arg("type"))
      .def("messages", &PyBatch::messages)
      .def_property_readonly("n", &PyBatch::n)
      .def_property_readonly("n_rotors", &PyBatch::n_rotors)
      .def_property_readonly("threads", &PyBatch::threads)
      .def_property_readonly("dt_s", &PyBatch::dt_s)
      .def_property_readonly("physics_dt_s", &PyBatch::physics_dt_s)
      .def_property_readonly("control_decimation", &PyBatch::control_decimation);
}

}  // namespace
}  // namespace rotorftc::python

PYBIND11_MODULE(_rotorftc, m) {
  using namespace rotorftc;
  using namespace rotorftc::python;
  m.doc() = "rotorftc's C++ core; use the `rotorftc` package (docs/python.md)";

  // Input errors carry the CLI's message (the CLI prints "rotorftc: error: " + message).
  static py::exception<text::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const text::InputError& e) {
      input_error(e.what());
    } catch (const std::invalid_argument& e) {
      input_error(e.what());
    }
  });
  bind_scenario(m);
  bind_simulation(m);
  bind_campaign(m);
  bind_batch(m);
}
