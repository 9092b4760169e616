#pragma once
// The paper's controller (Sec. 3, Fig. 2): position PID -> attitude -> robust MRAC pseudo-control
// on INDI -> moment limits -> mixer -> rotor speed limits, all loops at one rate. Registered as
// `indi_mrac` (the paper) and `indi` (the same cascade with MRAC off).
#include "rotorftc/control/outer_loops.hpp"

namespace rotorftc::control {

class CascadeController final : public Controller {
 public:
  /// `vehicle` is the controller's model of the vehicle. Throws std::invalid_argument.
  CascadeController(const model::VehicleParams& vehicle, const CascadeParams& params);

  void reset(const ControllerObservation& obs) override;
  /// One controller step. Never throws, allocates nothing; non-finite input holds the last
  /// command and leaves the state untouched.
  RotorVector update(const ControllerObservation& obs) override;

  double dt_s() const override { return outer_.dt_s(); }
  int n_rotors() const override { return outer_.n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return outer_.euler_cmd_rad(); }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;

  const CascadeParams& params() const { return outer_.params(); }
  bool input_valid() const { return outer_.input_valid(); }
  const PositionPid& position() const { return outer_.position_loop(); }
  const AttitudeController& attitude() const { return attitude_; }
  const RobustMrac& mrac() const { return mrac_; }
  const IndiRateController& indi() const { return indi_; }
  const Allocator& allocation() const { return outer_.allocation(); }

 private:
  OuterLoops outer_;
  AttitudeController attitude_;
  RobustMrac mrac_;
  IndiRateController indi_;
};

}  // namespace rotorftc::control
