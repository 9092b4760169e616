// Flies one of the installed scenarios with a controller written here, in this project, against
// rotorftc's plant: the "lift a controller into your own code" use of the library.
//
// The controller is a textbook geometric PD law (Lee, Leok, McClamroch 2010) on the position
// and attitude errors, whose thrust and moment go through rotorftc's control allocator
// (control::Allocator). It implements control::Controller, so scenario::run_scenario flies it
// with the scenario's faults, wind and sensors and computes the same metrics as for a built-in
// controller.
//
//   cpp_consumer [scenario.yaml] [key=value ...]
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/scenario/metrics.hpp"
#include "rotorftc/scenario/runner.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace {

using rotorftc::Quat;
using rotorftc::RotorVector;
using rotorftc::Vec3;
using Mat3 = Eigen::Matrix3d;

class GeometricPd final : public rotorftc::control::Controller {
 public:
  GeometricPd(const rotorftc::model::VehicleParams& v, double rate_hz)
      : alloc_({}, rotorftc::model::Airframe(v)),
        mass_kg_(v.mass_kg),
        g_(v.gravity_mps2),
        inertia_(v.inertia_kgm2),
        dt_s_(1.0 / rate_hz) {}

  void reset(const rotorftc::control::ControllerObservation&) override {}

  RotorVector update(const rotorftc::control::ControllerObservation& o) override {
    // Position loop: the force the rotors must give, NED (gravity along +z).
    const Vec3 e_p = o.p_W_m - o.ref.p_W_m, e_v = o.v_W_mps - o.ref.v_W_mps;
    const Vec3 a = o.ref.a_W_mps2 - kP * e_p - kD * e_v;
    const Vec3 f = mass_kg_ * (a - Vec3(0.0, 0.0, g_));
    const Mat3 R = o.q_WB.toRotationMatrix();
    const double thrust = std::max(0.0, -f.dot(R.col(2)));  // thrust acts along -z_B
    // Desired attitude: z_B against f, heading the reference yaw.
    const Vec3 z_d = -f.normalized();
    const Vec3 x_c(std::cos(o.ref.yaw_rad), std::sin(o.ref.yaw_rad), 0.0);
    const Vec3 y_d = z_d.cross(x_c).normalized();
    Mat3 R_d;
    R_d.col(0) = y_d.cross(z_d);
    R_d.col(1) = y_d;
    R_d.col(2) = z_d;
    const Mat3 E = 0.5 * (R_d.transpose() * R - R.transpose() * R_d);
    const Vec3 e_R(E(2, 1), E(0, 2), E(1, 0));
    const Vec3& w = o.gyro_B_radps;
    const Vec3 moment =
        inertia_.cwiseProduct(-kR * e_R - kW * w) + w.cross(inertia_.cwiseProduct(w));
    last_cmd_euler_ = Vec3(std::atan2(R_d(2, 1), R_d(2, 2)), -std::asin(R_d(2, 0)), o.ref.yaw_rad);
    return alloc_.allocate(thrust, moment, o.ref.yaw_rad - o.euler_rad.z());
  }

  double dt_s() const override { return dt_s_; }
  int n_rotors() const override { return alloc_.airframe().n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return last_cmd_euler_; }
  std::vector<std::string> telemetry_names() const override { return {}; }
  void write_telemetry(double*) const override {}

 private:
  static constexpr double kP = 4.0, kD = 4.0;    // position: omega_n 2 rad/s, zeta 1
  static constexpr double kR = 64.0, kW = 14.0;  // attitude: omega_n 8 rad/s, zeta 0.9
  rotorftc::control::Allocator alloc_;
  double mass_kg_, g_;
  Vec3 inertia_;
  double dt_s_;
  Vec3 last_cmd_euler_ = Vec3::Zero();
};

}  // namespace

int main(int argc, char** argv) {
  namespace sc = rotorftc::scenario;
  try {
    const std::string path =
        argc > 1 ? argv[1] : std::string(ROTORFTC_DATA_DIR) + "/scenarios/paper/healthy.yaml";
    std::vector<std::string> sets{"duration_s=15"};
    for (int i = 2; i < argc; ++i) sets.emplace_back(argv[i]);
    const sc::Scenario s = sc::load_scenario(path, sets);

    GeometricPd controller(s.vehicle, s.controller.rate_hz);
    sc::RunOptions options;
    options.controller = &controller;
    const sc::RunOutput out = sc::run_scenario(s, options);

    std::printf(
        "%s", sc::metrics_json(out.metrics, s.name, rotorftc::model::Airframe(s.vehicle)).c_str());
    std::printf("\n%s: %s at t = %.2f s, position RMSE %.4f m\n", s.name.c_str(),
                out.metrics.status.c_str(), out.result.end_time_s, out.metrics.position_rmse_m);
    return out.result.status == rotorftc::sim::Status::kCompleted ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpp_consumer: error: %s\n", e.what());
    return 2;
  }
}
