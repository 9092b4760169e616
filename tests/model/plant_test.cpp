// The plant against analytic results and invariants (hover, conservation, terminal velocity,
// first-principles signs of the gyroscopic and yaw-reaction torques).
#include <gtest/gtest.h>

#include <cmath>

#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/multirotor.hpp"
#include "../support/rotor_vector.hpp"

namespace rotorftc::model {
namespace {

using rotorftc::testing::rv;

constexpr double kMassKg = 1.6;
constexpr double kG = 9.81;
constexpr double kB = 7.89 / (6250.0 * 6250.0);  // paper: 7.89 N per motor at 6250 rpm
constexpr double kPaperHoverRpm = 4408.0;        // sqrt(m g / 4 b), the paper's "near 4400"

// Classic RK4 on the plant, written here so the model tests do not depend on the sim module.
StateVector rk4(const MultirotorPlant& plant, const StateVector& x, const PlantInput& in,
                double h) {
  const StateVector k1 = plant.derivative(x, in);
  const StateVector k2 = plant.derivative(x + 0.5 * h * k1, in);
  const StateVector k3 = plant.derivative(x + 0.5 * h * k2, in);
  const StateVector k4 = plant.derivative(x + h * k3, in);
  StateVector y = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  y.segment<4>(6).normalize();
  return y;
}

TEST(Plant, HoverEquilibriumIsAt4408Rpm) {
  const double expected = std::sqrt(kMassKg * kG / (4.0 * kB));
  EXPECT_NEAR(expected, kPaperHoverRpm, 0.5);
  const MultirotorPlant plant{VehicleParams{}};
  EXPECT_NEAR(plant.airframe().hover_speed_rpm(kMassKg * kG)[0], expected, 1e-6);
  const PlantState s = plant.hover_state(Vec3(0, 0, -2));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.rotor_speed_rpm[i], expected, 1e-6);
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  const StateVector dx = plant.derivative(pack(s), in);
  EXPECT_LT(dx.segment<3>(3).norm(), 1e-12);      // no acceleration
  EXPECT_LT(dx.segment<3>(10).norm(), 1e-12);     // no angular acceleration
  EXPECT_LT(dx.segment<4>(kRotor).norm(), 1e-9);  // rotors settled
}

TEST(Plant, HoverWithHalfLossOnRotor1Needs6233RpmOnRotor1) {
  // 50% loss on rotor 1: roll balance gives Omega2^2 = Omega1^2 / 2, yaw balance
  // Omega3^2 + Omega4^2 = Omega1^2, so thrust 2 b Omega1^2 = m g: Omega1 = sqrt(2) * hover.
  const double expected = std::sqrt(2.0) * std::sqrt(kMassKg * kG / (4.0 * kB));
  EXPECT_NEAR(expected, 6233.0, 1.0);
  const MultirotorPlant plant{VehicleParams{}};
  const RotorVector eff = rv({0.5, 1.0, 1.0, 1.0});
  const PlantState s = plant.hover_state(Vec3::Zero(), 0.0, eff);
  EXPECT_NEAR(s.rotor_speed_rpm[0], expected, 1e-6);
  EXPECT_LT(s.rotor_speed_rpm[0], plant.params().rotor_speed_max_rpm);
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  in.effectiveness = eff;
  const StateVector dx = plant.derivative(pack(s), in);
  EXPECT_LT(dx.segment<3>(3).norm(), 1e-9);
  EXPECT_LT(dx.segment<3>(10).norm(), 1e-9);
}

TEST(Plant, TorqueFreeRigidBodyConservesAngularMomentumAndEnergy) {
  VehicleParams p;
  p.gravity_mps2 = 0.0;
  p.rotor_inertia_kgm2 = 0.0;
  p.drag_rotational_Nms2.setZero();
  p.drag_translational_Nspm.setZero();
  const MultirotorPlant plant{p};
  PlantState s;
  s.omega_B_radps = Vec3(1.0, 0.2, 2.0);  // tumbling, far from a principal axis
  s.q_WB = math::quat_from_euler(Vec3(0.3, -0.2, 1.0));
  const Mat3 I = p.inertia_kgm2.asDiagonal();
  const Vec3 L0 = s.q_WB * (I * s.omega_B_radps);
  const double E0 = 0.5 * s.omega_B_radps.dot(I * s.omega_B_radps);
  StateVector x = pack(s);
  const PlantInput in;  // rotors stopped: no thrust, no moments
  for (int k = 0; k < 10000; ++k) x = rk4(plant, x, in, 1e-3);
  const PlantState e = unpack(x, 4);
  const Vec3 L1 = e.q_WB * (I * e.omega_B_radps);
  const double E1 = 0.5 * e.omega_B_radps.dot(I * e.omega_B_radps);
  EXPECT_LT((L1 - L0).norm() / L0.norm(), 1e-8);
  EXPECT_LT(std::fabs(E1 - E0) / E0, 1e-8);
  EXPECT_GT((e.omega_B_radps - s.omega_B_radps).norm(), 0.1);  // it did tumble
}

TEST(Plant, FreeFallApproachesAnalyticTerminalVelocity) {
  const VehicleParams p;
  const MultirotorPlant plant{p};
  const double kz = p.drag_translational_Nspm.z();
  const double v_terminal = p.mass_kg * p.gravity_mps2 / kz;  // m g = kz v
  StateVector x = pack(PlantState{});
  const PlantInput in;  // rotors off
  const double t_end = 5.0, h = 1e-3;
  for (int k = 0; k < 5000; ++k) x = rk4(plant, x, in, h);
  const double expected = v_terminal * (1.0 - std::exp(-kz * t_end / p.mass_kg));
  EXPECT_NEAR(x[5], expected, 1e-9 * v_terminal);
  // Over a long fall the speed tends to the terminal velocity.
  for (int k = 0; k < 200000; ++k) x = rk4(plant, x, in, 1e-2);
  EXPECT_NEAR(x[5], v_terminal, 1e-6 * v_terminal);
}

TEST(Plant, WindActsAsDragOnAirRelativeVelocity) {
  const VehicleParams p;
  const MultirotorPlant plant{p};
  PlantState s = plant.hover_state(Vec3::Zero());
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  in.wind_W_mps = Vec3(0, 3.0, 0);  // air moving east
  const StateVector dx = plant.derivative(pack(s), in);
  EXPECT_NEAR(dx[4], p.drag_translational_Nspm.y() * 3.0 / p.mass_kg, 1e-12);
}

// Rotor angular momentum from the stated spin directions: 1, 2 counter-clockwise seen from above
// (about -z_B in FRD), 3, 4 clockwise (about +z_B). The body feels tau = -omega x h.
TEST(Plant, GyroscopicTorqueHasTheFirstPrinciplesSign) {
  VehicleParams p;
  p.drag_rotational_Nms2.setZero();
  const MultirotorPlant plant{p};
  PlantState s;
  s.rotor_speed_rpm = rv({5000, 5000, 3000, 3000});  // net momentum of the CCW pair
  const double rad = 2 * 3.14159265358979323846 / 60.0;
  const Vec3 h = p.rotor_inertia_kgm2 * rad * Vec3(0, 0, -(5000 + 5000) + (3000 + 3000));
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  for (const Vec3& w : {Vec3(0, 1.0, 0), Vec3(-0.7, 0, 0)}) {
    s.omega_B_radps = w;
    const StateVector dx = plant.derivative(pack(s), in);
    const Vec3 tau = -w.cross(h);
    // Thrust moments cancel (1 = 2, 3 = 4); Euler terms vanish with one nonzero rate.
    EXPECT_NEAR(dx[10], tau.x() / p.inertia_kgm2.x(), 1e-12);
    EXPECT_NEAR(dx[11], tau.y() / p.inertia_kgm2.y(), 1e-12);
  }
}

TEST(Plant, CounterClockwiseRotorsYawTheBodyClockwiseSeenFromAbove) {
  const VehicleParams p;
  const MultirotorPlant plant{p};
  PlantState s;
  s.rotor_speed_rpm = rv({4000, 4000, 0, 0});  // only the CCW pair spins
  PlantInput in;
  in.rotor_cmd_rpm = s.rotor_speed_rpm;
  const StateVector dx = plant.derivative(pack(s), in);
  // Reaction to driving the rotors about -z_B pushes the body about +z_B (clockwise from above).
  EXPECT_GT(dx[12], 0.0);
  EXPECT_NEAR(dx[12], 2 * p.torque_coeff_Nm_per_rpm2 * 4000.0 * 4000.0 / p.inertia_kgm2.z(), 1e-12);
}

TEST(Plant, FaultScalesThrustAndTorqueAlike) {
  const MultirotorPlant plant{VehicleParams{}};
  const RotorVector speeds = rv({5000, 0, 0, 0});
  const Wrench healthy = plant.rotor_wrench(speeds, RotorVector::Ones(4));
  const Wrench faulty = plant.rotor_wrench(speeds, rv({0.6, 1, 1, 1}));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(faulty[i], 0.6 * healthy[i], 1e-12);
}

TEST(Plant, RotorsFollowAFirstOrderLagToTheCommand) {
  const VehicleParams p;
  const MultirotorPlant plant{p};
  StateVector x = pack(PlantState{});
  PlantInput in;
  in.rotor_cmd_rpm = rv({3000, 6000, 3000, 3000});  // within the limits: the simulator saturates
  const double tau = 1.0 / p.motor_bandwidth_radps;
  const int steps = static_cast<int>(std::lround(tau / 1e-4));
  for (int k = 0; k < steps; ++k) x = rk4(plant, x, in, 1e-4);
  // After about one time constant: 1 - exp(-t / tau) of the way.
  const double frac = 1.0 - std::exp(-steps * 1e-4 / tau);
  EXPECT_NEAR(x[kRotor], 3000.0 * frac, 1e-6);
  EXPECT_NEAR(x[kRotor + 1], 6000.0 * frac, 1e-6);
}

// The spin-up reaction (rotor_reaction_torque): speeding a counter-clockwise rotor up takes a
// torque about -z_B from the motor, so the body is pushed about +z_B by J_T dOmega/dt, and a
// rotor's loss of effectiveness does not change it (a weaker propeller is not a lighter rotor).
TEST(Plant, SpinUpReactionTorqueIsJtTimesTheRotorAccelerationAboutZ) {
  VehicleParams p;
  p.rotor_reaction_torque = true;
  p.drag_rotational_Nms2.setZero();
  const MultirotorPlant plant{p};
  PlantState s;
  s.rotor_speed_rpm = rv({4000, 4000, 4000, 4000});
  PlantInput in;
  in.rotor_cmd_rpm = rv({5000, 4000, 4000, 4000});  // rotor 1 (ccw) commanded 1000 rpm up
  const double rotor_accel_radps2 = p.motor_bandwidth_radps * 1000.0 * 2.0 * kPi / 60.0;
  const double reaction = p.rotor_inertia_kgm2 * rotor_accel_radps2;  // 0.204 N m
  EXPECT_NEAR(reaction, 0.2042, 1e-4);
  for (double e1 : {1.0, 0.5, 0.0}) {
    in.effectiveness = rv({e1, 1, 1, 1});
    const StateVector dx = plant.derivative(pack(s), in);
    // Yaw moment: the rotors' reactions (+d for 1, 2, -d for 3, 4) plus the spin-up reaction.
    const double q = p.torque_coeff_Nm_per_rpm2 * 4000.0 * 4000.0;
    EXPECT_NEAR(dx[kRate + 2] * p.inertia_kgm2.z(), (e1 + 1 - 2) * q + reaction, 1e-12) << e1;
  }
  p.rotor_reaction_torque = false;
  const MultirotorPlant without{p};
  in.effectiveness = rv({1, 1, 1, 1});
  EXPECT_NEAR(without.derivative(pack(s), in)[kRate + 2], 0.0, 1e-12);
}

TEST(VehicleParams, ValidateNamesTheOffendingKey) {
  VehicleParams p;
  p.mass_kg = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg = -1"), std::string::npos) << e.what();
  }
  p = VehicleParams{};
  p.rotor_speed_max_rpm = std::nan("");
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::model
