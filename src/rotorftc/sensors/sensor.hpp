#pragma once
// The sensor stage: plant truth -> sensors -> estimator -> controller -> actuator -> plant.
// Each sensor samples the true state at its own rate (at control steps: a sensor is sampled at
// most once per control step), may deliver its sample late (a delay line, in samples), adds its
// own noise and acts out the faults aimed at it; it writes a time-stamped reading into the
// SensorFrame that the estimator and the controller read. The registry of sensors is
// scenario/stages.cpp; docs/architecture.md shows how to add one.
#include <array>
#include <cstdint>

#include "rotorftc/math/types.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "rotorftc/sensors/imu.hpp"

namespace rotorftc::sensors {

/// What the sensors measure at one control step: the true state and specific force at t_s.
struct Truth {
  double t_s;
  const model::PlantState& state;
  const Vec3& specific_force_B_mps2;  // what an accelerometer at the centre of mass senses (body)
};

/// Every sensor's latest reading, each with the time it was measured (a delayed reading is
/// older than the control step that reads it). A sensor that is not fitted leaves its `has_`
/// false. A new sensor adds its reading here.
struct SensorFrame {
  // IMU (imu.hpp): the gyro's reading may be older than the accelerometer's (gyro delay).
  ImuSample imu;
  double gyro_t_s = 0.0;
  double accel_t_s = 0.0;
  bool has_imu = false;
  long imu_count = 0;          // IMU samples delivered so far (a new one: the count moved)
  long imu_clipped_count = 0;  // of which some axis read its range
  // Rotor-speed telemetry from the ESCs (rotor_speed.hpp).
  RotorVector rotor_speed_rpm;
  double rotor_speed_t_s = 0.0;
  bool has_rotor_speed = false;
  // Position (and, from GPS, velocity) fix (position_fix.hpp), NED, measured at fix_t_s.
  Vec3 fix_p_W_m = Vec3::Zero();
  Vec3 fix_v_W_mps = Vec3::Zero();
  double fix_t_s = 0.0;
  long fix_count = 0;  // fixes delivered so far (0: none yet)
  bool has_fix = false;
  bool has_fix_velocity = false;
  // Magnetometer (magnetometer.hpp): the field in the body frame (uT), measured at mag_t_s.
  Vec3 mag_B_uT = Vec3::Zero();
  double mag_t_s = 0.0;
  long mag_count = 0;
  bool has_mag = false;
};

/// Samples on their way: each is delivered at the first call of ready() at or after its time
/// plus the delay. Fixed capacity (no allocation); push() drops the oldest when full.
template <class T, int N>
class DelayLine {
 public:
  struct Entry {
    double t_s;
    T value;
    long seq;  // 1, 2, ... in the order pushed
  };
  static constexpr int kCapacity = N;
  void clear() { count_ = 0; }
  void push(double t_s, const T& value) {
    if (count_ == N) pop();
    slots_[index(count_)] = Entry{t_s, value, ++seq_};
    ++count_;
  }
  /// The newest entry due by now_s (measured at or before now_s - delay_s), older ones dropped;
  /// null when none is due yet.
  const Entry* ready(double now_s, double delay_s) {
    const double due = now_s - delay_s + 1e-9;
    while (count_ >= 2 && slots_[index(1)].t_s <= due) pop();
    if (count_ == 0 || slots_[index(0)].t_s > due) return nullptr;
    return &slots_[index(0)];
  }
  void reset_sequence() { seq_ = 0; }

 private:
  std::size_t index(int k) const { return static_cast<std::size_t>((head_ + k) % N); }
  void pop() {
    head_ = (head_ + 1) % N;
    --count_;
  }
  std::array<Entry, static_cast<std::size_t>(N)> slots_{};
  int head_ = 0, count_ = 0;
  long seq_ = 0;
};

/// The slots a delay line of `delay_s` needs for samples every `period_s`.
inline int delay_slots(double delay_s, double period_s) {
  return static_cast<int>(delay_s / period_s + 1e-9) + 2;
}

/// One sensor. sample() is called at every control step (a virtual call per control step, none
/// per physics step) and never throws or allocates.
class Sensor {
 public:
  virtual ~Sensor() = default;
  virtual const char* name() const = 0;
  /// Starts a flight: the noise reseeded from the flight's master seed, delay lines full of the
  /// truth at t = 0 (the sensor at rest before the flight), the fault state cleared; writes a
  /// noise-free reading of `truth` into the frame.
  virtual void reset(std::uint64_t seed, const Truth& truth, SensorFrame* frame) = 0;
  /// At a control step: samples when a sample is due and writes the reading it delivers now.
  virtual void sample(const Truth& truth, SensorFrame* frame) = 0;
};

/// A sensor's sample clock: due at t = 0 and then every period_s (0: at every call).
class SampleClock {
 public:
  explicit SampleClock(double period_s = 0.0) : period_s_(period_s) {}
  void reset() { next_s_ = 0.0; }
  bool due(double t_s) {
    if (t_s + 1e-9 < next_s_) return false;
    next_s_ += period_s_;
    if (next_s_ <= t_s) next_s_ = t_s + period_s_;  // never fall behind (late first call)
    return true;
  }
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  double next_s_ = 0.0;
};

}  // namespace rotorftc::sensors
