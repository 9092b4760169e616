#pragma once
// A position (and velocity) fix as a stage of the sensor chain (sensor.hpp):
// sensors.position.source none | mocap | gps. The true position of the centre of mass (and, from
// GPS, the true velocity) sampled at rate_hz (read at control steps), with white noise
// (horizontal and vertical sigma apart; stream Stream::kPositionFix), delivered delay_s late, and
// nothing delivered while an outage lasts (outage_start_s, outage_duration_s). A key left unset
// takes its source's default (PositionFixParams::resolved()): mocap 100 Hz, 1 mm, 10 ms, no
// velocity; GPS 10 Hz, 0.3 m horizontal / 0.5 m vertical, 0.1 m/s velocity, 100 ms.
#include <cmath>
#include <limits>

#include "rotorftc/math/random.hpp"
#include "rotorftc/param/schema.hpp"
#include "rotorftc/sensors/sensor.hpp"

namespace rotorftc::sensors {

enum class FixSource { kNone, kMocap, kGps };

struct PositionFixParams {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  FixSource source = FixSource::kNone;
  double rate_hz = kUnset;
  double noise_m = kUnset;           // horizontal (mocap: every axis)
  double noise_vertical_m = kUnset;  // vertical
  double velocity_noise_mps = kUnset;  // GPS velocity fix; 0 with mocap: no velocity fix
  double delay_s = kUnset;
  double outage_start_s = 0.0;
  double outage_duration_s = 0.0;

  template <class V>
  static void fields(V& v) {
    using param::Range;
    using P = PositionFixParams;
    v.enumeration("source", &P::source,
                  {{"none", FixSource::kNone}, {"mocap", FixSource::kMocap},
                   {"gps", FixSource::kGps}},
                  "position fix: none, mocap (100 Hz, 1 mm, 10 ms) or gps (10 Hz, 0.3 m "
                  "horizontal / 0.5 m vertical, velocity 0.1 m/s, 100 ms); the keys below "
                  "override the source's defaults");
    v.optional_number("rate_hz", &P::rate_hz, "Hz", Range::open_closed(0, 1e4),
                      "fix rate (read at control steps); unset: the source's");
    v.optional_number("noise_m", &P::noise_m, "m", Range::closed(0, 100),
                      "horizontal position noise per fix (sigma; mocap: every axis); unset: the "
                      "source's");
    v.optional_number("noise_vertical_m", &P::noise_vertical_m, "m", Range::closed(0, 100),
                      "vertical position noise per fix (sigma); unset: the source's");
    v.optional_number("velocity_noise_mps", &P::velocity_noise_mps, "m/s", Range::closed(0, 100),
                      "velocity fix noise per axis (sigma; GPS); 0: no velocity fix; unset: "
                      "the source's (mocap none)");
    v.optional_number("delay_s", &P::delay_s, "s", Range::closed(0, 0.5),
                      "fix delivered this late (at the first control step at or after); unset: "
                      "the source's");
    v.number("outage_start_s", &P::outage_start_s, "s", Range::closed(0, 1e6),
             "start of an outage: no fix is taken from here for outage_duration_s");
    v.number("outage_duration_s", &P::outage_duration_s, "s", Range::closed(0, 1e6),
             "length of the outage; 0: none");
  }
  /// The parameters with every unset key taken from the source's defaults.
  PositionFixParams resolved() const {
    PositionFixParams r = *this;
    const bool gps = source == FixSource::kGps;
    const auto take = [](double& v, double d) {
      if (std::isnan(v)) v = d;
    };
    take(r.rate_hz, gps ? 10.0 : 100.0);
    take(r.noise_m, gps ? 0.3 : 1e-3);
    take(r.noise_vertical_m, gps ? 0.5 : 1e-3);
    take(r.velocity_noise_mps, gps ? 0.1 : 0.0);
    take(r.delay_s, gps ? 0.1 : 0.01);
    return r;
  }
  bool fitted() const { return source != FixSource::kNone; }
};

struct Fix {
  Vec3 p_W_m, v_W_mps;
};

class PositionFixSensor final : public Sensor {
 public:
  static constexpr int kLineSlots = 512;
  /// `params` resolved here; throws std::invalid_argument for a delay the line cannot hold.
  PositionFixSensor(const PositionFixParams& params, double control_period_s);
  const char* name() const override { return "position"; }
  void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) override;
  void sample(const Truth& truth, SensorFrame* frame) override;
  const PositionFixParams& params() const { return p_; }

 private:
  PositionFixParams p_;
  SampleClock clock_;
  math::Rng rng_;
  DelayLine<Fix, kLineSlots> line_;
  long delivered_seq_ = 0;
};

}  // namespace rotorftc::sensors
