// The estimators in the loop: the EKF is consistent (its normalised estimation error squared
// inside the chi-square bounds over 20 seeds in a healthy hover), it recovers after a 2 s GPS
// outage, and every controller flies on every estimator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rotorftc/estimation/ekf.hpp"
#include "rotorftc/scenario/flight.hpp"

namespace rotorftc::scenario {
namespace {

/// The q quantile of chi-square with k degrees of freedom (Wilson and Hilferty 1931).
double chi2_quantile(double k, double z) {
  const double c = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

const estimation::EkfEstimator& ekf_of(const Flight& f) {
  return dynamic_cast<const estimation::EkfEstimator&>(f.estimator());
}

// 20 seeds of a 20 s hover on the EKF with motion capture (10 ms late) and a magnetometer. At
// each sampled instant from 5 s on, the mean over the seeds of e' P^-1 e (e: position, velocity
// and attitude error, 9 states) is, for a consistent filter, chi-square(20 * 9) / 20: inside
// its 95% band at about 95% of the instants.
struct NeesResult {
  double inside_fraction = 0.0, mean = 0.0, lo = 0.0, hi = 0.0;
  bool all_completed = true;
};

NeesResult hover_nees(const std::vector<std::string>& extra) {
  std::vector<std::string> keys = {"trajectory.type=hover", "duration_s=20", "log.rate_hz=0",
                                   "estimator.type=ekf", "sensors.position.source=mocap",
                                   "sensors.mag.rate_hz=50"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  const Scenario s = default_scenario(keys);
  const FlightBuilder b(s);
  const int seeds = 20, every = 100;  // a sample every 0.2 s
  std::vector<double> sum;
  NeesResult r;
  for (int seed = 1; seed <= seeds; ++seed) {
    Flight f(b, Pilot::kController);
    f.reset(static_cast<std::uint64_t>(seed));
    std::size_t k = 0;
    for (long step = 0; !f.done(); ++step) {
      f.fly();
      if (f.done() || step % every != 0 || f.stepper().t_s() < 5.0) continue;
      const model::PlantState& x = f.stepper().state();
      const auto& kf = ekf_of(f).filter();
      const Eigen::Matrix<double, 9, 1> e =
          estimation::ErrorStateKf::error9(kf.state(), x.p_W_m, x.v_W_mps, x.q_WB);
      const Eigen::Matrix<double, 9, 9> P = kf.covariance().topLeftCorner<9, 9>();
      if (sum.size() <= k) sum.push_back(0.0);
      sum[k++] += e.dot(P.ldlt().solve(e));
    }
    r.all_completed = r.all_completed && f.stepper().status() == sim::Status::kCompleted;
  }
  r.lo = chi2_quantile(seeds * 9.0, -1.96) / seeds;
  r.hi = chi2_quantile(seeds * 9.0, 1.96) / seeds;
  int inside = 0;
  for (double v : sum) {
    inside += v / seeds >= r.lo && v / seeds <= r.hi;
    r.mean += v / seeds / static_cast<double>(sum.size());
  }
  r.inside_fraction = sum.empty() ? 0.0 : inside / static_cast<double>(sum.size());
  return r;
}

TEST(EkfConsistency, NeesInsideItsChiSquareBoundsOver20SeedsInAHealthyHover) {
  const NeesResult r = hover_nees({});
  ASSERT_TRUE(r.all_completed);
  // Measured: 0.84 of the 75 instants inside, mean 8.10 in [7.24, 10.95]. The instants are 0.2 s
  // apart, shorter than the filter's settling, so they are correlated and the fraction scatters
  // more than a binomial 95% would; the mistuned filters below give < 0.5.
  EXPECT_GE(r.inside_fraction, 0.75)
      << "mean NEES " << r.mean << ", band [" << r.lo << ", " << r.hi << "]";
  EXPECT_GT(r.mean, r.lo);
  EXPECT_LT(r.mean, r.hi);
}

// The same check fails for a filter that is wrong about its own noise: told the IMU is 10 times
// quieter than it is (process noise x 0.1, over-confident) its NEES leaves the band above, told
// it is 10 times noisier (under-confident) below. So the test above can fail. Measured: mean
// NEES 345 and 3.7 against the band [7.2, 11.0], no instant inside for either.
TEST(EkfConsistency, NeesCheckRejectsAMistunedFilter) {
  const NeesResult over = hover_nees({"estimator.ekf.process_noise_scale=0.1"});
  std::printf("over-confident: mean NEES %.2f, inside %.2f\n", over.mean, over.inside_fraction);
  EXPECT_GT(over.mean, over.hi) << "over-confident filter passed: mean NEES " << over.mean;
  EXPECT_LT(over.inside_fraction, 0.5);
  const NeesResult under = hover_nees({"estimator.ekf.process_noise_scale=10"});
  std::printf("under-confident: mean NEES %.2f, inside %.2f\n", under.mean, under.inside_fraction);
  EXPECT_LT(under.mean, under.lo) << "under-confident filter passed: mean NEES " << under.mean;
  EXPECT_LT(under.inside_fraction, 0.5);
}

// GPS drops out for 2 s in a hover: the position uncertainty grows while it is out, and within
// 3 s of its return the filter is back where it was (its uncertainty, and the error inside 3
// sigma of it).
TEST(EkfConsistency, RecoversAfterA2sGpsOutage) {
  const Scenario s = default_scenario(
      {"trajectory.type=hover", "duration_s=16", "log.rate_hz=0", "estimator.type=ekf",
       "sensors.position.source=gps", "sensors.position.outage_start_s=8",
       "sensors.position.outage_duration_s=2", "sensors.mag.rate_hz=50"});
  const FlightBuilder b(s);
  Flight f(b, Pilot::kController);
  f.reset(3);
  double sigma_before = 0, sigma_out = 0, sigma_after = 0, err_after = 0;
  while (!f.done()) {
    f.fly();
    const double t = f.stepper().t_s();
    const auto& kf = ekf_of(f).filter();
    const double sigma = std::sqrt(kf.covariance()(0, 0));
    if (std::fabs(t - 7.9) < 1e-6) sigma_before = sigma;
    if (std::fabs(t - 10.05) < 1e-6) sigma_out = sigma;
    if (std::fabs(t - 13.0) < 1e-6) {
      sigma_after = sigma;
      err_after = std::fabs(kf.state().p_W_m.x() - f.stepper().state().p_W_m.x());
    }
  }
  ASSERT_EQ(f.stepper().status(), sim::Status::kCompleted);
  EXPECT_GT(sigma_out, 2.0 * sigma_before);
  EXPECT_LT(sigma_after, 1.5 * sigma_before);
  EXPECT_LT(err_after, 3.0 * sigma_after);
}

// Every controller flies the helix on each estimator with motion capture: it completes, tracks
// within 10 cm (15 cm on the complementary filter, whose accelerometer tilt reference is off by
// the helix's turn), and the estimate it flew on is within 2 cm (5 cm) of the truth.
TEST(EstimatorInTheLoop, EveryControllerOnEveryEstimatorFliesTheHelix) {
  for (const char* est : {"ekf", "complementary"})
    for (const char* ctl : {"indi_mrac", "indi", "ftc_indi", "ndi", "pid"}) {
      const Scenario s =
          default_scenario({"duration_s=15", "log.rate_hz=0", std::string("estimator.type=") + est,
                            std::string("controller.type=") + ctl, "sensors.position.source=mocap",
                            "sensors.mag.rate_hz=50", "trajectory.helix.centre_m=[0, 0, -10]"});
      const RunOutput r = run_scenario(s);
      EXPECT_EQ(r.metrics.status, "completed") << est << " " << ctl;
      const bool ekf = std::string(est) == "ekf";
      EXPECT_LT(r.metrics.position_rmse_m, ekf ? 0.1 : 0.15) << est << " " << ctl;
      EXPECT_LT(r.metrics.estimate_position_rmse_m, ekf ? 0.02 : 0.05) << est << " " << ctl;
      EXPECT_GT(r.metrics.estimate_position_rmse_m, 0.0) << est << " " << ctl;
    }
}

// Every estimator gives the controller the specific force at the centre of mass, not at the
// IMU. The realistic preset's IMU sits 3 cm forward; in the spinning hover after a complete
// loss (about 14 rad/s about an axis tilted some 0.45 rad) its accelerometer also reads the
// centripetal term omega x (omega x r), about 1 m/s^2 in the mean, which a thrust loop or a
// thrust residual would take for thrust. Over 5 s of the steady spin the mean difference to
// the plant's true specific force at the centre of mass stays below 0.15 m/s^2 (noise and the
// filters' bias estimates), while the raw reading's is above 0.5 m/s^2.
TEST(EstimatorInTheLoop, AccelerometerIsMovedToTheCentreOfMassForEveryEstimator) {
  for (const char* est : {"truth", "ekf", "complementary"}) {
    const Scenario s = load_scenario(
        std::string(ROTORFTC_SOURCE_DIR) + "/scenarios/realistic/complete_loss.yaml",
        {"duration_s=30", "log.rate_hz=0", "sensors.imu.delay_s=0",
         std::string("estimator.type=") + est});
    const FlightBuilder b(s);
    Flight f(b, Pilot::kController);
    f.reset(7);
    Vec3 e_sum = Vec3::Zero(), raw_sum = Vec3::Zero();
    long n = 0;
    while (!f.done()) {
      f.fly();
      if (f.done() || f.stepper().t_s() < 25.0) continue;
      const Vec3 truth = f.stepper().specific_force_B();
      e_sum += f.estimate().accel_B_mps2 - truth;
      raw_sum += f.sensors().imu.accel_B_mps2 - truth;
      ++n;
    }
    ASSERT_EQ(f.stepper().status(), sim::Status::kCompleted) << est;
    ASSERT_GT(n, 2000) << est;
    EXPECT_LT((e_sum / n).norm(), 0.15) << est;
    EXPECT_GT((raw_sum / n).norm(), 0.5) << est << ": the lever arm this test needs is not there";
  }
}

}  // namespace
}  // namespace rotorftc::scenario

namespace rotorftc::scenario {
namespace {

// The bool this issue replaced is refused, from --set and from a file, naming the new keys.
TEST(SensorKeys, MeasuredRotorSpeedIsRefusedWithTheTelemetryKeys) {
  for (const char* set :
       {"sensors.measured_rotor_speed=true", "sensors={measured_rotor_speed: true}"}) {
    try {
      default_scenario({set});
      FAIL() << "accepted " << set;
    } catch (const text::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("sensors.measured_rotor_speed"), std::string::npos) << m;
      EXPECT_NE(m.find("sensors.rotor_speed.rate_hz"), std::string::npos) << m;
      EXPECT_NE(m.find("sensors.rotor_speed.delay_s"), std::string::npos) << m;
      EXPECT_NE(m.find("sensors.rotor_speed.noise_rpm"), std::string::npos) << m;
    }
  }
}

}  // namespace
}  // namespace rotorftc::scenario
