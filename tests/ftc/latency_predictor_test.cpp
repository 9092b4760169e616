// The latency predictor of ftc_indi (control/ftc/latency_predictor): its rotor speeds against the
// closed-form first-order motor response, its rates and attitude against hand integration, and
// the monitor's matched signals against the samples they must be.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "rotorftc/control/ftc/fault_monitor.hpp"
#include "rotorftc/control/ftc/latency_predictor.hpp"

namespace rotorftc::control::ftc {
namespace {

const model::VehicleParams kVehicle;  // the S500: motor bandwidth 30 rad/s, "+" layout
constexpr double kDt = 0.002;         // 500 Hz

struct Rig {
  model::Airframe a{kVehicle};
  FaultMonitor monitor{a, FaultMonitorParams{}, kDt};
  double decay = std::exp(-30.0 * kDt);
  LatencyPredictor make(double gyro_s, double tele_s, double act_s) const {
    LatencyParams p;
    p.gyro_s = gyro_s;
    p.rotor_speed_s = tele_s;
    p.actuator_s = act_s;
    return LatencyPredictor(a, p, kDt, decay);
  }
};

RotorVector all(double rpm) { return RotorVector::Constant(4, rpm); }

TEST(LatencyPredictor, StepsOfEachLatency) {
  const Rig rig;
  const LatencyPredictor p = rig.make(0.002, 0.0041, 0.005);
  EXPECT_EQ(p.gyro_steps(), 1);
  // Rounded up, as the sensor and actuator stages serve a late sample or command: at the first
  // 2 ms step at or after it, so 4.1 ms of telemetry latency is 6 ms old on arrival, 5 ms of
  // command latency 6 ms in flight.
  EXPECT_EQ(p.rotor_speed_steps(), 3);
  EXPECT_EQ(p.actuator_steps(), 3);
  const LatencyPredictor q = rig.make(0.0025, 0.0039, 0.004);
  EXPECT_EQ(q.gyro_steps(), 2);
  EXPECT_EQ(q.rotor_speed_steps(), 2);
  EXPECT_EQ(q.actuator_steps(), 2);
  EXPECT_TRUE(p.active());
  EXPECT_FALSE(rig.make(0, 0, 0).active());
}

// An uncertain gyro latency is compensated at its upper end: 2 ms known and up to 3 ms more is
// 5 ms, served at the third 2 ms step; the sum is checked against the limit.
TEST(LatencyPredictor, GyroUncertaintyCompensatesTheUpperEnd) {
  const Rig rig;
  LatencyParams params;
  params.gyro_s = 0.002;
  params.gyro_uncertainty_s = 0.003;
  EXPECT_DOUBLE_EQ(params.gyro_compensated_s(), 0.005);
  EXPECT_EQ(LatencyPredictor(rig.a, params, kDt, rig.decay).gyro_steps(), 3);
  params.from_scenario = true;  // adds to the scenario's delay: allowed beside from_scenario
  params.gyro_s = 0.0;
  EXPECT_NO_THROW(params.validate(kDt));
  params.from_scenario = false;
  params.gyro_s = 0.05;
  params.gyro_uncertainty_s = 0.02;  // 70 ms: 35 steps, above the 31 the predictor holds
  try {
    params.validate(kDt);
    ADD_FAILURE() << "70 ms accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_uncertainty_s = 0.02"), std::string::npos)
        << e.what();
  }
}

