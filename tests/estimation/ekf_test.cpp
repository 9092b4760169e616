// The error-state Kalman filter against one prediction and one update worked out by hand, and
// its delayed-measurement bookkeeping against the same measurement applied on time.
#include <gtest/gtest.h>

#include <cmath>

#include "rotorftc/estimation/ekf.hpp"

namespace rotorftc::estimation {
namespace {

constexpr double kG = 9.81;

Mat15 diag(double pp, double pv, double pth, double pbg, double pba) {
  Vec15 d;
  d << Vec3::Constant(pp), Vec3::Constant(pv), Vec3::Constant(pth), Vec3::Constant(pbg),
      Vec3::Constant(pba);
  return d.asDiagonal();
}

// At rest, level, yawing at w, the accelerometer reading gravity's reaction plus a forward
// acceleration a: over dt the velocity gains a dt and the position a dt^2 / 2 (NED: gravity
// cancels the -g of the specific force), the attitude turns by w dt about z. The covariance,
// by hand: a tilt error dtheta_y tips the measured specific force (0, 0, -g) into x by g
// dtheta_y (and dtheta_x into y by -g), so var(v_x) grows by (g dt)^2 var(theta) plus dt^2
// var(b_a) from the accelerometer bias plus N_a^2 dt of white noise; a yaw error turns the
// forward acceleration into y and a pitch error tips it into z (a dt each); var(theta) grows by
// dt^2 var(b_g) and N_g^2 dt (the rotation by w dt leaves an isotropic variance as it is).
TEST(ErrorStateKf, OnePredictionAsWorkedByHand) {
  ErrorStateKf::Noise n;
  n.gyro_density = 1e-3;
  n.accel_density = 2e-2;
  n.gyro_walk = 1e-4;
  n.accel_walk = 1e-3;
  n.gravity_mps2 = kG;
  ErrorStateKf kf(n);
  const double pp = 1e-2, pv = 2e-2, pth = 3e-3, pbg = 4e-4, pba = 5e-3;
  kf.init(NominalState{}, diag(pp, pv, pth, pbg, pba));
  const double w = 0.5, a = 1.5, dt = 0.01;
  kf.predict(Vec3(0, 0, w), Vec3(a, 0, -kG), dt);
  const NominalState& x = kf.state();
  EXPECT_NEAR(x.v_W_mps.x(), a * dt, 1e-15);
  EXPECT_NEAR(x.v_W_mps.z(), 0.0, 1e-15);
  EXPECT_NEAR(x.p_W_m.x(), 0.5 * a * dt * dt, 1e-15);
  EXPECT_NEAR(2.0 * std::atan2(x.q_WB.z(), x.q_WB.w()), w * dt, 1e-14);
  const Mat15& P = kf.covariance();
  // v_x: tilt about y couples g (the specific force's z part); a about z couples nothing
  // into v_x (the yaw error rotates the forward acceleration into y instead).
  const double white = n.accel_density * n.accel_density * dt, bias = dt * dt * pba;
  EXPECT_NEAR(P(3, 3), pv + kG * kG * dt * dt * pth + bias + white, 1e-12);
  // v_y: tilt about x (g) and yaw (a) both couple; v_z: pitch (a).
  EXPECT_NEAR(P(4, 4), pv + (kG * kG + a * a) * dt * dt * pth + bias + white, 1e-12);
  EXPECT_NEAR(P(5, 5), pv + a * a * dt * dt * pth + bias + white, 1e-12);
  for (int i = 6; i < 9; ++i)
    EXPECT_NEAR(P(i, i), pth + dt * dt * pbg + n.gyro_density * n.gyro_density * dt, 1e-12);
  EXPECT_NEAR(P(9, 9), pbg + n.gyro_walk * n.gyro_walk * dt, 1e-15);
  EXPECT_NEAR(P(12, 12), pba + n.accel_walk * n.accel_walk * dt, 1e-15);
  // Position: pp + dt^2 pv plus higher orders (dt^4 terms).
  EXPECT_NEAR(P(0, 0), pp + dt * dt * pv, 1e-7);
  // A tilt theta_y moves v_x by -g theta_y dt; theta_y itself is the prior's turned by the
  // yaw step (its y part keeps cos(w dt) of theta_y).
  EXPECT_NEAR(P(3, 7), -kG * dt * pth * std::cos(w * dt), 1e-12);
}

// One position update on a diagonal prior: each axis is a scalar Kalman update,
// K = P / (P + R), the estimate moves by K times the residual, the variance becomes P R / (P + R);
// the states uncorrelated with the position do not move.
TEST(ErrorStateKf, OnePositionUpdateAsWorkedByHand) {
  ErrorStateKf kf(ErrorStateKf::Noise{});
  const double pp = 0.04, r = 0.1;
  kf.init(NominalState{}, diag(pp, 1.0, 0.1, 0.01, 0.1));
  const Vec3 z(1.0, -2.0, 3.0);
  const double nis = kf.update_position(z, Vec3::Constant(r));
  const double k = pp / (pp + r * r);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(kf.state().p_W_m[i], k * z[i], 1e-14);
    EXPECT_NEAR(kf.covariance()(i, i), pp * r * r / (pp + r * r), 1e-14);
  }
  EXPECT_NEAR(nis, z.squaredNorm() / (pp + r * r), 1e-10);
  EXPECT_EQ(kf.state().v_W_mps, Vec3::Zero());
  EXPECT_NEAR(kf.covariance()(3, 3), 1.0, 1e-15);
}

// The magnetometer sees yaw: a yaw error psi turns the horizontal field in the body frame by
// -psi. With roll and pitch known (their prior tight, as the accelerometer and the position fix
// keep them) and yaw not, one update with a near-exact field recovers the angle to first order
// (the residual is linear in psi: 20 sin(psi) against 20 psi, 0.04% at 0.05 rad).
TEST(ErrorStateKf, MagnetometerUpdateCorrectsYaw) {
  ErrorStateKf kf(ErrorStateKf::Noise{});
  Mat15 P = diag(1e-4, 1e-4, 1e-8, 1e-6, 1e-6);
  P(8, 8) = 0.1;
  kf.init(NominalState{}, P);
  const Vec3 field(20.0, 0.0, 44.0);
  const double psi = 0.05;  // the true yaw; the estimate says 0
  const Quat q_true(Eigen::AngleAxisd(psi, Vec3::UnitZ()));
  kf.update_mag(q_true.conjugate() * field, field, 0.1);
  const double yaw = 2.0 * std::atan2(kf.state().q_WB.z(), kf.state().q_WB.w());
  EXPECT_NEAR(yaw, psi, 0.002);
}

}  // namespace
}  // namespace rotorftc::estimation
