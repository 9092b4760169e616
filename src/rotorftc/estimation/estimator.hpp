#pragma once
// The estimator stage: plant truth -> sensors -> estimator -> controller -> actuator -> plant.
// At every control step the estimator reads the sensors' time-stamped readings (SensorFrame)
// and gives the state the controller flies on (StateEstimate). The registry of estimators is
// scenario/stages.cpp (estimator.type); docs/architecture.md shows how to add one.
#include "rotorftc/math/types.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::estimation {

/// An accelerometer reading f_imu at r (body, from the centre of mass) moved to the centre of
/// mass with the body rates omega: f_imu - omega x (omega x r). The tangential term
/// omega_dot x r stays in (the estimators have no angular acceleration; it is zero in a steady
/// spin). The reading itself when r is zero, whatever omega.
inline Vec3 specific_force_at_com(const Vec3& f_imu, const Vec3& omega, const Vec3& r) {
  if (r.isZero(0.0)) return f_imu;
  return f_imu - omega.cross(omega.cross(r));
}

/// What the controller is told about the vehicle's state.
struct StateEstimate {
  double t_s = 0.0;                   // the time the estimate is for
  Vec3 p_W_m = Vec3::Zero();          // position, NED (m)
  Vec3 v_W_mps = Vec3::Zero();        // velocity, NED (m/s)
  Quat q_WB = Quat::Identity();       // attitude, body FRD -> world NED
  Vec3 euler_rad = Vec3::Zero();      // [phi, theta, psi] of q_WB
  Vec3 omega_B_radps = Vec3::Zero();  // body rates (rad/s)
  // The IMU readings the controller flies on (its gyro and accelerometer inputs): the sensors'
  // own for `truth`, corrected by the estimated biases for the filters. The accelerometer's is
  // moved to the centre of mass (specific_force_at_com) by every estimator: an IMU off the
  // centre of mass reads the centripetal term of the body's rotation too, up to 0.15 g in the
  // spinning hover of a complete loss with the IMU 3 cm off, and an INDI thrust loop or a thrust
  // residual taken at the IMU would read it as thrust.
  Vec3 gyro_B_radps = Vec3::Zero();
  Vec3 accel_B_mps2 = Vec3::Zero();
};

/// An estimator's input at one control step. `truth` is the plant's true state: only the
/// `truth` estimator (a perfect one) reads it; an estimator that models one reads `sensors`.
struct EstimatorInput {
  double t_s;
  const sensors::SensorFrame& sensors;
  const model::PlantState& truth;
};

/// One estimator. update() is called at every control step (one virtual call per control step)
/// and never throws or allocates.
class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual const char* name() const = 0;
  /// Starts a flight at the initial state (`in` at t = 0, the sensors just reset).
  virtual void reset(const EstimatorInput& in, StateEstimate* out) = 0;
  /// The estimate at in.t_s from the readings so far.
  virtual void update(const EstimatorInput& in, StateEstimate* out) = 0;
};

}  // namespace rotorftc::estimation
