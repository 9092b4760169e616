#pragma once
// Rotor-speed telemetry from the ESCs as a stage of the sensor chain (sensor.hpp): the true
// rotor speeds sampled at sensors.rotor_speed.rate_hz (at most once per control step), with
// white noise of sensors.rotor_speed.noise_rpm per sample (stream Stream::kRotorSpeed), delivered
// sensors.rotor_speed.delay_s late. Fitted when rate_hz > 0; without it the controllers fly on
// their actuator models.
#include "rotorftc/math/random.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

struct RotorSpeedParams {
  double rate_hz = 0.0;  // 0: not fitted
  double delay_s = 0.0;
  double noise_rpm = 0.0;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = RotorSpeedParams;
    v.number("rate_hz", &P::rate_hz, "Hz", Range::closed(0, 1e5),
             "ESC rotor-speed telemetry rate, read at control steps (a rate at or above the "
             "control rate: every step); 0: no telemetry (the controllers use their actuator "
             "models)");
    v.number("delay_s", &P::delay_s, "s", Range::closed(0, 0.5),
             "telemetry delivered this late (at the first control step at or after)");
    v.number("noise_rpm", &P::noise_rpm, "rpm", Range::closed(0, 1e4),
             "white noise per telemetry sample (standard deviation)");
  }
  bool fitted() const { return rate_hz > 0.0; }
};

class RotorSpeedSensor final : public Sensor {
 public:
  static constexpr int kLineSlots = 512;
  /// control_period_s: the sensor is read once per control step. Throws std::invalid_argument
  /// for a delay longer than the line holds.
  RotorSpeedSensor(const RotorSpeedParams& params, double control_period_s);
  const char* name() const override { return "rotor_speed"; }
  void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) override;
  void sample(const Truth& truth, SensorFrame* frame) override;

 private:
  RotorSpeedParams p_;
  SampleClock clock_;
  math::Rng rng_;
  DelayLine<RotorVector, kLineSlots> line_;
  long delivered_seq_ = 0;
};

}  // namespace rotorftc::sensors
