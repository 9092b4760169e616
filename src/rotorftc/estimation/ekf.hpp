#pragma once
// estimator.type = ekf: an error-state (multiplicative) extended Kalman filter on the IMU
// (Sola, "Quaternion kinematics for the error-state Kalman filter", 2017, Sec. 7, with the
// attitude error in the body frame). The nominal state is position and velocity (NED),
// attitude q_WB, gyro bias and accelerometer bias; the error state is their 15 deviations
// [dp, dv, dtheta, dbg, dba]. Each IMU sample predicts (the mean of the last two samples held
// over their interval); a position fix, a GPS velocity fix and a magnetometer sample update.
// Delayed measurements: the filter keeps the state and covariance of the last kHistory IMU steps
// with the IMU inputs between them; a measurement taken at t_m is applied to the state at t_m,
// then the steps since are predicted again with their stored inputs (rewind and replay), so the
// update is exactly the one the measurement would have made on time. docs/sensing.md.
#include <vector>

#include "rotorftc/estimation/estimator.hpp"
#include "rotorftc/estimation/params.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sensors/magnetometer.hpp"
#include "rotorftc/sensors/position_fix.hpp"

namespace rotorftc::estimation {

using Mat15 = Eigen::Matrix<double, 15, 15>;
using Vec15 = Eigen::Matrix<double, 15, 1>;

struct NominalState {
  Vec3 p_W_m = Vec3::Zero();
  Vec3 v_W_mps = Vec3::Zero();
  Quat q_WB = Quat::Identity();
  Vec3 gyro_bias_radps = Vec3::Zero();
  Vec3 accel_bias_mps2 = Vec3::Zero();
};

/// The filter itself, without time bookkeeping (tested on its own).
class ErrorStateKf {
 public:
  struct Noise {
    double gyro_density = 0.0;   // rad/s/sqrt(Hz)
    double accel_density = 0.0;  // m/s^2/sqrt(Hz)
    double gyro_walk = 0.0;      // rad/s^2/sqrt(Hz)
    double accel_walk = 0.0;     // m/s^3/sqrt(Hz)
    Vec3 imu_position_m = Vec3::Zero();  // lever arm: the centripetal term is removed
    double gravity_mps2 = 9.81;
  };
  explicit ErrorStateKf(const Noise& noise) : n_(noise) {}
  void init(const NominalState& x, const Mat15& P) {
    x_ = x;
    P_ = P;
  }
  /// Propagates over dt with body rate gyro - bg and specific force accel - ba (held): the
  /// nominal state exactly for constant inputs (rotation by the exponential map), the
  /// covariance with the first-order transition matrix and Q = diag(0, sa^2 dt, sg^2 dt,
  /// wg^2 dt, wa^2 dt).
  void predict(const Vec3& gyro, const Vec3& accel, double dt);
  /// z = p + noise (per-axis sigma). Returns the normalised innovation squared.
  double update_position(const Vec3& z, const Vec3& sigma);
  /// z = v + noise.
  double update_velocity(const Vec3& z, double sigma);
  /// z = R^T field_W + noise.
  double update_mag(const Vec3& z, const Vec3& field_W, double sigma);
  const NominalState& state() const { return x_; }
  const Mat15& covariance() const { return P_; }
  const Noise& noise() const { return n_; }
  /// The position, velocity and attitude error of the estimate against `truth`, in the filter's
  /// error coordinates (dtheta: q_est^-1 q_true as a rotation vector).
  static Eigen::Matrix<double, 9, 1> error9(const NominalState& est, const Vec3& p,
                                            const Vec3& v, const Quat& q);

 private:
  double update3(const Vec3& residual, const Eigen::Matrix<double, 3, 15>& H, const Vec3& r_var);
  Noise n_;
  NominalState x_;
  Mat15 P_ = Mat15::Identity();
};

/// The estimator stage around the filter: IMU sample bookkeeping, the history for delayed
/// measurements, the outputs.
class EkfEstimator final : public Estimator {
 public:
  static constexpr int kHistory = 256;  // IMU steps kept (0.5 s at 500 Hz)
  EkfEstimator(const EkfParams& params, const sensors::ImuParams& imu,
               const sensors::PositionFixParams& fix, const sensors::MagParams& mag,
               double gravity_mps2);
  const char* name() const override { return "ekf"; }
  void reset(const EstimatorInput& in, StateEstimate* out) override;
  void update(const EstimatorInput& in, StateEstimate* out) override;
  const ErrorStateKf& filter() const { return kf_; }

 private:
  struct Step {
    double t_s;
    NominalState x;
    Mat15 P;
    Vec3 gyro, accel;  // the inputs that predicted into this step from the one before
    double dt;
  };
  Step& at(int k) { return hist_[static_cast<std::size_t>((head_ + k) % kHistory)]; }
  void push(double t_s, const Vec3& gyro, const Vec3& accel, double dt);
  int find(double t_s);  // the newest step at or before t_s (0 when all are later)
  void replay_from(int k);
  void write(const sensors::SensorFrame& f, StateEstimate* out) const;

  EkfParams p_;
  sensors::PositionFixParams fix_;
  sensors::MagParams mag_;
  ErrorStateKf kf_;
  std::vector<Step> hist_;  // ring of kHistory steps, sized once
  int head_ = 0, count_ = 0;
  long imu_seen_ = 0, fix_seen_ = 0, mag_seen_ = 0;
  Vec3 last_gyro_ = Vec3::Zero(), last_accel_ = Vec3::Zero();
  double last_t_s_ = 0.0;
};

}  // namespace rotorftc::estimation
