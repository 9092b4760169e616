#include "rotorftc/control/second_order_filter.hpp"

#include "rotorftc/control/detail/expm.hpp"
#include "rotorftc/control/detail/require.hpp"

namespace rotorftc::control {

void SecondOrderFilterParams::validate(double dt_s) const {
  detail::require(dt_s > 0 && dt_s < 1.0, "dt_s", dt_s, "a controller step in (0, 1) s");
  param::check_fields(*this);
  detail::require(natural_freq_radps * dt_s < kPi, "natural_freq_radps", natural_freq_radps,
                  "a value below the Nyquist frequency pi / dt of the controller step");
}

SecondOrderFilter::SecondOrderFilter(const SecondOrderFilterParams& params, double dt_s)
    : params_(params), dt_s_(dt_s) {
  params_.validate(dt_s);
  const double wn = params_.natural_freq_radps, z = params_.damping;
  // Augmented matrix [A B; 0 0] dt: its exponential holds Ad and the ZOH input matrix Bd.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 1) = 1.0;
  M(1, 0) = -wn * wn;
  M(1, 1) = -2.0 * z * wn;
  M(1, 2) = wn * wn;
  const Eigen::Matrix3d E = detail::expm<3>(M * dt_s);
  ad_ = E.topLeftCorner<2, 2>();
  bd_ = E.topRightCorner<2, 1>();
}

}  // namespace rotorftc::control
