#include "rotorftc/control/outer_loops.hpp"

namespace rotorftc::control {

void CascadeParams::validate() const {
  param::check_fields(*this);
  param::with_prefix("indi.", [&] { indi.validate(dt_s()); });
  param::with_prefix("mrac.", [&] { mrac.validate(dt_s()); });
}

OuterLoops::OuterLoops(const model::VehicleParams& vehicle, const CascadeParams& outer)
    : params_(outer),
      dt_s_(outer.dt_s()),
      position_(outer.position, vehicle, outer.dt_s()),
      allocator_(outer.allocation, model::Airframe(vehicle)),
      thrust_available_(outer.thrust_limit_from_allocation, outer.thrust_available_filter_s,
                        outer.dt_s()),
      hover_rpm_(allocator_.airframe().hover_speed_rpm(vehicle.mass_kg * vehicle.gravity_mps2)),
      last_cmd_rpm_(hover_rpm_) {}

const RotorVector& OuterLoops::reset(const ControllerObservation& obs) {
  position_.reset();
  thrust_available_.reset();
  last_cmd_rpm_ = obs.has_rotor_speed ? obs.rotor_speed_rpm : hover_rpm_;
  input_valid_ = true;
  p_ref_W_m_ = obs.ref.p_W_m;
  euler_cmd_rad_ = obs.euler_rad;
  rate_cmd_radps_.setZero();
  return last_cmd_rpm_;
}

std::vector<std::string> OuterLoops::telemetry_names(std::initializer_list<const char*> own) {
  return detail::cascade_telemetry_names(std::vector<std::string>(own.begin(), own.end()));
}

}  // namespace rotorftc::control