// latency.gyro_lead_s: where predict() is asked for the lead, it integrates from a gyro that many
// steps older, exactly as a predictor that compensates that much more gyro delay does; without
// it, as one without the lead. The monitor's matched signals never see the lead: align() gives
// the same gyro and rotor speeds as without it. Driven by a varying gyro and telemetry and an
// effectiveness with rotor 1 lost, so that every step of the integration shows.
TEST(LatencyPredictor, TheLeadReachesFurtherForTheRateLoopOnly) {
  const Rig rig;
  LatencyParams base;
  base.gyro_s = 0.002;
  base.gyro_uncertainty_s = 0.004;
  base.rotor_speed_s = 0.002;
  base.actuator_s = 0.006;
  LatencyParams led = base;
  led.gyro_lead_s = 0.005;  // rounded up with the rest: 11 ms, 6 steps
  LatencyParams more = base;
  more.gyro_uncertainty_s = 0.004 + 0.005;
  EXPECT_DOUBLE_EQ(led.gyro_predicted_s(), 0.011);
  LatencyPredictor a(rig.a, base, kDt, rig.decay), b(rig.a, led, kDt, rig.decay),
      c(rig.a, more, kDt, rig.decay);
  EXPECT_EQ(b.gyro_steps(), 3);
  EXPECT_EQ(b.prediction_gyro_steps(), 6);
  EXPECT_EQ(c.gyro_steps(), 6);
  for (LatencyPredictor* p : {&a, &b, &c}) p->reset(Vec3::Zero(), Vec3::Zero(), all(4400.0));
  RotorVector e = all(1.0);
  e[0] = 0.0;
  const Quat q0(Eigen::AngleAxisd(0.2, Vec3(1, -1, 2).normalized()));
  for (int k = 0; k < 12; ++k) {
    const Vec3 gyro(0.1 * k, -0.05 * k, 3.0 + 0.2 * k);
    const RotorVector tele = all(4400.0 + 50.0 * k);
    const LatencyPredictor::Aligned al_a = a.align(gyro, Vec3::Zero(), &tele);
    const LatencyPredictor::Aligned al_b = b.align(gyro, Vec3::Zero(), &tele);
    c.align(gyro, Vec3::Zero(), &tele);
    EXPECT_EQ(al_b.gyro, al_a.gyro) << k;
    EXPECT_EQ(al_b.rpm, al_a.rpm) << k;
    LatencyPredictor::Prediction pa, pb, pb_off, pc;
    a.predict(gyro, q0, e, Vec3::Zero(), rig.monitor, true, &pa);
    b.predict(gyro, q0, e, Vec3::Zero(), rig.monitor, true, &pb);
    b.predict(gyro, q0, e, Vec3::Zero(), rig.monitor, false, &pb_off);
    c.predict(gyro, q0, e, Vec3::Zero(), rig.monitor, false, &pc);
    EXPECT_EQ(pb.w, pc.w) << k;
    EXPECT_EQ(pb.q.coeffs(), pc.q.coeffs()) << k;
    EXPECT_EQ(pb.rpm, pc.rpm) << k;
    EXPECT_EQ(pb_off.w, pa.w) << k;
    EXPECT_EQ(pb_off.q.coeffs(), pa.q.coeffs()) << k;
    // The lead changes the prediction: rotor 1 lost, the roll rate grows over 3 more steps.
    EXPECT_GT(pb.w.x() - pa.w.x(), 0.0) << k;
    const RotorVector cmd = all(4600.0 + 30.0 * k);
    for (LatencyPredictor* p : {&a, &b, &c}) p->push_command(cmd);
  }
  LatencyParams too_far = base;
  too_far.gyro_lead_s = 0.06;  // 66 ms: above the 31 steps the predictor holds
  try {
    too_far.validate(kDt);
    ADD_FAILURE() << "66 ms accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("gyro_lead_s = 0.06"), std::string::npos) << err.what();
  }
}

