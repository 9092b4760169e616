#pragma once
// The paper's controller (Sec. 3, Fig. 2): position PID -> attitude -> robust MRAC pseudo-control
// on INDI -> moment limits -> mixer -> rotor speed limits, all loops at one rate. Registered as
// `indi_mrac` (the paper) and `indi` (the same cascade with MRAC off).
#include <limits>

#include "rotorftc/control/allocation.hpp"
#include "rotorftc/control/attitude_controller.hpp"
#include "rotorftc/control/controller.hpp"
#include "rotorftc/control/indi.hpp"
#include "rotorftc/control/mrac.hpp"
#include "rotorftc/control/position_pid.hpp"
#include "rotorftc/model/vehicle_params.hpp"

namespace rotorftc::control {

struct CascadeParams {
  double rate_hz = 500.0;  // every loop, position included, runs at this rate
  PositionPidParams position;
  AttitudeParams attitude;
  IndiParams indi;
  MracParams mrac;
  AllocationParams allocation;
  // Allocation -> position loop: the thrust that fits with the moments (low-passed over
  // thrust_available_filter_s) is the position loop's thrust limit at the next step, so that it
  // sets the thrust direction and stops its integrator for the thrust the rotors can give (a
  // weakened rotor at its limit lowers it below Eq. 9). While that limit is active allocation is
  // asked for the Eq. 9 maximum, which it shifts down to what fits: the limiting rotor stays
  // pinned at its maximum instead of leaving thrust unused to the noise on the estimate.
  bool thrust_limit_from_allocation = true;
  double thrust_available_filter_s = 0.05;

  template <class V>
  static void fields(V& v) {
    using P = CascadeParams;
    v.number("rate_hz", &P::rate_hz, "Hz", param::Range::closed(10, 1e5),
             "rate of every controller loop (1 / (rate dt) must be an integer)");
    v.section("position", &P::position);
    v.section("attitude", &P::attitude);
    v.section("indi", &P::indi);
    v.section("mrac", &P::mrac);
    v.section("allocation", &P::allocation);
    v.boolean("thrust_limit_from_allocation", &P::thrust_limit_from_allocation,
              "the thrust that fits with the last moments limits the next step's thrust");
    v.number("thrust_available_filter_s", &P::thrust_available_filter_s, "s",
             param::Range::closed_open(0, 100),
             "low-pass time constant of the available-thrust estimate fed to the position loop");
  }

  double dt_s() const { return 1.0 / rate_hz; }
  /// Throws std::invalid_argument "key = value: expected ..." with the key below `controller.`.
  void validate() const;
};

class CascadeController final : public Controller {
 public:
  /// `vehicle` is the controller's model of the vehicle. Throws std::invalid_argument.
  CascadeController(const model::VehicleParams& vehicle, const CascadeParams& params);

  void reset(const ControllerObservation& obs) override;
  /// One controller step. Never throws, allocates nothing; non-finite input holds the last
  /// command and leaves the state untouched.
  RotorVector update(const ControllerObservation& obs) override;

  double dt_s() const override { return dt_s_; }
  int n_rotors() const override { return allocator_.airframe().n_rotors(); }
  Vec3 attitude_cmd_rad() const override { return euler_cmd_rad_; }
  std::vector<std::string> telemetry_names() const override;
  void write_telemetry(double* out) const override;

  const CascadeParams& params() const { return params_; }
  bool input_valid() const { return input_valid_; }
  const PositionPid& position() const { return position_; }
  const AttitudeController& attitude() const { return attitude_; }
  const RobustMrac& mrac() const { return mrac_; }
  const IndiRateController& indi() const { return indi_; }
  const Allocator& allocation() const { return allocator_; }

 private:
  CascadeParams params_;
  double dt_s_;
  PositionPid position_;
  AttitudeController attitude_;
  RobustMrac mrac_;
  IndiRateController indi_;
  Allocator allocator_;
  RotorVector hover_rpm_;
  RotorVector last_cmd_rpm_;
  double thrust_available_N_ = std::numeric_limits<double>::infinity();
  double thrust_filter_alpha_;
  bool input_valid_ = true;
  Vec3 p_ref_W_m_ = Vec3::Zero();
  Vec3 euler_cmd_rad_ = Vec3::Zero();
  Vec3 rate_cmd_radps_ = Vec3::Zero();
};

}  // namespace rotorftc::control
