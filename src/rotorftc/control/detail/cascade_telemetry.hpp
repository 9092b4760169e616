#pragma once
// The telemetry columns every controller with a position loop over an attitude and a rate loop
// logs first (cascade, ndi, pid): the reference position, the Euler-angle and body-rate
// commands, and the wrench the allocator was asked for after its limits. One list, so that
// log.csv has the same leading columns whichever of them flew.
#include <string>
#include <vector>

#include "rotorftc/control/allocation.hpp"
#include "rotorftc/math/types.hpp"

namespace rotorftc::control::detail {

/// Writes telemetry values in order: o[i++] = ...
class TelemetryWriter {
 public:
  explicit TelemetryWriter(double* out) : o_(out) {}
  void put(double v) { o_[i_++] = v; }
  void put3(const Vec3& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  }
  int written() const { return i_; }

 private:
  double* o_;
  int i_ = 0;
};

/// The 13 leading column names; `rest` (the controller's own) follow them.
inline std::vector<std::string> cascade_telemetry_names(std::vector<std::string> rest) {
  std::vector<std::string> n = {"x_ref_m",       "y_ref_m",      "z_ref_m",     "phi_cmd_rad",
                                "theta_cmd_rad", "psi_cmd_rad",  "p_cmd_radps", "q_cmd_radps",
                                "r_cmd_radps",   "thrust_cmd_N", "mx_cmd_Nm",   "my_cmd_Nm",
                                "mz_cmd_Nm"};
  n.insert(n.end(), rest.begin(), rest.end());
  return n;
}

/// Writes the 13 leading values (in the order of cascade_telemetry_names).
inline void put_cascade_telemetry(TelemetryWriter& w, const Vec3& p_ref_W_m,
                                  const Vec3& euler_cmd_rad, const Vec3& rate_cmd_radps,
                                  const Wrench& wrench_limited) {
  w.put3(p_ref_W_m);
  w.put3(euler_cmd_rad);
  w.put3(rate_cmd_radps);
  w.put(wrench_limited[0]);
  w.put3(wrench_limited.tail<3>());
}

}  // namespace rotorftc::control::detail
