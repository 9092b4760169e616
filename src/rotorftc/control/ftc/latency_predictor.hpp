#pragma once
// Latency compensation for ftc_indi (docs/ftc.md, "Latency"): what the controller knows of its
// loop's delays, the alignment of the fault monitor's signals, and a prediction of the body rates
// and rotor speeds at the time the command being computed reaches the motors.
//
// With a gyro sample n_g control steps old, rotor telemetry n_t steps old and commands that
// reach the motors n_a steps after they are issued, INDI compares a rate n_g steps old with a
// command that acts n_a steps from now: n_g + n_a steps of pure delay in the rate loop, on top
// of the motor lag. The predictor removes the part it knows (a Smith predictor on the rate loop):
//  - rotor speeds: from the newest telemetry (or the controller's own actuator model), the
//    first-order motor (Eq. 5) driven by the commands already issued and still in flight, up to
//    step k + n_a;
//  - body rates: from the gyro sample at k - n_g, Euler's equation with the modelled rotor
//    moments (estimated effectiveness), the modelled non-rotor moment and the monitor's filtered
//    residual (the unmodelled acceleration, held), integrated over the same steps;
//  - attitude: the estimate (of the gyro's time) turned by the predicted rates.
// The fault monitor gets the gyro and the rotor speeds of the same instant (matched signals:
// the fresher one is delayed to the older one's time; the modelled speeds are taken n_g steps
// back in their own history).
// All three latencies zero (the default): the controller is exactly what it was without this.
#include <array>

#include "rotorftc/control/ftc/params.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/param/schema.hpp"

namespace rotorftc::control::ftc {

class FaultMonitor;

class LatencyPredictor {
 public:
  static constexpr int kMaxSteps = 31;  // each latency, in control steps
  LatencyPredictor(const model::Airframe& airframe, const LatencyParams& params, double dt_s,
                   double actuator_decay);

  bool active() const { return n_p_ + n_t_ + n_a_ > 0; }
  int gyro_steps() const { return n_g_; }
  int prediction_gyro_steps() const { return n_p_; }
  int rotor_speed_steps() const { return n_t_; }
  int actuator_steps() const { return n_a_; }

  /// Every history at rest: the motors at `rpm` and holding it, the gyro at `gyro`.
  void reset(const Vec3& gyro, const Vec3& accel, const RotorVector& rpm);

  /// The signals of one instant for the fault monitor, from this step's gyro, accelerometer and
  /// rotor speeds (telemetry, or nullptr: the controller's actuator model). Call once a step,
  /// before predict() and push_command().
  struct Aligned {
    Vec3 gyro = Vec3::Zero(), accel = Vec3::Zero();
    RotorVector rpm;
  };
  const Aligned& align(const Vec3& gyro, const Vec3& accel, const RotorVector* telemetry);

  /// Body rates, attitude and rotor speeds at step k + n_a, from this step's gyro and attitude
  /// (both taken as of step k - n_p: n_g plus the lead where `lead`, else n_g) and the rotor
  /// speeds align() took; the estimated effectiveness `e_hat`, the filtered residual `r_M`
  /// (rad/s^2) and the monitor's non-rotor moment. Allocation-free.
  struct Prediction {
    Vec3 w = Vec3::Zero();
    Quat q = Quat::Identity();
    RotorVector rpm;
  };
  void predict(const Vec3& gyro, const Quat& q_WB, const RotorVector& e_hat, const Vec3& r_M,
               const FaultMonitor& monitor, bool lead, Prediction* out) const;

  /// The command issued this step (after predict()).
  void push_command(const RotorVector& cmd);

 private:
  template <class T>
  struct Ring {  // newest at index 0 of at(); capacity 2 kMaxSteps + 2
    std::array<T, 2 * kMaxSteps + 2> v{};
    int head = 0;
    void fill(const T& x) { v.fill(x), head = 0; }
    void push(const T& x) {
      head = (head + static_cast<int>(v.size()) - 1) % static_cast<int>(v.size());
      v[static_cast<std::size_t>(head)] = x;
    }
    const T& at(int j) const {  // j steps back from the newest
      return v[static_cast<std::size_t>((head + j) % static_cast<int>(v.size()))];
    }
  };
  model::Airframe a_;
  double dt_s_, decay_;
  int n_g_, n_p_, n_t_, n_a_;  // n_p_: n_g_ plus the rate loop's lead (gyro_lead_s)
  Vec3 inv_I_;
  Ring<RotorVector> cmd_;    // commands issued; at(0) the last one
  Ring<RotorVector> model_;  // the actuator model's rotor speeds, at(0) at this step
  Ring<RotorVector> tele_;   // telemetry received, at(0) this step's
  Ring<Vec3> gyro_, accel_;  // gyro / accelerometer received, at(0) this step's
  RotorVector base_;         // the rotor speeds at step k - base_lag_ (telemetry or model)
  int base_lag_ = 0;
  Aligned aligned_;
};

}  // namespace rotorftc::control::ftc