// Telemetry one step old, commands three steps in flight: from the telemetry's time to the time
// this step's command lands, the motor sees four held commands: Omega = c + (Omega_0 - c) a^4.
TEST(LatencyPredictor, RotorSpeedsFollowTheFirstOrderMotorThroughTheCommandsInFlight) {
  const Rig rig;
  LatencyPredictor p = rig.make(0.0, 0.002, 0.006);
  p.reset(Vec3::Zero(), Vec3::Zero(), all(4000.0));
  const RotorVector c = all(5000.0);
  LatencyPredictor::Prediction out;
  for (int k = 0; k < 6; ++k) {
    const RotorVector tele = all(4200.0);
    p.align(Vec3::Zero(), Vec3::Zero(), &tele);
    p.predict(Vec3::Zero(), Quat::Identity(), all(1.0), Vec3::Zero(), rig.monitor, false, &out);
    p.push_command(c);
  }
  const RotorVector tele = all(4200.0);
  p.align(Vec3::Zero(), Vec3::Zero(), &tele);
  p.predict(Vec3::Zero(), Quat::Identity(), all(1.0), Vec3::Zero(), rig.monitor, false, &out);
  const double expected = 5000.0 + (4200.0 - 5000.0) * std::pow(rig.decay, 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.rpm[i], expected, 1e-9) << i;
}

// Equal speeds on the "+" quad give no rotor moment and, at rest, no Euler, gyroscopic or drag
// term: the rates change by the residual alone, r_M dt (n_g + n_a).
TEST(LatencyPredictor, RatesAdvanceByTheResidualOverTheWholeLatency) {
  const Rig rig;
  LatencyPredictor p = rig.make(0.004, 0.004, 0.006);  // 2 + 3 steps
  p.reset(Vec3::Zero(), Vec3::Zero(), all(4400.0));
  const RotorVector tele = all(4400.0);
  p.align(Vec3::Zero(), Vec3::Zero(), &tele);
  const Vec3 r_M(1.0, -2.0, 0.5);
  LatencyPredictor::Prediction out;
  p.predict(Vec3::Zero(), Quat::Identity(), all(1.0), r_M, rig.monitor, false, &out);
  // Once the rates are not zero the Euler and drag terms act: second order in r_M dt.
  const Vec3 expected = r_M * kDt * 5.0;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.w[i], expected[i], 1e-5) << i;
}

// Rotor 1 lost (e = 0): rotor 2's roll moment b l Omega^2 is no longer balanced; over n steps
// the roll rate grows by b l Omega^2 / Ixx n dt (the S500: 7.89 N at 6250 rpm, l = 0.243 m).
// The pitch rate only through the rotors' gyroscopic moment, p J Omega_r / Iyy, which is about
// 0.5% of the roll rate here.
TEST(LatencyPredictor, RatesFollowTheEstimatedEffectiveness) {
  const Rig rig;
  LatencyPredictor p = rig.make(0.002, 0.002, 0.004);  // 1 + 2 steps
  p.reset(Vec3::Zero(), Vec3::Zero(), all(4400.0));
  const RotorVector tele = all(4400.0);
  p.align(Vec3::Zero(), Vec3::Zero(), &tele);
  RotorVector e = all(1.0);
  e[0] = 0.0;
  LatencyPredictor::Prediction out;
  p.predict(Vec3::Zero(), Quat::Identity(), e, Vec3::Zero(), rig.monitor, false, &out);
  const double b = 7.89 / (6250.0 * 6250.0);
  const double pdot = b * 0.243 * 4400.0 * 4400.0 / 0.0176;  // rad/s^2, rotor 2 on the left
  EXPECT_NEAR(out.w.x(), pdot * 3 * kDt, 0.01 * pdot * 3 * kDt);
  EXPECT_LT(std::abs(out.w.y()), 0.01 * out.w.x());
}

