#pragma once
// The paper's cascade below its position loop, for a user's own outer loop: attitude P ->
// robust MRAC (off for controller.type = indi) -> INDI -> allocation, with the scenario's gains
// (controller.*), in the order of control::CascadeController::update. Built from the controller's
// model (model_error.* applied, as every controller is) and flown on what the flight's sensors
// and estimator give (the gyro with its delay, the estimated attitude, the rotor-speed telemetry
// when fitted). Setpoints: thrust (N) plus Euler angles, or thrust plus body rates. Python:
// Simulation.step_attitude / step_rates.
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/indi.hpp"
#include "rotorftc/control/mrac.hpp"
#include "rotorftc/scenario/flight.hpp"

namespace rotorftc::python {

inline control::CascadeParams inner_params(const scenario::Scenario& s) {
  control::CascadeParams p = s.controller;
  if (s.controller_type == "indi") p.mrac.enabled = false;
  return p;
}

class InnerLoops {
 public:
  explicit InnerLoops(const scenario::FlightBuilder& b)
      : p_(inner_params(b.scenario())),
        attitude_(p_.attitude),
        mrac_(p_.mrac, p_.dt_s()),
        indi_(p_.indi, b.controller_model(), p_.dt_s()),
        allocator_(p_.allocation, model::Airframe(b.controller_model())) {}

  void reset(const Vec3& gyro_B_radps, const RotorVector& rotor_rpm) {
    mrac_.reset(gyro_B_radps);
    indi_.reset(gyro_B_radps, rotor_rpm);
  }

  RotorVector attitude(double thrust_N, const Vec3& euler_cmd_rad, const scenario::Flight& f) {
    const Vec3 R = attitude_.update(f.estimate().euler_rad, euler_cmd_rad, Vec3::Zero());
    return rates(thrust_N, R, f, attitude_.status().euler_error_rad[2]);
  }

  RotorVector rates(double thrust_N, const Vec3& rate_cmd_radps, const scenario::Flight& f,
                    double yaw_error_rad = 0.0) {
    const sensors::SensorFrame& y = f.sensors();
    const Vec3 v = mrac_.update(y.imu.gyro_B_radps, rate_cmd_radps);
    const Vec3 M = indi_.update(y.imu.gyro_B_radps, v, y.rotor_speed_rpm, y.has_rotor_speed);
    const RotorVector cmd = allocator_.allocate(thrust_N, M, yaw_error_rad);
    indi_.commit(allocator_.status().wrench_allocated.tail<3>(), cmd);
    return cmd;
  }

 private:
  control::CascadeParams p_;
  control::AttitudeController attitude_;
  control::RobustMrac mrac_;
  control::IndiRateController indi_;
  control::Allocator allocator_;
};

}  // namespace rotorftc::python
