#pragma once
// Nonlinear dynamic inversion (NDI) of the rate dynamics, the model-based baseline INDI is
// usually compared with (`controller.type: ndi`, docs/baselines.md). The outer loops are the
// cascade's (PositionPid, AttitudeController, Allocator, the available-thrust feedback, with the
// controller.position/attitude/allocation keys), so that only the rate law differs from `indi`:
//
//     nu = K (R - omega) [+ Ki int(R - omega)]                     desired angular acceleration
//     M  = J nu + omega x (J omega + H) + k_rot omega|omega|       from Euler's equations
//     H  = -J_T (2 pi / 60) sum_i s_i Omega_i e_z                  rotor angular momentum (body)
//
// with J, J_T, the spins and k_rot from the controller's model of the vehicle and Omega_i the
// measured rotor speeds (rotor telemetry, sensors.rotor_speed.*) or a first-order model of the rotors
// (Eq. 5) driven by the commands. No increments and no angular-acceleration feedback: the moment
// comes from the model alone, so model error (inertia, effectiveness, rotor lag, delay) goes
// straight into the closed loop. INDI's pseudo-control with MRAC off is the same
// nu = a (R - omega), a = controller.mrac.reference_poles_radps; here K defaults to the same poles.
#include <limits>

#include "rotorftc/control/params.hpp"
#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/available_thrust.hpp"
#include "rotorftc/control/outer_loops.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/control/saturation.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/model/vehicle_params.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control {

struct NdiStatus {
  Vec3 nu_radps2 = Vec3::Zero();           // desired angular acceleration
  Vec3 integral_radps2 = Vec3::Zero();     // Ki int(R - omega), included in nu
  Vec3 moment_inertial_Nm = Vec3::Zero();  // J nu
  Vec3 moment_coupling_Nm = Vec3::Zero();  // omega x (J omega + H) + drag
  Vec3 moment_cmd_Nm = Vec3::Zero();       // their sum, before the limits
  RotorVector rotor_model_rpm;             // rotor speeds of the model (or measured)
  AxisSaturation saturation;               // from the last commit
};

/// The NDI rate law on its own (any rotor count). Allocation-free after construction.
class NdiRateController {
 public:
  /// `vehicle` is the controller's model (inertia, J_T, spins, drag, omega_0).
  NdiRateController(const NdiParams& params, const model::VehicleParams& vehicle, double dt_s);

  void reset(const RotorVector& rotor_rpm);

  /// nu from the rate command and the measured rates, then the inversion. Returns the moment
  /// command (N m, body) before the limits. Never throws.
  Vec3 update(const Vec3& gyro_B_radps, const Vec3& rate_cmd_radps,
              const RotorVector& rotor_speed_rpm, bool has_rotor_speed);

  /// What was sent: the rotor commands (drive the rotor model) and the moment allocation could
  /// give (stops the integral of an axis that allocation could not follow).
  void commit(const RotorVector& rotor_cmd_rpm, const Vec3& moment_allocated_Nm);

  /// The inversion alone: the moment that gives angular acceleration nu at rates omega with the
  /// rotors at `rotor_rpm`, by the model's Euler equations.
  Vec3 moment_for(const Vec3& nu_radps2, const Vec3& omega_B_radps,
                  const RotorVector& rotor_rpm) const;
  /// The rotors' angular momentum in the body frame (N m s): model::Airframe::rotor_momentum,
  /// sum s_i J_T Omega_i a_i (-J_T sum s_i Omega_i e_z for axial rotors).
  Vec3 rotor_momentum(const RotorVector& rotor_rpm) const;

  const NdiStatus& status() const { return status_; }
  const NdiParams& params() const { return params_; }
  const Vec3& inertia_kgm2() const { return inertia_; }

 private:
  NdiParams params_;
  double dt_s_;
  Vec3 inertia_;
  Vec3 drag_rot_;
  model::Airframe airframe_;
  double motor_gain_;
  RotorVector actuator_decay_;
  RotorVector rotor_model_rpm_;
  Vec3 integral_ = Vec3::Zero();
  Vec3 last_error_ = Vec3::Zero();
  Vec3 tolerance_Nm_;
  NdiStatus status_;
};

class NdiController final : public Controller {
 public:
  /// The outer loops, rate and allocation from `outer` (the cascade's keys), the rate law from
  /// `ndi`; `vehicle` is the controller's model. Throws std::invalid_argument.
  NdiController(const model::VehicleParams& vehicle, const CascadeParams& outer,
                const NdiParams& ndi);

  void reset(const ControllerObservation& obs) override;
  RotorVector update(const ControllerObservation& obs) override;
  double dt_s() const override { return outer_.dt_s(); }
  int n_rotors() const override { return outer_.n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return outer_.euler_cmd_rad(); }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;

  const NdiRateController& rate() const { return rate_; }
  const PositionPid& position() const { return outer_.position_loop(); }
  const Allocator& allocation() const { return outer_.allocation(); }
  bool input_valid() const { return outer_.input_valid(); }

 private:
  OuterLoops outer_;
  AttitudeController attitude_;
  NdiRateController rate_;
};

}  // namespace rotorftc::control
