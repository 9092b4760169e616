#include "rotorftc/control/indi.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include "rotorftc/control/allocation.hpp"
#include "rotorftc/model/airframe.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDt = 1.0 / 500.0;

// Rigid-body rotational dynamics (Eq. 2 without drag and rotor gyroscopics) with a constant
// external moment: omega_dot = I^-1 (M + M_ext - omega x (I omega)).
Vec3 omega_dot(const Vec3& I, const Vec3& w, const Vec3& M) {
  const Vec3 Iw = I.cwiseProduct(w);
  return (M - w.cross(Iw)).cwiseQuotient(I);
}

TEST(Indi, IncrementIsPreviousMomentPlusInertiaTimesAccelerationError) {
  const Vec3 I(0.0176, 0.0176, 0.0362);
  const Vec3 u_fb(0.1, -0.2, 0.03), v(5.0, -1.0, 2.0), xdot(1.0, 1.0, -1.0);
  const Vec3 u = IndiRateController::increment(u_fb, v, xdot, I);  // Eq. 18, G^-1 = diag(I)
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(u[i], u_fb[i] + I[i] * (v[i] - xdot[i]));
}

TEST(Indi, TracksAngularAccelerationCommandInOneStepWithExactModel) {
  // Exact model: the true angular acceleration and the true previous moment are fed back and the
  // actuator is instantaneous. With an unknown constant external moment and constant rates the
  // increment is exact: the commanded acceleration is reached in one step.
  const Vec3 I(0.0176, 0.0176, 0.0362);
  const Vec3 m_ext(0.3, -0.1, 0.05);  // unknown to the controller
  const Vec3 w(0.0, 0.0, 0.0);
  Vec3 u_prev(0.0, 0.0, 0.0);
  const Vec3 xdot_prev = omega_dot(I, w, u_prev + m_ext);
  const Vec3 v(12.0, -7.0, 3.0);
  const Vec3 u = IndiRateController::increment(u_prev, v, xdot_prev, I);
  const Vec3 xdot = omega_dot(I, w, u + m_ext);
  EXPECT_NEAR((xdot - v).norm(), 0.0, 1e-12);
}

TEST(Indi, OneStepErrorWithRotatingBodyIsTheChangeOfTheUnmodelledTerm) {
  // With rates changing over the step, Eq. 15 neglects only f(x(k)) - f(x(k-1)) (the gyroscopic
  // term here): the one-step error equals that change exactly.
  const Vec3 I(0.0176, 0.0176, 0.0362);
  Vec3 w(1.0, -0.5, 0.8);
  Vec3 u(0.02, 0.01, -0.01);
  const Vec3 v(4.0, 2.0, -1.0);
  for (int k = 0; k < 50; ++k) {
    const Vec3 xdot_prev = omega_dot(I, w, u);
    const Vec3 w_prev = w;
    w += kDt * xdot_prev;  // the body moves on over the step
    u = IndiRateController::increment(u, v, xdot_prev, I);
    const Vec3 xdot = omega_dot(I, w, u);
    const Vec3 df = omega_dot(I, w, Vec3::Zero()) - omega_dot(I, w_prev, Vec3::Zero());
    EXPECT_NEAR((xdot - v - df).norm(), 0.0, 1e-12) << "step " << k;
  }
}

TEST(Indi, FilteredActuatorVariantRejectsAnUnknownConstantMoment) {
  // Closed loop with first-order rotors (Eq. 5) and the filter C(s), v a rate P loop: the vehicle
  // ends at rest, the rotor moment cancelling the unknown external moment INDI never sees.
  const model::VehicleParams veh;
  const model::Airframe mixer(veh);
  Allocator alloc(AllocationParams{}, mixer);
  IndiParams p;
  p.feedback = IndiFeedback::kFilteredActuator;
  IndiRateController indi(p, veh, kDt);
  const Vec3& I = veh.inertia_kgm2;
  const Vec3 m_ext(0.2, -0.15, 0.03);
  const double hover = mixer.hover_speed_rpm(veh.mass_kg * veh.gravity_mps2)[0];
  indi.reset(Vec3::Zero(), RotorVector::Constant(4, hover));
  Vec3 w = Vec3::Zero();
  RotorVector rotor = RotorVector::Constant(4, hover);
  const double a = std::exp(-veh.motor_bandwidth_radps * kDt);
  for (int k = 0; k < 2500; ++k) {      // 5 s
    constexpr double kRateGain = 20.0;  // 1/s
    const Vec3 M = indi.update(w, -kRateGain * w, rotor, false);
    const RotorVector cmd = alloc.allocate(veh.mass_kg * veh.gravity_mps2, M);
    indi.commit(M, cmd);
    // Plant over one step: rotor lag exact, body with small Euler sub-steps.
    for (int j = 0; j < 20; ++j) {
      const double h = kDt / 20.0;
      const Vec3 Mr = mixer.wrench(rotor).tail<3>();
      w += h * omega_dot(I, w, Mr + m_ext);
      rotor = cmd + std::pow(a, 1.0 / 20.0) * (rotor - cmd);
    }
  }
  EXPECT_LT(w.norm(), 1e-6);
  const Vec3 Mr = mixer.wrench(rotor).tail<3>();
  EXPECT_NEAR((Mr + m_ext).norm(), 0.0, 1e-6);
}

TEST(Indi, CommandedMomentVariantFeedsBackTheCommittedMoment) {
  const model::VehicleParams veh;
  IndiParams p;
  p.feedback = IndiFeedback::kCommandedMoment;
  IndiRateController indi(p, veh, kDt);
  indi.reset(Vec3::Zero(), RotorVector::Constant(4, model::Airframe(veh).hover_speed_rpm(
                                                        veh.mass_kg * veh.gravity_mps2)[0]));
  const Vec3 applied(0.05, -0.02, 0.01);
  indi.commit(applied, RotorVector::Constant(4, model::Airframe(veh).hover_speed_rpm(
                                                    veh.mass_kg * veh.gravity_mps2)[0]));
  // At rest (filter steady at zero rates) with v = 0 the command is the previous moment.
  const Vec3 M = indi.update(Vec3::Zero(), Vec3::Zero(), RotorVector::Zero(4), false);
  EXPECT_NEAR((M - applied).norm(), 0.0, 1e-15);
  EXPECT_NEAR((indi.status().moment_fb_Nm - applied).norm(), 0.0, 1e-15);
}

TEST(Indi, ActuatorModelFollowsTheRotorLag) {
  // The actuator model is Eq. 5 stepped exactly: after n steps of a held command c from Omega0,
  // Omega = c + (Omega0 - c) exp(-omega_0 n dt).
  const model::VehicleParams veh;
  IndiRateController indi(IndiParams{}, veh, kDt);
  const double w0 = 4000.0, c = 5000.0;
  indi.reset(Vec3::Zero(), RotorVector::Constant(4, w0));
  constexpr int kSteps = 25;
  for (int k = 0; k < kSteps; ++k) indi.commit(Vec3::Zero(), RotorVector::Constant(4, c));
  indi.update(Vec3::Zero(), Vec3::Zero(), RotorVector::Zero(4), false);
  const double expected = c + (w0 - c) * std::exp(-veh.motor_bandwidth_radps * kSteps * kDt);
  EXPECT_NEAR(indi.status().actuator_model_rpm[0], expected, 1e-9);
}

TEST(Indi, RejectsAnInvalidFilter) {
  IndiParams p;
  p.filter.natural_freq_radps = 0.0;
  EXPECT_THROW(IndiRateController(p, model::VehicleParams{}, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control