// Spinning at 10 rad/s about z (a principal axis, no rotor moment): the attitude turns by
// 10 rad/s x (n_g + n_a) dt about z; only the rotational drag (1e-3 N m s^2 w^2 / Izz =
// 2.8 rad/s^2) slows it, by < 0.03 rad/s and < 2e-4 rad of turn over the 8 ms.
TEST(LatencyPredictor, AttitudeTurnsWithThePredictedRates) {
  const Rig rig;
  LatencyPredictor p = rig.make(0.002, 0.002, 0.006);  // 1 + 3 steps
  const Vec3 w0(0.0, 0.0, 10.0);
  p.reset(w0, Vec3::Zero(), all(4400.0));
  const RotorVector tele = all(4400.0);
  p.align(w0, Vec3::Zero(), &tele);
  const Quat q0(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  LatencyPredictor::Prediction out;
  p.predict(w0, q0, all(1.0), Vec3::Zero(), rig.monitor, false, &out);
  const Quat expected = q0 * Quat(Eigen::AngleAxisd(10.0 * 4 * kDt, Vec3::UnitZ()));
  EXPECT_LT(out.q.angularDistance(expected), 2e-4);
  EXPECT_LT(out.w.z(), 10.0);
  EXPECT_GT(out.w.z(), 10.0 - 0.03);
}

// The fault monitor gets the gyro and the rotor speeds of one instant: the fresher signal is
// taken back to the older one's time.
TEST(LatencyPredictor, MonitorSignalsAreMatchedInTime) {
  const Rig rig;
  {  // gyro 3 steps old, telemetry 1: the telemetry of 2 steps ago
    LatencyPredictor p = rig.make(0.006, 0.002, 0.0);
    p.reset(Vec3::Zero(), Vec3::Zero(), all(0.0));
    for (int k = 1; k <= 5; ++k) {
      const RotorVector tele = all(100.0 * k);
      const LatencyPredictor::Aligned& al = p.align(Vec3::Constant(k), Vec3::Zero(), &tele);
      EXPECT_DOUBLE_EQ(al.gyro.x(), k);
      if (k > 2) {
        EXPECT_DOUBLE_EQ(al.rpm[0], 100.0 * (k - 2)) << k;
      }
      p.push_command(all(0.0));
    }
  }
  {  // gyro 1 step old, telemetry 3: the gyro (and accelerometer) of 2 steps ago
    LatencyPredictor p = rig.make(0.002, 0.006, 0.0);
    p.reset(Vec3::Zero(), Vec3::Zero(), all(0.0));
    for (int k = 1; k <= 5; ++k) {
      const RotorVector tele = all(100.0 * k);
      const LatencyPredictor::Aligned& al = p.align(Vec3::Constant(k), Vec3::Constant(-k), &tele);
      EXPECT_DOUBLE_EQ(al.rpm[0], 100.0 * k);
      if (k > 2) {
        EXPECT_DOUBLE_EQ(al.gyro.x(), k - 2) << k;
        EXPECT_DOUBLE_EQ(al.accel.x(), -(k - 2)) << k;
      }
      p.push_command(all(0.0));
    }
  }
}

// No telemetry: the controller's own motor model, driven by its commands n_a steps late, and
// read n_g steps back for the monitor. A step command issued at step 0 moves the model only
// after n_a steps: Omega_j = c + (Omega_0 - c) a^(j - n_a) for j > n_a.
TEST(LatencyPredictor, ActuatorModelTakesTheCommandsLate) {
  const Rig rig;
  LatencyPredictor p = rig.make(0.002, 0.0, 0.006);  // n_g 1, n_a 3
  p.reset(Vec3::Zero(), Vec3::Zero(), all(4000.0));
  const double c = 5000.0;
  double model_prev = 4000.0;  // the model one step back, what the monitor must get
  for (int j = 0; j <= 8; ++j) {
    const LatencyPredictor::Aligned& al = p.align(Vec3::Zero(), Vec3::Zero(), nullptr);
    const double model_now = j <= 3 ? 4000.0 : c + (4000.0 - c) * std::pow(rig.decay, j - 3);
    EXPECT_NEAR(al.rpm[0], model_prev, 1e-9) << j;
    model_prev = model_now;
    p.push_command(all(c));  // issued at step j
  }
}

TEST(LatencyPredictor, LatencyLongerThanTheBufferIsRefusedWithItsKey) {
  LatencyParams p;
  p.actuator_s = 0.08;  // 40 steps at 500 Hz
  try {
    p.validate(kDt);
    FAIL() << "accepted 40 steps";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("actuator_s"), std::string::npos) << what;
    EXPECT_NE(what.find("31 control steps"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace rotorftc::control::ftc
