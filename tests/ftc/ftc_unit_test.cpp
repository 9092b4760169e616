// Unit tests of the ftc_indi blocks: WLS allocation, the residual-bank FDI and estimator on a
// synthetic plant, the spinning equilibrium against a hand computation, the controller's
// interface contract (no allocation per step, events, telemetry).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../support/allocation_counter.hpp"
#include "rotorftc/control/ftc/ftc_indi_controller.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/airframe.hpp"
#include "rotorftc/model/multirotor.hpp"

namespace rotorftc::control::ftc {
namespace {

const model::VehicleParams kVehicle;             // the S500
constexpr double kB = 7.89 / (6250.0 * 6250.0);  // b (N/rpm^2), paper Sec. 2e
constexpr double kL = 0.243;                     // arm (m)
constexpr double kW2max = 6250.0 * 6250.0;

TEST(FtcModel, PlusGeometryGivesThePaperEq7) {
  const model::Airframe a(kVehicle);
  ASSERT_EQ(a.n_rotors(), 4);
  // Eq. 7 by hand: column i is [b, -y_i b, x_i b, s_i d] for rotor 1 right (+y, ccw), 2 left
  // (ccw), 3 front (+x, cw), 4 rear (cw).
  const double d = kVehicle.torque_coeff_Nm_per_rpm2;
  const double K[4][4] = {
      {kB, kB, kB, kB}, {-kL * kB, kL * kB, 0, 0}, {0, 0, kL * kB, -kL * kB}, {d, d, -d, -d}};
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a.B()(r, i), K[r][i], 1e-20) << r << "," << i;
  EXPECT_NEAR(a.position_m(0).y(), kL, 1e-12);
  EXPECT_NEAR(a.position_m(2).x(), kL, 1e-12);
  EXPECT_EQ(opposite_rotor(a, 0), 1);
  EXPECT_EQ(opposite_rotor(a, 3), 2);
}

TEST(FtcWls, FeasibleWrenchIsReproduced) {
  const model::Airframe a(kVehicle);
  WlsAllocator w(a, WlsParams{});
  const Wrench U(16.0, 0.2, -0.3, 0.05);
  const WlsResult& r = w.allocate(U, WlsParams{}.weights(), RotorVector::Constant(4, 0.5));
  EXPECT_TRUE(r.converged);
  // Exact up to the small regularisation.
  EXPECT_NEAR(r.wrench[0], U[0], 1e-3);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(r.wrench[k], U[k], 2e-4) << k;
}

TEST(FtcWls, BoundsHoldForRandomWrenches) {
  const model::Airframe a(kVehicle);
  WlsAllocator w(a, WlsParams{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> T(0, 40), M(-3, 3), Z(-0.6, 0.6), E(0, 1);
  for (int k = 0; k < 2000; ++k) {
    RotorVector e(4);
    for (int i = 0; i < 4; ++i) e[i] = E(rng);
    w.set_effectiveness(e);
    const WlsResult& r = w.allocate(Wrench(T(rng), M(rng), M(rng), Z(rng)), WlsParams{}.weights(),
                                    RotorVector::Constant(4, 0.5));
    for (int i = 0; i < 4; ++i) {
      EXPECT_GE(r.u[i], 0.0);
      EXPECT_LE(r.u[i], 1.0);
      EXPECT_LE(r.omega_cmd_rpm[i], 6250.0 + 1e-9);
    }
  }
}

// 50% loss on rotor 1: with every moment zero the thrust is at most 4 b e Omega_max^2 = 15.78 N
// (Mx = 0 forces e1 w1 = w2, Mz = 0 then w3 + w4 = 2 e1 w1). Asked for 20 N, the allocation must
// keep roll and pitch, exceed that ceiling and give up yaw instead.
TEST(FtcWls, FiftyPercentGivesUpYawBeforeThrustAndRollPitch) {
  const model::Airframe a(kVehicle);
  WlsAllocator w(a, WlsParams{});
  RotorVector e = RotorVector::Ones(4);
  e[0] = 0.5;
  w.set_effectiveness(e);
  const double ceiling_yaw_held = 4.0 * kB * 0.5 * kW2max;
  EXPECT_NEAR(ceiling_yaw_held, 15.78, 0.005);
  const WlsResult& r =
      w.allocate(Wrench(20.0, 0, 0, 0), WlsParams{}.weights(), RotorVector::Constant(4, 0.5));
  EXPECT_GT(r.wrench[0], 19.9);         // thrust kept
  EXPECT_NEAR(r.wrench[1], 0.0, 2e-3);  // roll kept
  EXPECT_NEAR(r.wrench[2], 0.0, 2e-3);  // pitch kept
  EXPECT_LT(r.wrench[3], -0.02);        // yaw given up (the cw pair works harder)
  // Yaw weight zero: the largest thrust with roll and pitch balanced is rotors 3, 4 at max and
  // e1 w1 = w2 = 0.5 w_max: b (0.5 + 0.5 + 1 + 1) w_max = 23.67 N.
  const WlsResult& r2 =
      w.allocate(Wrench(40.0, 0, 0, 0), Wrench(1, 300, 300, 0), RotorVector::Ones(4));
  EXPECT_NEAR(r2.wrench[0], 3.0 * kB * kW2max, 0.02);
}

// ---------------------------------------------------------------------------------------------
// FDI and estimation on a synthetic plant: the true rigid body (MultirotorPlant) hovering with
// rotor speeds that wander (so the controller's commands are not needed), a step loss on one
// rotor, the gyro and accelerometer it would measure with the paper scenario's noise.
struct Synthetic {
  double detect_t = -1.0;
  int rotor = -1;
  RotorVector e_hat;
  bool false_alarm_before = false;
  Vec3 moment_scale = Vec3::Ones();
  Vec3 moment_scale_at_detection = Vec3::Ones();
  double thrust_scale = 1.0, thrust_scale_at_detection = 1.0;
  double residual_bound = 0.0;
};

Synthetic run_synthetic(int fault_rotor, double loss, double t_fault, double duration,
                        std::uint64_t seed, const model::VehicleParams& model = kVehicle,
                        const FaultMonitorParams& fdi = FaultMonitorParams{}) {
  const model::MultirotorPlant plant(kVehicle);
  const model::Airframe a(model);  // the monitor's model of the plant
  const double dt = 2e-3;
  FaultMonitor mon(a, fdi, dt);
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::normal_distribution<double> N(0.0, 1.0);
  const double gs = 1e-3 / std::sqrt(dt), as = 2e-2 / std::sqrt(dt);
  model::PlantState s = plant.hover_state(Vec3(0, 0, -10));
  mon.reset(Vec3::Zero(), RotorVector(s.rotor_speed_rpm), -9.81);
  Synthetic out;
  model::PlantInput in;
  // The pilot mixes with the plant's own effectiveness (healthy, square), so that a model with
  // another b does not leave the vehicle short of thrust and falling into its drag.
  const Eigen::Matrix4d B_inv = Eigen::Matrix4d(model::Airframe(kVehicle).B()).inverse();
  for (int k = 0; k * dt < duration; ++k) {
    const double t = k * dt;
    // A naive "pilot" that knows nothing of the fault: healthy mixer, attitude PD and a
    // wandering thrust and yaw (excitation). It is not the controller under test.
    const Vec3 att = 2.0 * s.q_WB.vec() * (s.q_WB.w() >= 0 ? 1.0 : -1.0);
    const Vec3 M = -kVehicle.inertia_kgm2.cwiseProduct(40.0 * att + 12.0 * s.omega_B_radps) +
                   Vec3(0.02 * std::sin(5 * t), 0.02 * std::sin(3 * t + 1), 0.03 * std::sin(2 * t));
    const double T = 15.7 * (1.0 + 0.1 * std::sin(1.3 * t));
    const Eigen::Vector4d w2 = B_inv * Wrench(T, M.x(), M.y(), M.z());
    in.rotor_cmd_rpm = RotorVector(4);
    for (int i = 0; i < 4; ++i) in.rotor_cmd_rpm[i] = std::sqrt(std::clamp(w2[i], 0.0, kW2max));
    in.effectiveness = RotorVector::Ones(4);
    if (t >= t_fault) in.effectiveness[fault_rotor] = 1.0 - loss;
    model::StateVector x = model::pack(s);
    for (int j = 0; j < 2; ++j) {  // RK4 at 1 ms
      const double h = dt / 2;
      const auto k1 = plant.derivative(x, in);
      const auto k2 = plant.derivative(x + 0.5 * h * k1, in);
      const auto k3 = plant.derivative(x + 0.5 * h * k2, in);
      const auto k4 = plant.derivative(x + h * k3, in);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      x.segment<4>(6).normalize();
    }
    s = model::unpack(x, 4);
    const Vec3 gyro = s.omega_B_radps + gs * Vec3(N(rng), N(rng), N(rng));
    const Vec3 acc = plant.specific_force_B(s, in) + as * Vec3(N(rng), N(rng), N(rng));
    mon.update(t + dt, gyro, acc, RotorVector(s.rotor_speed_rpm));
    if (mon.status().new_fault >= 0 && out.rotor < 0) {
      out.rotor = mon.status().new_fault;
      out.moment_scale_at_detection = mon.moment_scale();
      out.thrust_scale_at_detection = mon.thrust_scale();
      out.detect_t = t + dt;
      if (t < t_fault) out.false_alarm_before = true;
    }
  }
  out.e_hat = mon.effectiveness();
  out.moment_scale = mon.moment_scale();
  out.thrust_scale = mon.thrust_scale();
  out.residual_bound = mon.status().residual_bound;
  return out;
}

TEST(FtcFdi, SyntheticPlantRightRotorAndEstimate) {
  for (int rotor = 0; rotor < 4; ++rotor) {
    for (double loss : {0.3, 0.6, 1.0}) {
      const Synthetic r = run_synthetic(rotor, loss, 1.0, 1.6, 7 + rotor);
      EXPECT_FALSE(r.false_alarm_before);
      EXPECT_EQ(r.rotor, rotor) << "loss " << loss;
      EXPECT_LT(r.detect_t - 1.0, loss >= 0.99 ? 0.05 : 0.25)
          << "rotor " << rotor << " loss " << loss;
      for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(r.e_hat[i], i == rotor ? 1.0 - loss : 1.0, 0.03)
            << rotor << " " << loss << " " << i;
    }
  }
}

TEST(FtcFdi, SyntheticPlantNoFaultNoAlarm) {
  const Synthetic r = run_synthetic(0, 0.0, 1e9, 20.0, 11);
  EXPECT_EQ(r.rotor, -1);
}

// Moment adaptation: a model whose inertia is s times the plant's predicts 1/s of the angular
// acceleration the rotors really give (I_model^-1 B w = (1/s) I^-1 B w), so the learned per-axis
// scale must be s (Euler terms are second order at the pilot's small rates). With the exact
// model it stays at 1; without adapt_moment it is never moved. The pilot's excitation is about
// 0.1-1 rad/s^2 after the high-pass, so the excitation floor is lowered for it.
TEST(FtcFdi, MomentScaleLearnsAnInertiaError) {
  FaultMonitorParams fdi;
  fdi.adapt_moment = true;
  fdi.adapt_min_excitation_radps2 = 0.05;
  for (double s : {0.7, 1.0, 1.43}) {
    model::VehicleParams m = kVehicle;
    m.inertia_kgm2 *= s;
    const Synthetic r = run_synthetic(0, 0.0, 1e9, 8.0, 5, m, fdi);
    EXPECT_EQ(r.rotor, -1) << s;
    // Roll and pitch (the pilot's yaw moments stay below the excitation floor: yaw is held).
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(r.moment_scale[k], s, 0.05 * s) << s << " axis " << k;
  }
  model::VehicleParams m = kVehicle;
  m.inertia_kgm2 *= 0.7;
  const Synthetic off = run_synthetic(0, 0.0, 1e9, 8.0, 5, m, FaultMonitorParams{});
  EXPECT_EQ(off.moment_scale, Vec3::Ones());
}

// Adaptation does not absorb a real loss: learned before the fault (model inertia x0.7), the
// scale is frozen once the loss's residual passes the floor, so it has moved by less than 0.05
// at the detection (left free, the 30% loss drags the pitch scale to its 0.5 bound before it is
// detected), the
// right rotor is isolated and its effectiveness estimated.
TEST(FtcFdi, MomentScaleDoesNotAbsorbALoss) {
  FaultMonitorParams fdi;
  fdi.adapt_moment = true;
  fdi.adapt_min_excitation_radps2 = 0.05;
  model::VehicleParams m = kVehicle;
  m.inertia_kgm2 *= 0.7;
  // The same flight (seed, pilot) up to the onset: the scale learned before the fault.
  const Synthetic before = run_synthetic(2, 0.0, 1e9, 6.0, 9, m, fdi);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(before.moment_scale[k], 0.7, 0.1 * 0.7) << k;
  for (double loss : {0.3, 0.5, 1.0}) {
    const Synthetic r = run_synthetic(2, loss, 6.0, 6.5, 9, m, fdi);
    EXPECT_FALSE(r.false_alarm_before);
    EXPECT_EQ(r.rotor, 2) << loss;
    EXPECT_NEAR(r.e_hat[2], 1.0 - loss, 0.1) << loss;
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(r.moment_scale_at_detection[k], before.moment_scale[k], 0.05) << loss << " " << k;
  }
}

// Collective thrust adaptation: the accelerometer measures b w / m of the rotors' specific force,
// the model predicts b_model w / m_model, so the learned scale must be
// k_T = (b / b_model)(m_model / m): the model's mass 10 % high gives 1.1, its b 10 % high
// 1/1.1, both together 1 (the two errors are one and the same to the thrust). The exact model
// leaves 1; without adapt_thrust it is never moved. No rotor is blamed for either error (the
// errors are declared, 10 % each with margin, as a user flying such a model would).
TEST(FtcFdi, ThrustScaleLearnsMassAndThrustCoefficientTogether) {
  FaultMonitorParams fdi;
  fdi.adapt_thrust = true;
  fdi.uncertainty.mass = 0.12;
  fdi.uncertainty.thrust_coefficient = 0.12;
  struct Case {
    double mass, b, expected;
  };
  for (const Case c : {Case{1.1, 1.0, 1.1}, Case{1.0, 1.1, 1.0 / 1.1}, Case{1.1, 1.1, 1.0},
                       Case{1.0, 1.0, 1.0}, Case{0.9, 1.0, 0.9}}) {
    model::VehicleParams m = kVehicle;
    m.mass_kg *= c.mass;
    m.thrust_coeff_N_per_rpm2 *= c.b;
    const Synthetic r = run_synthetic(0, 0.0, 1e9, 20.0, 3, m, fdi);
    EXPECT_EQ(r.rotor, -1) << c.mass << " " << c.b;
    EXPECT_NEAR(r.thrust_scale, c.expected, 0.005) << c.mass << " " << c.b;
  }
  model::VehicleParams m = kVehicle;
  m.mass_kg *= 1.1;
  EXPECT_EQ(run_synthetic(0, 0.0, 1e9, 20.0, 3, m, FaultMonitorParams{}).thrust_scale, 1.0);
}

// The thrust scale does not absorb a loss either: learned before the fault (model mass 10 %
// high, k_T 1.1), it is frozen once the loss's residual passes the floor, so it has moved by
// less than 0.01 at the detection, the right rotor is isolated and its effectiveness estimated
// against the learned scale.
TEST(FtcFdi, ThrustScaleDoesNotAbsorbALoss) {
  FaultMonitorParams fdi;
  fdi.adapt_thrust = true;
  model::VehicleParams m = kVehicle;
  m.mass_kg *= 1.1;
  const Synthetic before = run_synthetic(1, 0.0, 1e9, 10.0, 9, m, fdi);
  EXPECT_NEAR(before.thrust_scale, 1.1, 0.01);
  for (double loss : {0.3, 0.5, 1.0}) {
    const Synthetic r = run_synthetic(1, loss, 10.0, 10.5, 9, m, fdi);
    EXPECT_FALSE(r.false_alarm_before) << loss;
    EXPECT_EQ(r.rotor, 1) << loss;
    EXPECT_NEAR(r.e_hat[1], 1.0 - loss, 0.05) << loss;
    EXPECT_NEAR(r.thrust_scale_at_detection, before.thrust_scale, 0.01) << loss;
  }
}

// The residual bound of the declared uncertainty at a hover, by hand. Thrust row: the four
// rotors carry m g, so b and mass errors of 5 % and 10 % can leave 15 % of g. Moments: the net
// modelled moment is zero, so a b error common to every rotor, and the inertia error, leave
// nothing at rest: the bound is the thrust row alone. Each rotor's b uncertain on its own
// (rotor_thrust_coefficient, 4 %) does not cancel: the roll bound is 4 % of the two side
// rotors' moments, 2 L (m g / 4) / Ixx, the pitch bound the same of the front and rear rotors',
// the yaw bound 4 % of the four drag torques, 4 k (m g / 4) / Izz (k = d / b), and the thrust
// row grows to 19 % of g. A centre of mass up to 1 cm off adds 0.01 m g / I about x and y.
TEST(FtcFdi, ResidualBoundAtHoverByHand) {
  const model::Airframe a(kVehicle);
  FaultMonitorParams fdi;
  fdi.uncertainty.mass = 0.1;
  fdi.uncertainty.inertia = 0.3;
  fdi.uncertainty.thrust_coefficient = 0.05;
  const double g = kVehicle.gravity_mps2, mg = kVehicle.mass_kg * g;
  const double w = std::sqrt(mg / (4.0 * kB));
  const RotorVector rpm = RotorVector::Constant(4, w);
  const double L = kL, k = kVehicle.torque_coeff_Nm_per_rpm2 / kVehicle.thrust_coeff_N_per_rpm2;
  const Vec3& I = kVehicle.inertia_kgm2;
  const double bT = std::sqrt(fdi.thrust_weight) * 0.15 * g;
  auto bound_after_hover = [&](const FaultMonitorParams& p) {
    FaultMonitor mon(a, p, 2e-3);
    mon.reset(Vec3::Zero(), rpm, -g);
    for (int n = 0; n < 50; ++n) mon.update(2e-3 * n, Vec3::Zero(), Vec3(0, 0, -g), rpm);
    EXPECT_NEAR(mon.status().residual_norm, 0.0, 1e-6);
    return mon.status().residual_bound;
  };
  EXPECT_NEAR(bound_after_hover(fdi), bT, 1e-6);
  FaultMonitorParams rotor = fdi;
  rotor.uncertainty.rotor_thrust_coefficient = 0.04;
  const double bT2 = std::sqrt(fdi.thrust_weight) * 0.19 * g;
  const double bx = 0.04 * 2.0 * L * mg / 4.0 / I.x(), by = 0.04 * 2.0 * L * mg / 4.0 / I.y();
  const double bz = 0.04 * k * mg / I.z();
  EXPECT_NEAR(bound_after_hover(rotor), std::sqrt(bT2 * bT2 + bx * bx + by * by + bz * bz), 1e-6);
  FaultMonitorParams com = rotor;
  com.uncertainty.com_offset_m = 0.01;
  const double cx = bx + 0.01 * mg / I.x(), cy = by + 0.01 * mg / I.y();
  EXPECT_NEAR(bound_after_hover(com), std::sqrt(bT2 * bT2 + cx * cx + cy * cy + bz * bz), 1e-6);
  FaultMonitor none(a, FaultMonitorParams{}, 2e-3);
  none.reset(Vec3::Zero(), rpm, -g);
  none.update(0.0, Vec3::Zero(), Vec3(0, 0, -g), rpm);
  EXPECT_EQ(none.status().residual_bound, 0.0);
}

// fdi.hypothesis_bound by hand. At a still hover (gyro 0, accelerometer -g) rotor 1 is measured
// turning with (1 + delta) times its hover square: the model expects roll (and thrust and yaw)
// the body does not show, r = -(delta / (1 + delta)) h_1, an apparent loss L = delta / (1 + delta)
// of rotor 1 that explains all of r. Declared: each rotor's b 10 %, the centre of mass 1 cm.
// The bound of each row of r, worked out from section 6a's terms: thrust sqrt(w_T) u_r T / m;
// roll u_r L b (w_1^2 + w_2^2) / Ixx + c T / Ixx (rotors 1 and 2 are on the y arm); pitch
// u_r L b (w_3^2 + w_4^2) / Iyy + c T / Iyy; yaw u_r d sum w_i^2 / Izz. Rotor 1's threshold is
// (sum_rows |h_1| b + floor |h_1|) / |h_1|^2 with h_1 = [sqrt(w_T) b w_1^2 / m, L b w_1^2 / Ixx,
// 0, d w_1^2 / Izz]. A loss 0.03 above it is raised on rotor 1 within a few steps, one 0.03 below
// is not; the norm test (|r| above the floor plus the norm of the bound) raises neither.
TEST(FtcFdi, PerHypothesisThresholdByHand) {
  const model::Airframe a(kVehicle);
  FaultMonitorParams fdi;
  fdi.uncertainty.rotor_thrust_coefficient = 0.1;
  fdi.uncertainty.com_offset_m = 0.01;
  const double g = kVehicle.gravity_mps2, m = kVehicle.mass_kg;
  const double w2h = m * g / (4.0 * kB);
  const double d = kVehicle.torque_coeff_Nm_per_rpm2;
  const Vec3& I = kVehicle.inertia_kgm2;
  const double sw = std::sqrt(fdi.thrust_weight), ur = 0.1, c = 0.01, floor = 3.0;
  // Apparent loss minus rotor 1's threshold, and |r| minus (floor + the bound's norm).
  auto margins = [&](double delta) {
    const double w1 = (1.0 + delta) * w2h, T = kB * w2h * (4.0 + delta);
    const Eigen::Vector4d b(sw * ur * T / m, ur * kL * kB * (w1 + w2h) / I.x() + c * T / I.x(),
                            ur * kL * kB * 2.0 * w2h / I.y() + c * T / I.y(),
                            ur * d * w2h * (4.0 + delta) / I.z());
    const Eigen::Vector4d h(sw * kB * w1 / m, kL * kB * w1 / I.x(), 0.0, d * w1 / I.z());
    const double L = delta / (1.0 + delta);
    const double thr = (h.cwiseAbs().dot(b) + floor * h.norm()) / h.squaredNorm();
    return std::pair<double, double>{L - thr, L * h.norm() - (floor + b.norm())};
  };
  // delta where the apparent loss is the threshold +- 0.03 (the margin rises with delta)
  auto solve = [&](double target) {
    double lo = 0.0, hi = 3.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (margins(mid).first < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto first_fault = [&](double delta, bool per_hypothesis) {
    FaultMonitorParams p = fdi;
    p.hypothesis_bound = per_hypothesis;
    FaultMonitor mon(a, p, 2e-3);
    RotorVector rpm = RotorVector::Constant(4, std::sqrt(w2h));
    rpm[0] = std::sqrt((1.0 + delta) * w2h);
    mon.reset(Vec3::Zero(), rpm, -g);
    for (int n = 0; n < 50; ++n) {
      mon.update(2e-3 * n, Vec3::Zero(), Vec3(0, 0, -g), rpm);
      if (mon.status().new_fault >= 0) return mon.status().new_fault;
    }
    return -1;
  };
  const double above = solve(0.03), below = solve(-0.03);
  ASSERT_GT(above / (1.0 + above), fdi.detection_threshold);  // the usual test is passed
  ASSERT_LT(margins(above).second, 0.0) << "the norm test would raise it too";
  EXPECT_EQ(first_fault(above, true), 0);
  EXPECT_EQ(first_fault(below, true), -1);
  EXPECT_EQ(first_fault(above, false), -1);
}

// The motor-bandwidth term of the bound, by hand. With the speeds from a motor model whose
// bandwidth is off by u, a square changing at R = d(Omega^2)/dt is off by u R / omega0 (the
// model's lag 1 / omega0 against the motor's). At a steady hover R = 0 and the term is zero.
// With all four squares ramping at R, each rotor's share is b u R / omega0 of thrust; in the
// "+" layout two rotors act on roll and two on pitch with arm L, all four on yaw with d / b.
TEST(FtcFdi, ResidualBoundOfTheMotorBandwidthByHand) {
  const model::Airframe a(kVehicle);
  FaultMonitorParams fdi;
  fdi.uncertainty.motor_bandwidth = 0.5;
  const double g = kVehicle.gravity_mps2, mg = kVehicle.mass_kg * g;
  const double w2_hover = mg / (4.0 * kB);
  const double dt = 2e-3;
  FaultMonitor still(a, fdi, dt);
  const RotorVector hover = RotorVector::Constant(4, std::sqrt(w2_hover));
  still.reset(Vec3::Zero(), hover, -g);
  for (int n = 0; n < 200; ++n) still.update(dt * n, Vec3::Zero(), Vec3(0, 0, -g), hover);
  EXPECT_NEAR(still.status().residual_bound, 0.0, 1e-9);

  const double R = 2e6;  // rpm^2/s: the hover square (about 4.9e6) up 40 % in a second
  FaultMonitor ramp(a, fdi, dt);
  ramp.reset(Vec3::Zero(), hover, -g);
  for (int n = 0; n <= 250; ++n)  // 0.5 s: the filter's derivative has settled onto R
    ramp.update(dt * n, Vec3::Zero(), Vec3(0, 0, -g),
                RotorVector::Constant(4, std::sqrt(w2_hover + R * dt * n)));
  const double dw2 = 0.5 * R / a.motor_bandwidth_radps()[0];
  const double k = kVehicle.torque_coeff_Nm_per_rpm2 / kVehicle.thrust_coeff_N_per_rpm2;
  const Vec3& I = kVehicle.inertia_kgm2;
  const double bT = std::sqrt(fdi.thrust_weight) * 4.0 * kB * dw2 / kVehicle.mass_kg;
  const double bx = 2.0 * kL * kB * dw2 / I.x(), by = 2.0 * kL * kB * dw2 / I.y();
  const double bz = 4.0 * k * kB * dw2 / I.z();
  EXPECT_NEAR(ramp.status().residual_bound, std::sqrt(bT * bT + bx * bx + by * by + bz * bz),
              0.01 * std::sqrt(bT * bT + bx * bx + by * by + bz * bz));
}

// ---------------------------------------------------------------------------------------------
// Any layout: a hexarotor built from geometry (hubs at 60 deg steps, alternating spin).
// Spins as P (ccw) / N (cw) per rotor; the S500's b, d, limits, mass and inertia.
model::VehicleParams hexa_vehicle(const char* spins = "PNPNPN") {
  model::VehicleParams v = kVehicle;
  v.rotors.assign(6, model::RotorSpec{});
  for (int i = 0; i < 6; ++i) {
    const double a = kPi / 3.0 * i;
    v.rotors[static_cast<std::size_t>(i)].position_m =
        Vec3(0.3 * std::cos(a), 0.3 * std::sin(a), 0.0);
    v.rotors[static_cast<std::size_t>(i)].spin =
        spins[i] == 'P' ? model::Spin::kCcw : model::Spin::kCw;
  }
  return v;
}
model::Airframe hexa() { return model::Airframe(hexa_vehicle()); }

TEST(FtcHexa, FdiIsolatesTheRightRotorOfSix) {
  const model::Airframe a = hexa();
  const double dt = 2e-3;
  for (int j = 0; j < 6; ++j) {
    FaultMonitor mon(a, FaultMonitorParams{}, dt);
    // Hover squares: m g / (6 b) each; at rest the measured angular acceleration is what the
    // true rotors give, I^-1 B_M diag(e) w (rates zero, so no Euler or gyroscopic terms).
    const double w = 1.6 * 9.81 / (6.0 * kB);
    RotorVector rpm = RotorVector::Constant(6, std::sqrt(w));
    mon.reset(Vec3::Zero(), rpm, -9.81);
    RotorVector e = RotorVector::Ones(6);
    e[j] = 0.4;  // 60 % loss
    // Integrate the body rates from the true moments (small: 0.2 s).
    Vec3 omega = Vec3::Zero();
    int detected = -1;
    for (int k = 0; k < 100; ++k) {
      Wrench U = Wrench::Zero();
      for (int i = 0; i < 6; ++i) U += a.B().col(i) * (e[i] * w);
      const Vec3 wdot = U.tail<3>().cwiseQuotient(a.body().inertia_kgm2);
      omega += dt * wdot;
      mon.update(k * dt, omega, Vec3(0, 0, -U[0] / 1.6), rpm);
      if (mon.status().new_fault >= 0 && detected < 0) detected = mon.status().new_fault;
    }
    EXPECT_EQ(detected, j);
    EXPECT_NEAR(mon.effectiveness()[j], 0.4, 0.05) << j;
  }
}

// The alternating (PNPNPN) hexarotor above hovers; with a rotor lost the hover wrench lies on the
// boundary of what the five others can give (ACAI with yaw exactly 0, Du et al. 2015), so the
// controller gives yaw up after mode_persistence_s; it still stops the lost rotor and gives the
// commanded thrust, roll and pitch moments. The same airframe spun P P N N P N (Du et al.;
// McKay et al.) keeps more than the margin of authority with rotor 1 lost (ACAI > 0.1), so yaw
// stays held.
TEST(FtcHexa, ControllerGivesUpYawOnPnpnpnAndKeepsItOnPpnnpn) {
  for (const char* spins : {"PNPNPN", "PPNNPN"}) {
    SCOPED_TRACE(spins);
    const model::Airframe a(hexa_vehicle(spins));
    FtcIndiParams params;
    params.fdi.estimation_time_constant_s = 50.0;  // the static observation below says "no fault"
    FtcIndiController c(hexa_vehicle(spins), params);
    ControllerObservation o;
    o.p_W_m = Vec3(0, 0, -2);
    o.ref.p_W_m = o.p_W_m;
    o.accel_B_mps2 = Vec3(0, 0, -9.81);
    o.rotor_speed_rpm = RotorVector::Constant(6, std::sqrt(1.6 * 9.81 / (6.0 * kB)));
    o.has_rotor_speed = true;
    c.reset(o);
    RotorVector cmd;
    for (int k = 0; k < 50; ++k) cmd = c.update(o);
    ASSERT_EQ(cmd.size(), 6);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(cmd[i], o.rotor_speed_rpm[i], 3.0);
    EXPECT_GT(c.status().acai_with_yaw, params.yaw_acai_return);  // healthy
    const bool alternating = std::string(spins) == "PNPNPN";
    const int lost = alternating ? 2 : 0;
    c.declare_fault(0.1, lost, 0.0);
    for (int k = 0; k < 30; ++k) cmd = c.update(o);  // 60 ms > mode_persistence_s
    if (alternating) {
      EXPECT_NEAR(c.status().acai_with_yaw, 0.0, 1e-9);
      EXPECT_EQ(c.status().mode, FtcMode::kReducedAttitude);
    } else {
      EXPECT_GT(c.status().acai_with_yaw, 0.1);
      EXPECT_EQ(c.status().mode, FtcMode::kFaultHoldYaw);
    }
    EXPECT_GT(c.status().acai_without_yaw, 0.5);  // thrust, roll and pitch keep their authority
    EXPECT_EQ(cmd[lost], 0.0);
    // What is asked of the others still gives the thrust and the roll and pitch moments.
    Wrench U = Wrench::Zero();
    for (int i = 0; i < 6; ++i) U += a.B().col(i) * ((i == lost ? 0.0 : 1.0) * cmd[i] * cmd[i]);
    EXPECT_NEAR(U[0], c.status().thrust_cmd_N, 0.05);
    EXPECT_NEAR(U[1], c.status().moment_cmd_Nm.x(), 0.01);
    EXPECT_NEAR(U[2], c.status().moment_cmd_Nm.y(), 0.01);
  }
}

// ---------------------------------------------------------------------------------------------
// The spinning equilibrium of rotor 1 lost, by hand. Rotor 1 (+y, ccw) gives nothing and is
// stopped; the cross rotors 3, 4 (front/rear, cw) carry w each, rotor 2 (-y, ccw) rho w (rpm^2).
//  yaw:    d (rho w - 2 w) = k_psi r|r|          -> r = -sqrt(d (2 - rho) w / k_psi)  (spin < 0)
//  pitch:  My = b l (w3 - w4) = 0, so (Izz - Ixx) p r - k q|q| - J_T p Omega_r = 0
//  roll:   Mx = b l rho w:  (Iyy - Izz) q r + b l rho w - k p|p| + J_T q Omega_r = 0
//  force along the spin axis: b (2 + rho) w |r| / |omega| = m g
// with Omega_r = (2 pi / 60)(sqrt(rho w) - 2 sqrt(w)). For a given w, p and q follow from the two
// moment equations (linear but for the small drag terms: a fixed-point iteration); w is found by
// bisection on the force equation.
struct Hand {
  double p, q, r, w;
};
Hand hand_equilibrium(double rho) {
  const double b = kB, d = 2.07e-2 * kB, l = kL, k = 1e-3, JT = 6.5e-5;
  const double Ix = 0.0176, Iy = 0.0176, Iz = 0.0362, mg = 1.6 * 9.81;
  auto at = [&](double w, double* pp, double* qq, double* rr) {
    const double r = -std::sqrt(d * (2.0 - rho) * w / k);
    const double Or = 2.0 * kPi / 60.0 * (std::sqrt(rho * w) - 2.0 * std::sqrt(w));
    double p = 0, q = 0;
    for (int it = 0; it < 200; ++it) {
      q = -(b * l * rho * w - k * p * std::abs(p)) / ((Iy - Iz) * r + JT * Or);
      p = k * q * std::abs(q) / ((Iz - Ix) * r - JT * Or);
    }
    *pp = p;
    *qq = q;
    *rr = r;
    const double wn = std::sqrt(p * p + q * q + r * r);
    return b * (2.0 + rho) * w * std::abs(r) / wn - mg;
  };
  double lo = 1e6, hi = kW2max, p, q, r;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (at(mid, &p, &q, &r) > 0 ? hi : lo) = mid;
  }
  at(lo, &p, &q, &r);
  return {p, q, r, lo};
}

TEST(FtcSpin, SolverMatchesTheHandComputation) {
  const model::Airframe a(kVehicle);
  for (double rho : {0.743, 0.5, 0.3}) {
    const Hand h = hand_equilibrium(rho);
    RotorVector e = RotorVector::Ones(4);
    e[0] = 0.0;
    SpinDesign d;
    d.opposite_ratio = rho;
    const SpinEquilibrium s = solve_spin_equilibrium(a, e, 0, d);
    ASSERT_TRUE(s.ok) << rho;
    EXPECT_NEAR(s.omega_B_radps.x(), h.p, 1e-6);
    EXPECT_NEAR(s.omega_B_radps.y(), h.q, 1e-6);
    EXPECT_NEAR(s.omega_B_radps.z(), h.r, 1e-6);
    EXPECT_NEAR(s.rotor_rpm[2], std::sqrt(h.w), 1e-3);
    EXPECT_NEAR(s.rotor_rpm[1], std::sqrt(rho * h.w), 1e-3);
    EXPECT_EQ(s.rotor_rpm[0], 0.0);
  }
  // The feasibility study's numbers (rho = 0.743): 0 / 4809 / 5580 / 5580 rpm, 14 rad/s, 24.5 deg.
  const Hand h = hand_equilibrium(0.743);
  EXPECT_NEAR(std::sqrt(h.w), 5580, 5);
  EXPECT_NEAR(std::sqrt(0.743 * h.w), 4809, 5);
  const double spin = std::sqrt(h.p * h.p + h.q * h.q + h.r * h.r);
  EXPECT_NEAR(spin, 14.06, 0.05);
  EXPECT_NEAR(std::acos(std::abs(h.r) / spin) * 180 / kPi, 24.5, 0.1);
}

TEST(FtcSpin, MirrorRotorsGiveMirrorEquilibria) {
  const model::Airframe a(kVehicle);
  SpinEquilibrium s[4];
  for (int i = 0; i < 4; ++i) {
    RotorVector e = RotorVector::Ones(4);
    e[i] = 0.0;
    s[i] = solve_spin_equilibrium(a, e, i, SpinDesign{});
    ASSERT_TRUE(s[i].ok);
  }
  for (int i = 1; i < 4; ++i) {
    EXPECT_NEAR(s[i].omega_B_radps.norm(), s[0].omega_B_radps.norm(), 1e-6);
    EXPECT_NEAR(s[i].tilt_rad, s[0].tilt_rad, 1e-6);
  }
  // The cw rotors' loss spins the other way.
  EXPECT_LT(s[0].omega_B_radps.z(), 0);
  EXPECT_GT(s[2].omega_B_radps.z(), 0);
}

// ---------------------------------------------------------------------------------------------
ControllerObservation hover_obs(double t) {
  ControllerObservation o;
  o.t_s = t;
  o.p_W_m = Vec3(0, 0, -2);
  o.accel_B_mps2 = Vec3(0, 0, -9.81);
  o.rotor_speed_rpm = RotorVector::Constant(4, 4408.0);
  o.has_rotor_speed = true;
  o.ref.p_W_m = Vec3(0, 0, -2);
  return o;
}

TEST(FtcController, HoverEquilibriumHoldsHoverSpeed) {
  FtcIndiController c(kVehicle, FtcIndiParams{});
  c.reset(hover_obs(0));
  RotorVector cmd;
  for (int k = 0; k < 100; ++k) cmd = c.update(hover_obs(k * c.dt_s()));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cmd[i], 4408.0, 2.0);
  EXPECT_EQ(c.status().mode, FtcMode::kNominal);
  EXPECT_EQ(c.diagnosis().detected_rotor, -1);
}

TEST(FtcController, UpdateAllocatesNothing) {
  FtcIndiController c(kVehicle, FtcIndiParams{});
  c.reset(hover_obs(0));
  c.declare_fault(0.0, 0, 0.0);  // exercise the reduced-attitude path too
  std::vector<double> tel(c.telemetry_names().size());
  ControllerObservation o = hover_obs(0);
  const long before = rotorftc::testing::allocations();
  for (int k = 0; k < 5000; ++k) {
    o.t_s = k * c.dt_s();
    o.gyro_B_radps = Vec3(0.01 * std::sin(0.01 * k), 0.0, -0.002 * k);
    (void)c.update(o);
    c.write_telemetry(tel.data());
    ControllerEvent e;
    while (c.pop_event(&e)) {
    }
  }
  EXPECT_EQ(rotorftc::testing::allocations() - before, 0);
  EXPECT_EQ(c.status().mode, FtcMode::kReducedAttitude);
}

TEST(FtcController, ModeSwitchIsAnEventWithAReason) {
  FtcIndiParams p;
  p.fdi.estimation_time_constant_s = 50.0;  // the static observation says "no fault"
  p.fdi.max_faults = 1;                     // ... and would look like a second one
  FtcIndiController c(kVehicle, p);
  c.reset(hover_obs(0));
  c.declare_fault(0.0, 2, 0.0);
  ControllerEvent e;
  (void)c.update(hover_obs(0.002));
  ASSERT_TRUE(c.pop_event(&e));
  EXPECT_STREQ(e.kind, "mode_switch");
  EXPECT_NE(std::string(e.detail).find("-> fault_hold_yaw"), std::string::npos);
  // The reduced-attitude condition (ACAI with yaw of the estimate below yaw_acai_margin: rotor 3
  // lost, so it is negative) must hold for mode_persistence_s (20 steps), each step counting
  // (margin - ACAI) / margin steps when that exceeds 1: a complete loss leaves no doubt.
  int k = 1;
  for (; k < 100 && !c.pop_event(&e); ++k) (void)c.update(hover_obs(0.002 * (k + 1)));
  const double steps = p.mode_persistence_s * p.rate_hz;
  const double severity = (p.yaw_acai_margin - c.status().acai_with_yaw) / p.yaw_acai_margin;
  EXPECT_GT(severity, 5.0);  // S500, rotor 3 lost: ACAI -0.32 N m against 0.03
  EXPECT_EQ(k, static_cast<int>(std::ceil(steps / severity - 1e-9)));
  EXPECT_LT(k, steps);
  EXPECT_STREQ(e.kind, "mode_switch");
  EXPECT_NE(std::string(e.detail).find("reduced_attitude"), std::string::npos);
  EXPECT_NE(std::string(e.detail).find("ACAI with yaw -"), std::string::npos);  // what decided
  EXPECT_LT(c.status().acai_with_yaw, 0.0);
  EXPECT_FALSE(c.pop_event(&e));
  EXPECT_TRUE(std::isnan(c.attitude_cmd_rad().z()));  // yaw given up
  const auto names = c.telemetry_names();
  EXPECT_EQ(names[0], "ftc_mode");
  EXPECT_EQ(names[1], "eff_hat1");
  std::vector<double> tel(names.size(), -99.0);
  c.write_telemetry(tel.data());
  EXPECT_EQ(tel[0], 2.0);
  EXPECT_EQ(tel[3], c.monitor().effectiveness()[2]);  // eff_hat3
}

// A marginal estimate (50 % on rotor 3: ACAI with yaw between 0 and the margin, docs/ftc.md)
// waits the whole mode_persistence_s (40 ms, 20 steps) before yaw is given up.
TEST(FtcController, MarginalAuthorityWaitsTheFullModePersistence) {
  FtcIndiParams p;
  p.fdi.estimation_time_constant_s = 50.0;
  p.fdi.max_faults = 1;
  FtcIndiController c(kVehicle, p);
  c.reset(hover_obs(0));
  c.declare_fault(0.0, 2, 0.5);
  ControllerEvent e;
  (void)c.update(hover_obs(0.002));
  ASSERT_TRUE(c.pop_event(&e));
  EXPECT_NE(std::string(e.detail).find("-> fault_hold_yaw"), std::string::npos);
  EXPECT_GE(c.status().acai_with_yaw, 0.0);
  EXPECT_LT(c.status().acai_with_yaw, p.yaw_acai_margin);
  int k = 1;
  for (; k < 100 && !c.pop_event(&e); ++k) (void)c.update(hover_obs(0.002 * (k + 1)));
  EXPECT_EQ(k, static_cast<int>(std::lround(p.mode_persistence_s * p.rate_hz)));
  EXPECT_NE(std::string(e.detail).find("reduced_attitude"), std::string::npos);
}

TEST(FtcController, NonFiniteInputHoldsTheLastCommand) {
  FtcIndiController c(kVehicle, FtcIndiParams{});
  c.reset(hover_obs(0));
  const RotorVector a = c.update(hover_obs(0.002));
  ControllerObservation bad = hover_obs(0.004);
  bad.gyro_B_radps.x() = std::nan("");
  const RotorVector b = c.update(bad);
  EXPECT_EQ(a, b);
  EXPECT_FALSE(c.status().input_valid);
}

TEST(FtcParams, ErrorsNameTheKey) {
  FtcIndiParams p;
  p.yaw_acai_margin = 1.0;  // above yaw_acai_return
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    // Keys relative to controller.ftc. (the scenario loader prefixes them).
    EXPECT_EQ(std::string(e.what()).rfind("yaw_acai_margin = 1", 0), 0u) << e.what();
  }
  FtcIndiParams q;
  q.fdi.detection_threshold = 0.0;  // the range (0, 1) is open at 0
  try {
    q.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fdi.detection_threshold = 0", 0), 0u) << e.what();
  }
  FtcIndiParams r;
  r.allocation.moment_weights[0] = -1;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control::ftc
