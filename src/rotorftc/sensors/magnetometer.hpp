#pragma once
// A magnetometer as a stage of the sensor chain (sensor.hpp): the local field field_W_uT (NED)
// in the body frame, plus a hard-iron offset (a constant field carried with the body) and white
// noise per sample (stream Stream::kMag), sampled at sensors.mag.rate_hz (0: not fitted),
// delivered at once.
#include "rotorftc/math/random.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

struct MagParams {
  double rate_hz = 0.0;  // 0: not fitted
  double noise_uT = 0.5;
  Vec3 hard_iron_uT = Vec3::Zero();
  Vec3 field_W_uT = Vec3(20.0, 0.0, 44.0);  // about 48 uT, 65 deg inclination (central Europe)

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = MagParams;
    v.number("rate_hz", &P::rate_hz, "Hz", Range::closed(0, 1e4),
             "magnetometer rate (read at control steps); 0: no magnetometer");
    v.number("noise_uT", &P::noise_uT, "uT", Range::closed(0, 100),
             "white noise per sample and axis (sigma)");
    v.vec3("hard_iron_uT", &P::hard_iron_uT, "uT", Range::closed(-1000, 1000),
           "hard-iron offset: a constant field in the body frame the estimator does not know");
    v.vec3("field_W_uT", &P::field_W_uT, "uT", Range::closed(-1000, 1000),
           "the local magnetic field (NED); the estimators take it as known");
  }
  bool fitted() const { return rate_hz > 0.0; }
};

class MagSensor final : public Sensor {
 public:
  explicit MagSensor(const MagParams& params) : p_(params), clock_(1.0 / params.rate_hz) {}
  const char* name() const override { return "mag"; }
  void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) override;
  void sample(const Truth& truth, SensorFrame* frame) override;

 private:
  MagParams p_;
  SampleClock clock_;
  math::Rng rng_;
};

}  // namespace rotorftc::sensors
