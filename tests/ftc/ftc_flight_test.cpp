// ftc_indi flown as users fly it (load_scenario + run_scenario, controller.type: ftc_indi): the
// short checks of the integration pass. The paper's helix and S500 (scenarios/paper/fault50.yaml),
// fault at t = 10 s; the thresholds are the targets of docs/ftc.md. The longer sweeps over rotors
// and losses are in ftc_flight_slow_test.cpp (label slow).
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "flight_probe.hpp"

namespace rotorftc::ftc_testing {
namespace {

using control::ftc::FtcMode;

// No fault: nothing detected, the helix tracked within 5 cm, yaw held; the fault-only metrics
// are not applicable.
TEST(FtcFlight, HealthyHelixWithinFiveCentimetres) {
  const Flight f = fly("paper/healthy.yaml", {});
  const scenario::Metrics& m = f.out.metrics;
  ASSERT_TRUE(f.completed()) << m.status_reason;
  EXPECT_LT(m.position_rmse_m, 0.05);
  EXPECT_EQ(m.detected_rotor, -1);
  EXPECT_TRUE(std::isnan(m.detection_delay_s));
  EXPECT_FALSE(m.false_alarm);
  EXPECT_TRUE(m.isolated_rotors.empty());
  EXPECT_EQ(m.isolation_correct, 1.0);  // no fault, none isolated
  EXPECT_TRUE(std::isnan(m.max_altitude_loss_m));
  EXPECT_TRUE(std::isnan(m.position_rmse_settled_m));
  ASSERT_EQ(m.effectiveness_estimate.size(), 4u);
  for (double e : m.effectiveness_estimate) EXPECT_NEAR(e, 1.0, 0.05);
  EXPECT_EQ(f.final_mode, FtcMode::kNominal);
}

// 50 % on rotor 1: detected and isolated within 0.25 s, estimated within 0.05, tracked within
// 10 cm from the onset. The yaw-balanced thrust (4 b 0.5 Omega_max^2 = 15.78 N) still carries the
// 15.70 N weight, but the yaw authority left about hover (ACAI with yaw 0.0017 N m, `rotorftc
// controllability vehicles/s500.yaml --fault 1:0.5`) is below the margin the flight needs
// (0.03), so yaw is given up and the vehicle spins.
TEST(FtcFlight, FiftyPercentDetectedEstimatedAndTracked) {
  const Flight f = fly("paper/fault50.yaml", {});
  const scenario::Metrics& m = f.out.metrics;
  ASSERT_TRUE(f.completed()) << m.status_reason;
  EXPECT_EQ(m.detected_rotor, 0);
  EXPECT_GE(m.detection_delay_s, 0.0);
  EXPECT_LT(m.detection_delay_s, 0.25);
  ASSERT_EQ(m.effectiveness_estimate.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(m.effectiveness_estimate[static_cast<std::size_t>(i)], i == 0 ? 0.5 : 1.0, 0.05)
        << i;
  EXPECT_LT(m.position_rmse_after_fault_m, 0.10);
  EXPECT_EQ(f.final_mode, FtcMode::kReducedAttitude);
  EXPECT_TRUE(f.has_event("mode_switch", "ACAI with yaw"));
  // The new metrics agree with the probe's own reckoning from the state and the trajectory.
  EXPECT_NEAR(m.max_altitude_loss_m, f.probe->sink_m, 1e-9);
  EXPECT_NEAR(m.position_rmse_settled_m, f.probe->settled_rmse_m(), 1e-9);
  EXPECT_TRUE(f.has_event("fault_detected", ""));
}

// Complete loss of rotor 1 at 10 m (scenarios/ftc/complete_loss.yaml): detected within 0.05 s,
// the flight completes spinning (yaw given up), altitude loss <= 3 m, settled RMSE <= 15 cm.
TEST(FtcFlight, CompleteLossOfRotorOneAtTenMetres) {
  const Flight f = fly("ftc/complete_loss.yaml", {});
  const scenario::Metrics& m = f.out.metrics;
  ASSERT_TRUE(f.completed()) << m.status_reason;
  EXPECT_EQ(m.detected_rotor, 0);
  EXPECT_LT(m.detection_delay_s, 0.05);
  EXPECT_NEAR(m.effectiveness_estimate[0], 0.0, 0.05);
  EXPECT_LT(m.max_altitude_loss_m, 3.0);
  EXPECT_GT(m.max_altitude_loss_m, 0.1);  // it must sink while the spin builds up
  EXPECT_LT(m.position_rmse_settled_m, 0.15);
  EXPECT_NEAR(m.max_altitude_loss_m, f.probe->sink_m, 1e-9);
  EXPECT_NEAR(m.position_rmse_settled_m, f.probe->settled_rmse_m(), 1e-9);
  EXPECT_EQ(f.final_mode, FtcMode::kReducedAttitude);
  EXPECT_TRUE(f.has_event("mode_switch", "reduced"));
}

// The realistic preset (EKF + mocap, IMU and telemetry 2 ms late, commands 6 ms late): with the
// latencies known (controller.ftc.latency.from_scenario, as the preset does, and the gyro up to
// 2 ms later than that, latency.gyro_uncertainty_s) the complete loss
// of rotor 1 is flown through within the targets of docs/sensing.md; with the same latencies
// undeclared (nothing predicted, the 8 ms of the rate loop left in it) the rate loop oscillates
// between the rotor limits and the vehicle falls. Measured: 2 ms of uncompensated latency is
// the margin.
TEST(FtcFlight, DeclaredLatencyCarriesTheRealisticCompleteLoss) {
  const std::vector<std::string> base = {"duration_s=25"};
  const Flight f = fly("realistic/complete_loss.yaml", base);
  const scenario::Metrics& m = f.out.metrics;
  ASSERT_TRUE(f.completed()) << m.status_reason;
  EXPECT_EQ(m.detected_rotor, 0);
  EXPECT_LT(m.max_altitude_loss_m, 5.0);
  EXPECT_LT(m.position_rmse_settled_m, 0.3);
  EXPECT_EQ(f.final_mode, FtcMode::kReducedAttitude);

  // The same latencies written out by hand: the same flight, to the bit.
  const Flight h =
      fly("realistic/complete_loss.yaml",
          {"duration_s=25", "controller.ftc.latency.from_scenario=false",
           "controller.ftc.latency.gyro_s=0.002", "controller.ftc.latency.rotor_speed_s=0.002",
           "controller.ftc.latency.actuator_s=0.005"});
  EXPECT_EQ(h.out.metrics.position_rmse_settled_m, m.position_rmse_settled_m);

  // Undeclared means nothing predicted: the preset's 2 ms of gyro-delay range is switched off
  // too (it alone would have the controller predict across the IMU's 2 ms).
  const Flight g = fly("realistic/complete_loss.yaml",
                       {"duration_s=25", "controller.ftc.latency.from_scenario=false",
                        "controller.ftc.latency.gyro_uncertainty_s=0"});
  EXPECT_FALSE(g.completed()) << "flew the preset's 8 ms of latency without predicting it";
}

// A vehicle 30% lighter in inertia than the controller's model (model_error.inertia_scale =
// 1/0.7): the first ~0.2 s of the spin-up leave a moment residual that the undeclared model
// error makes look like a second, smaller loss, and a healthy rotor is isolated. Declared
// (controller.ftc.uncertainty: inertia 0.3, mass and b 0.1), the residual those errors can
// cause is not evidence of a fault: only the failed rotor is isolated, for each rotor.
TEST(FtcFlight, DeclaredUncertaintyPreventsAFalseSecondIsolation) {
  for (int rotor = 1; rotor <= 4; ++rotor) {
    const std::vector<std::string> base = {"duration_s=14", "model_error.inertia_scale=1.4286",
                                           "faults.0.rotor=" + std::to_string(rotor)};
    const Flight plain = fly("ftc/complete_loss.yaml", base);
    EXPECT_EQ(plain.count_events("fault_detected"), 2)
        << "rotor " << rotor << ": the false isolation this test "
        << "guards against no longer happens without the declaration";
    // The isolation metrics see it as the events do: two rotors, the first the failed one.
    ASSERT_EQ(plain.out.metrics.isolated_rotors.size(), 2u) << rotor;
    EXPECT_EQ(plain.out.metrics.isolated_rotors[0], rotor - 1);
    EXPECT_EQ(plain.out.metrics.false_isolations, 1);
    EXPECT_EQ(plain.out.metrics.isolation_correct, 0.0);
    EXPECT_FALSE(plain.out.metrics.false_alarm);
    std::vector<std::string> declared = base;
    declared.insert(declared.end(), {"controller.ftc.uncertainty.inertia=0.3",
                                     "controller.ftc.uncertainty.mass=0.1",
                                     "controller.ftc.uncertainty.thrust_coefficient=0.1"});
    const Flight f = fly("ftc/complete_loss.yaml", declared);
    ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
    EXPECT_EQ(f.count_events("fault_detected"), 1) << "rotor " << rotor;
    EXPECT_EQ(f.out.metrics.detected_rotor, rotor - 1);
    EXPECT_LT(f.out.metrics.detection_delay_s, 0.05);
    EXPECT_EQ(f.out.metrics.isolated_rotors, std::vector<int>{rotor - 1});
    EXPECT_EQ(f.out.metrics.false_isolations, 0);
    EXPECT_EQ(f.out.metrics.isolation_correct, 1.0);
  }
}

// The gyro 4 ms later than the controller is told (model_error.gyro_delay_steps = 2, in the
// ideal loop otherwise): the complete loss crashes. Declared as an uncertainty of up to 4 ms
// (latency.gyro_uncertainty_s), the controller compensates the upper end and the flight
// completes and settles; compensating 4 ms on a gyro that is not late costs nothing either.
TEST(FtcFlight, AnUncertainGyroDelayIsCompensatedAtItsUpperEnd) {
  const std::vector<std::string> late = {"duration_s=20", "model_error.gyro_delay_steps=2"};
  const Flight unknown = fly("ftc/complete_loss.yaml", late);
  EXPECT_FALSE(unknown.completed()) << "the delay this test guards against no longer crashes";
  std::vector<std::string> declared = late;
  declared.push_back("controller.ftc.latency.gyro_uncertainty_s=0.004");
  const Flight f = fly("ftc/complete_loss.yaml", declared);
  ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
  EXPECT_LT(f.out.metrics.position_rmse_settled_m, 0.3);
  EXPECT_LT(f.out.metrics.max_altitude_loss_m, 6.0);
  EXPECT_EQ(f.out.metrics.false_isolations, 0);
  const Flight on_time = fly("ftc/complete_loss.yaml",
                             {"duration_s=20", "controller.ftc.latency.gyro_uncertainty_s=0.004"});
  ASSERT_TRUE(on_time.completed()) << on_time.out.metrics.status_reason;
  EXPECT_LT(on_time.out.metrics.position_rmse_settled_m, 0.3);
}

// Loading `file` with the one override `set` is refused, and the message holds every fragment.
void expect_refused(const std::string& file, const std::string& set,
                    std::initializer_list<const char*> fragments) {
  try {
    (void)scenario::load_scenario(kScenarios + file, {set});
    ADD_FAILURE() << "accepted " << set;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    for (const char* f : fragments) EXPECT_NE(what.find(f), std::string::npos) << what;
  }
}

// A vehicle whose rotors give 10 % less thrust than the controller's model says (b 10 % low),
// through a complete loss with the model uncertainty declared and the moment scale learned:
// the controller believes it has thrust it does not, so it settles a metre off (it sinks while
// the altitude integrator makes up the 10 %, and its limits are the model's). Learning the
// collective thrust scale (fdi.adapt_thrust: k_T = b / b_model, here 0.9) before the fault puts
// the thrust command and its limits in the vehicle's own terms: it settles within 0.3 m.
TEST(FtcFlight, LearnedThrustScaleCarriesAWeakerThrustCoefficient) {
  for (int rotor : {1, 3}) {
    const std::vector<std::string> base = {
        "duration_s=40",
        "faults.0.rotor=" + std::to_string(rotor),
        "model_error.thrust_coeff_scale=1.1111",
        "controller.ftc.fdi.adapt_moment=true",
        "controller.ftc.uncertainty.inertia=0.3",
        "controller.ftc.uncertainty.mass=0.1",
        "controller.ftc.uncertainty.thrust_coefficient=0.1",
        "controller.ftc.latency.gyro_uncertainty_s=0.004"};
    const Flight plain = fly("ftc/complete_loss.yaml", base);
    ASSERT_TRUE(plain.completed()) << plain.out.metrics.status_reason;
    EXPECT_GT(plain.out.metrics.position_rmse_settled_m, 0.5)
        << "rotor " << rotor << ": the shortfall this test guards against is gone without it";
    std::vector<std::string> learned = base;
    learned.push_back("controller.ftc.fdi.adapt_thrust=true");
    const Flight f = fly("ftc/complete_loss.yaml", learned);
    ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
    EXPECT_LT(f.out.metrics.position_rmse_settled_m, 0.3) << "rotor " << rotor;
    EXPECT_EQ(f.out.metrics.false_isolations, 0) << "rotor " << rotor;
  }
}

// The robust configuration (scenarios/ftc/robust_complete_loss.yaml: uncertainty declared,
// moment and thrust scales learned, the gyro up to 4 ms late, horizontal priority 2 m/s^2)
// carries a vehicle with 30 % more inertia than its model through the complete loss of each
// rotor: completed, settled within 0.3 m, no healthy rotor blamed, under 6 m of altitude lost
// (the single-error target of docs/ftc.md 6a). The default controller crashes these flights.
TEST(FtcFlight, RobustConfigurationCarriesThirtyPercentMoreInertia) {
  int default_met = 0;
  for (int rotor = 1; rotor <= 4; ++rotor) {
    const std::vector<std::string> base = {"duration_s=40", "model_error.inertia_scale=0.769",
                                           "faults.0.rotor=" + std::to_string(rotor)};
    const Flight f = fly("ftc/robust_complete_loss.yaml", base);
    const scenario::Metrics& m = f.out.metrics;
    ASSERT_TRUE(f.completed()) << "rotor " << rotor << ": " << m.status_reason;
    EXPECT_LT(m.position_rmse_settled_m, 0.3) << "rotor " << rotor;
    EXPECT_EQ(m.false_isolations, 0) << "rotor " << rotor;
    EXPECT_LT(m.max_altitude_loss_m, 6.0) << "rotor " << rotor;
    const Flight d = fly("ftc/complete_loss.yaml", base);
    default_met += d.completed() && d.out.metrics.position_rmse_settled_m < 0.3 ? 1 : 0;
  }
  EXPECT_EQ(default_met, 0) << "the default now meets the target: this test no longer shows "
                               "what the configuration buys";
}

// One of the randomised vehicles of campaigns/rotor_loss_robust.yaml (its run 44: the model's
// centre of mass 2-4 mm off, each rotor's b and d off by up to 9 %, the motors 0.8-1.7x their
// modelled bandwidth, the gyro 2 ms later than told), on the realistic preset, loses rotor 1
// completely. With rotor 1 gone and its opposite idle, only the two cross rotors (3 and 4) can
// carry the weight: sqrt(m g / (2 b)) = 6233 rpm against their 6250 rpm maximum on the S500, so
// through the spin-up they must run near full speed. Before the moment demand was clipped to
// what the rotors can give (and the cross rotors' arms within the declared centre-of-mass
// uncertainty counted at their thrust share), the spin-up's unattainable roll demand took them
// to 0-2600 rpm through the small roll moment the model gives them, and the vehicle fell 11 m
// in 1.6 s. The same vehicle then completes the flight and comes back into the 0.1 m band.
// What campaigns/rotor_loss_robust.yaml declares and learns (its set: lines), with `more`.
std::vector<std::string> robust_declaration(std::vector<std::string> more) {
  std::vector<std::string> v = {"controller.ftc.uncertainty.mass=0.1",
                                "controller.ftc.uncertainty.inertia=0.3",
                                "controller.ftc.uncertainty.rotor_thrust_coefficient=0.1",
                                "controller.ftc.uncertainty.com_offset_m=0.01",
                                "controller.ftc.latency.gyro_uncertainty_s=0.004",
                                "controller.ftc.fdi.adapt_moment=true",
                                "controller.ftc.fdi.adapt_thrust=true",
                                "model_error.rotors=[{}, {}, {}, {}]"};
  v.insert(v.end(), more.begin(), more.end());
  return v;
}

TEST(FtcFlight, ARandomisedVehicleKeepsItsCrossRotorsCarryingTheWeight) {
  const std::vector<std::string> vehicle = robust_declaration({
      "controller.ftc.fdi.restart_threshold=0.3",
      "faults.0.rotor=1",
      "faults.0.loss=1.0",
      "model_error.mass_scale=1.0402",
      "model_error.inertia_scale=1.0642",
      "model_error.rotors.0.thrust_coeff_scale=0.9964",
      "model_error.rotors.1.thrust_coeff_scale=0.9662",
      "model_error.rotors.2.thrust_coeff_scale=0.9681",
      "model_error.rotors.3.thrust_coeff_scale=1.0039",
      "model_error.rotors.0.torque_coeff_scale=1.0425",
      "model_error.rotors.1.torque_coeff_scale=0.9492",
      "model_error.rotors.2.torque_coeff_scale=1.0271",
      "model_error.rotors.3.torque_coeff_scale=0.9142",
      "model_error.rotors.0.motor_bandwidth_scale=1.4231",
      "model_error.rotors.1.motor_bandwidth_scale=1.7152",
      "model_error.rotors.2.motor_bandwidth_scale=0.7771",
      "model_error.rotors.3.motor_bandwidth_scale=1.6022",
      "model_error.com_offset_x_m=0.00239",
      "model_error.com_offset_y_m=-0.002355",
      "model_error.com_offset_z_m=-0.003663",
      "model_error.gyro_delay_steps=1"});
  std::vector<std::string> spin_up = vehicle;
  spin_up.push_back("duration_s=11");
  const Flight s = fly("realistic/fault50.yaml", spin_up, 10.1);
  ASSERT_TRUE(s.completed()) << s.out.metrics.status_reason;
  for (int i : {2, 3})
    EXPECT_GT(s.probe->late_rpm_mean(i), 0.85 * 6250.0)
        << "rotor " << i + 1 << " between 10.1 and 11 s";
  std::vector<std::string> whole = vehicle;
  whole.push_back("duration_s=40");
  const Flight f = fly("realistic/fault50.yaml", whole);
  ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
  EXPECT_TRUE(f.out.metrics.recovered);
  EXPECT_EQ(f.out.metrics.false_isolations, 0);
}

// fdi.hypothesis_bound on another randomised vehicle (run 39 of campaigns/rotor_loss_robust.yaml:
// the model's centre of mass 6 mm off in x and in y, rotors 1-3 10 % weaker in the model than
// they are). Its rotor 1 loses half its thrust. The norm test (|r| above the floor plus the
// whole bound) never fires: the bound sums every rotor's 10 % and the centre of mass on every
// axis, 38 rad/s^2 at hover, against the 41 rad/s^2 the loss leaves once rotor 1 is at full
// speed. Along rotor 1's own signature (roll) the declared errors can explain an apparent loss
// of about (2 x 10 % of a side rotor's roll + 6 mm x T / Ixx) / rotor 1's roll, 0.2-0.4, and the
// fitted loss is 0.55: the per-hypothesis test isolates rotor 1 and nothing else. The same
// vehicle healthy raises no alarm either way, over 40 s.
TEST(FtcFlight, APerHypothesisBoundDetectsAHalfLossTheNormBoundHides) {
  const std::vector<std::string> vehicle = robust_declaration({
      "duration_s=25",
      "faults.0.rotor=1",
      "model_error.mass_scale=0.99297",
      "model_error.inertia_scale=0.90219",
      "model_error.rotors.0.thrust_coeff_scale=1.1098",
      "model_error.rotors.1.thrust_coeff_scale=1.1105",
      "model_error.rotors.2.thrust_coeff_scale=1.0886",
      "model_error.rotors.3.thrust_coeff_scale=0.95155",
      "model_error.rotors.0.torque_coeff_scale=0.94464",
      "model_error.rotors.1.torque_coeff_scale=1.1082",
      "model_error.rotors.2.torque_coeff_scale=1.0099",
      "model_error.rotors.3.torque_coeff_scale=0.99688",
      "model_error.rotors.0.motor_bandwidth_scale=1.2803",
      "model_error.rotors.1.motor_bandwidth_scale=0.95747",
      "model_error.rotors.2.motor_bandwidth_scale=0.95328",
      "model_error.rotors.3.motor_bandwidth_scale=0.76311",
      "model_error.com_offset_x_m=0.0062386",
      "model_error.com_offset_y_m=0.0058825",
      "model_error.com_offset_z_m=-0.0043951"});
  std::vector<std::string> norm = vehicle, per = vehicle;
  norm.push_back("faults.0.loss=0.5");
  per.push_back("faults.0.loss=0.5");
  per.push_back("controller.ftc.fdi.hypothesis_bound=true");
  const Flight n = fly("realistic/fault50.yaml", norm);
  ASSERT_TRUE(n.completed()) << n.out.metrics.status_reason;
  EXPECT_EQ(n.count_events("fault_detected"), 0)
      << "the norm test now detects this loss: the test no longer shows what the key buys";
  const Flight f = fly("realistic/fault50.yaml", per);
  ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
  EXPECT_TRUE(f.has_event("fault_detected", "rotor 1:"));
  EXPECT_EQ(f.count_events("fault_detected"), 1);
  EXPECT_EQ(f.out.metrics.false_isolations, 0);
  EXPECT_EQ(f.out.metrics.isolation_correct, 1.0);
  for (const bool on : {false, true}) {
    std::vector<std::string> healthy = vehicle;
    healthy.push_back("faults.0.loss=0");
    healthy.push_back("duration_s=40");
    healthy.push_back(std::string("controller.ftc.fdi.hypothesis_bound=") + (on ? "true" : "false"));
    const Flight h = fly("realistic/fault50.yaml", healthy);
    ASSERT_TRUE(h.completed()) << h.out.metrics.status_reason;
    EXPECT_FALSE(h.out.metrics.false_alarm) << "hypothesis_bound " << on;
  }
}

// latency.gyro_lead_s on a randomised vehicle at the upper end of the unknown gyro delay (run 106
// of campaigns/rotor_loss_robust.yaml: the gyro 4 ms later than told, which the declared
// gyro_uncertainty_s compensates exactly; the true inertia 23 % below the model, the motors up to
// 1.5x slower than modelled). It loses rotor 2 completely. Compensating only the delay's upper
// end, the spinning hover's rate loop (60 1/s) locks into a limit cycle between the rotor limits
// (about 6 Hz) and the vehicle falls 11 m in 3 s. A prediction three control steps further
// (6 ms) while spinning holds it. The lead acts only while spinning: the same vehicle healthy
// flies the same flight to the bit with and without it.
std::vector<std::string> run106(std::vector<std::string> more) {
  std::vector<std::string> v = robust_declaration({
      "controller.ftc.fdi.restart_threshold=0.3",
      "controller.ftc.fdi.hypothesis_bound=true",
      "duration_s=40",
      "faults.0.rotor=2",
      "model_error.mass_scale=1.0747705432245382",
      "model_error.inertia_scale=1.2999920980802004",
      "model_error.rotors.0.thrust_coeff_scale=0.9751981865646452",
      "model_error.rotors.1.thrust_coeff_scale=0.9948050988138417",
      "model_error.rotors.2.thrust_coeff_scale=0.9153303497320701",
      "model_error.rotors.3.thrust_coeff_scale=1.0541650214430829",
      "model_error.rotors.0.torque_coeff_scale=1.1048000714616233",
      "model_error.rotors.1.torque_coeff_scale=0.9899534028863484",
      "model_error.rotors.2.torque_coeff_scale=0.9833377577980573",
      "model_error.rotors.3.torque_coeff_scale=1.0627730518744107",
      "model_error.rotors.0.motor_bandwidth_scale=1.3966576969781763",
      "model_error.rotors.1.motor_bandwidth_scale=1.5267638102313525",
      "model_error.rotors.2.motor_bandwidth_scale=1.0428401869932225",
      "model_error.rotors.3.motor_bandwidth_scale=1.4482565398631797",
      "model_error.com_offset_x_m=0.002158086780538716",
      "model_error.com_offset_y_m=0.00514201014876636",
      "model_error.com_offset_z_m=-0.0005306682671960203",
      "model_error.gyro_delay_steps=2",
      "seed=452899247377504"});
  v.insert(v.end(), more.begin(), more.end());
  return v;
}

TEST(FtcFlight, ALeadWhileSpinningHoldsTheRateLoopAtTheGyroDelaysUpperEnd) {
  const Flight upper = fly("realistic/fault50.yaml", run106({"faults.0.loss=1.0"}));
  EXPECT_FALSE(upper.completed()) << "the limit cycle this test guards against is gone";
  const Flight led = fly("realistic/fault50.yaml",
                         run106({"faults.0.loss=1.0", "controller.ftc.latency.gyro_lead_s=0.006"}));
  ASSERT_TRUE(led.completed()) << led.out.metrics.status_reason;
  EXPECT_TRUE(led.out.metrics.recovered);
  EXPECT_EQ(led.out.metrics.false_isolations, 0);
  const Flight healthy = fly("realistic/fault50.yaml", run106({"faults.0.loss=0.0"}));
  const Flight healthy_led = fly(
      "realistic/fault50.yaml",
      run106({"faults.0.loss=0.0", "controller.ftc.latency.gyro_lead_s=0.006"}));
  ASSERT_TRUE(healthy.completed());
  EXPECT_EQ(healthy_led.out.metrics.position_rmse_m, healthy.out.metrics.position_rmse_m);
  EXPECT_EQ(healthy_led.probe->sum_e2, healthy.probe->sum_e2);
  EXPECT_FALSE(healthy_led.out.metrics.false_alarm);
}

// fdi.adapt_rate_limit_1ps on another randomised vehicle (run 203 of the campaign at seed 31337:
// the true inertia 28 % below the model, the gyro 4 ms later than told). Before its fault the
// moment scale has learned the inertia error (k_M = 1.45 in pitch). Rotor 4 then loses half its
// thrust, and within the 50 ms before the detection freezes the fit, the fault's own residual
// carries the pitch scale from 1.45 to its 0.5 bound. With the rotor moments halved in the
// model, the monitor blames rotor 3 as well and stops it: the vehicle falls 11 m. Limited to a
// rate of 1/s, the scale moves by at most 0.05 in those 50 ms: rotor 4 alone is isolated and the
// vehicle stays within 5 cm.
TEST(FtcFlight, ARateLimitedMomentScaleDoesNotAbsorbAFaultBeforeItsDetection) {
  const std::vector<std::string> vehicle = robust_declaration({
      "controller.ftc.fdi.restart_threshold=0.3",
      "controller.ftc.fdi.hypothesis_bound=true",
      "controller.ftc.latency.gyro_lead_s=0.006",
      "duration_s=25",
      "faults.0.rotor=4",
      "faults.0.loss=0.5",
      "model_error.mass_scale=0.9464852235926974",
      "model_error.inertia_scale=1.3874211715714004",
      "model_error.rotors.0.thrust_coeff_scale=0.9314163666627764",
      "model_error.rotors.1.thrust_coeff_scale=1.0032113287152695",
      "model_error.rotors.2.thrust_coeff_scale=1.1070818703020948",
      "model_error.rotors.3.thrust_coeff_scale=0.9458152050300342",
      "model_error.rotors.0.torque_coeff_scale=1.0128102481071728",
      "model_error.rotors.1.torque_coeff_scale=0.9235949177176918",
      "model_error.rotors.2.torque_coeff_scale=0.9224383622187672",
      "model_error.rotors.3.torque_coeff_scale=1.0878009906476",
      "model_error.rotors.0.motor_bandwidth_scale=1.3373674662732664",
      "model_error.rotors.1.motor_bandwidth_scale=1.6838328083913099",
      "model_error.rotors.2.motor_bandwidth_scale=1.6111520711162126",
      "model_error.rotors.3.motor_bandwidth_scale=1.0609699391670628",
      "model_error.com_offset_x_m=0.006850216450814651",
      "model_error.com_offset_y_m=0.00018092863095668307",
      "model_error.com_offset_z_m=0.0041330802148543495",
      "model_error.gyro_delay_steps=2",
      "seed=973054927392923"});
  const Flight free = fly("realistic/fault50.yaml", vehicle);
  EXPECT_GE(free.out.metrics.false_isolations, 1)
      << "the false isolation this test guards against is gone without the limit";
  std::vector<std::string> limited = vehicle;
  limited.push_back("controller.ftc.fdi.adapt_rate_limit_1ps=1.0");
  const Flight f = fly("realistic/fault50.yaml", limited);
  ASSERT_TRUE(f.completed()) << f.out.metrics.status_reason;
  EXPECT_EQ(f.out.metrics.false_isolations, 0);
  EXPECT_EQ(f.out.metrics.isolated_rotors, std::vector<int>{3});  // 0-based: rotor 4
  EXPECT_LT(f.out.metrics.position_rmse_after_fault_m, 0.1);
}

// from_scenario and an explicit latency are refused together, naming the full key.
// Revisable isolation (fdi.clear_effectiveness): a 30 % loss of rotor 1 from 10 s that heals at
// 15 s. Isolated, then, once the rotor gives its full thrust again, its estimate climbs back to 1
// and after clear_time_s (0.5 s) at or above 0.9 the isolation is cleared and the controller
// flies nominal again. Without the key the healed rotor stays isolated. A loss that persists is
// never cleared: its estimate stays at the loss (0.5 here, over 30 s).
TEST(FtcFlight, AHealedFaultIsClearedAndALastingOneIsNot) {
  const std::vector<std::string> heal = {"faults.0.loss=0.3", "faults.0.t_end_s=15",
                                         "duration_s=25"};
  std::vector<std::string> clear = heal;
  clear.push_back("controller.ftc.fdi.clear_effectiveness=0.9");
  const Flight f = fly("paper/fault50.yaml", clear);
  const scenario::Metrics& m = f.out.metrics;
  ASSERT_TRUE(f.completed()) << m.status_reason;
  EXPECT_TRUE(f.has_event("fault_detected", "rotor 1"));
  double t_cleared = -1.0;
  for (const auto& e : f.out.events)
    if (std::string(e.kind) == "fault_cleared") t_cleared = e.t_s;
  EXPECT_GT(t_cleared, 15.5);  // at least clear_time_s after the heal
  EXPECT_LT(t_cleared, 17.0);
  EXPECT_TRUE(f.has_event("mode_switch", "no rotor isolated"));
  EXPECT_EQ(f.final_mode, FtcMode::kNominal);
  EXPECT_TRUE(m.isolated_rotors.empty());
  EXPECT_EQ(m.false_isolations, 0);
  EXPECT_FALSE(m.false_alarm);
  EXPECT_EQ(m.isolation_correct, 1.0);  // rotor 1 was the one isolated, then cleared
  ASSERT_EQ(m.effectiveness_estimate.size(), 4u);
  for (double e : m.effectiveness_estimate) EXPECT_NEAR(e, 1.0, 0.05);
  EXPECT_LT(f.probe->final_error_m, 0.05);

  const Flight kept = fly("paper/fault50.yaml", heal);
  ASSERT_TRUE(kept.completed());
  EXPECT_EQ(kept.count_events("fault_cleared"), 0);
  EXPECT_NE(kept.final_mode, FtcMode::kNominal);
  EXPECT_EQ(kept.out.metrics.isolated_rotors, std::vector<int>{0});

  const Flight lasting = fly("paper/fault50.yaml", {"controller.ftc.fdi.clear_effectiveness=0.9"});
  ASSERT_TRUE(lasting.completed());
  EXPECT_EQ(lasting.count_events("fault_cleared"), 0);
  EXPECT_EQ(lasting.out.metrics.isolated_rotors, std::vector<int>{0});
  EXPECT_NEAR(lasting.out.metrics.effectiveness_estimate[0], 0.5, 0.05);
}

TEST(FtcFlight, LatencyFromScenarioAndAnExplicitValueAreRefused) {
  expect_refused("realistic/complete_loss.yaml", "controller.ftc.latency.gyro_s=0.002",
                 {"controller.ftc.latency.gyro_s", "from_scenario"});
}

// Bad ftc keys are caught by the loader with the full key.
TEST(FtcFlight, BadKeyNamesTheFullKey) {
  expect_refused("ftc/complete_loss.yaml", "controller.ftc.fdi.persistence=0",
                 {"controller.ftc.fdi.persistence", "[1, 1000]"});
  // yaw_acai_margin above yaw_acai_return
  expect_refused("ftc/complete_loss.yaml", "controller.ftc.yaw_acai_margin=0.1",
                 {"controller.ftc.yaw_acai_margin"});
}

}  // namespace
}  // namespace rotorftc::ftc_testing
