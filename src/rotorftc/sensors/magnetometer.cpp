#include "rotorftc/sensors/magnetometer.hpp"

namespace rotorftc::sensors {

void MagSensor::reset(std::uint64_t seed, const Truth&, SensorFrame* frame) {
  rng_.reseed(math::derive_seed(seed, static_cast<std::uint64_t>(math::Stream::kMag)));
  clock_.reset();
  frame->has_mag = false;
  frame->mag_count = 0;
}

void MagSensor::sample(const Truth& truth, SensorFrame* frame) {
  if (!clock_.due(truth.t_s)) return;
  Vec3 m = truth.state.q_WB.conjugate() * p_.field_W_uT + p_.hard_iron_uT;
  for (int i = 0; i < 3; ++i) m[i] += p_.noise_uT * rng_.normal();
  frame->mag_B_uT = m;
  frame->mag_t_s = truth.t_s;
  frame->has_mag = true;
  ++frame->mag_count;
}

}  // namespace rotorftc::sensors
