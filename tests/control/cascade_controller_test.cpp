#include "rotorftc/control/cascade_controller.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>

#include <gtest/gtest.h>

#include "rotorftc/math/random.hpp"

#include "../support/allocation_counter.hpp"

using rotorftc::testing::g_allocations;

namespace rotorftc::control {
namespace {

ControllerInput hover_input(const model::VehicleParams& veh, const Vec3& p) {
  ControllerInput in;
  in.p_W_m = p;
  in.rotor_speed_rpm = Vec4::Constant(veh.hover_speed_rpm());
  in.has_rotor_speed = true;
  return in;
}

TEST(CascadeController, HoldsHoverSpeedAtTheHoverEquilibrium) {
  // At rest at the reference, level, no noise: the command is the hover speed of Eq. 7.
  const model::VehicleParams veh;
  CascadeController c(veh, ControllerParams{});
  const Vec3 p(1.0, 2.0, -3.0);
  ControllerInput in = hover_input(veh, p);
  c.reset(in);
  TrajectoryPoint ref;
  ref.p_W_m = p;
  for (int k = 0; k < 1000; ++k) {
    const Vec4 cmd = c.update(in, ref);
    ASSERT_NEAR((cmd - Vec4::Constant(veh.hover_speed_rpm())).norm(), 0.0, 1e-6) << "k " << k;
  }
  EXPECT_NEAR(c.status().thrust_cmd_N, veh.mass_kg * veh.gravity_mps2, 1e-9);
  EXPECT_NEAR(c.status().moment_cmd_Nm.norm(), 0.0, 1e-12);
}

TEST(CascadeController, UpdateAllocatesNothing) {
  const model::VehicleParams veh;
  for (IndiFeedback fb : {IndiFeedback::kFilteredActuator, IndiFeedback::kCommandedMoment}) {
    ControllerParams cp;
    cp.indi.feedback = fb;
    CascadeController c(veh, cp);
    const HelixTrajectory traj{HelixParams{}};
    ControllerInput in = hover_input(veh, traj.start_point_W_m());
    c.reset(in);
    math::Rng rng(1);
    const long before = g_allocations.load();
    for (int k = 0; k < 5000; ++k) {
      in.t_s = k * c.dt_s();
      in.gyro_B_radps = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      in.euler_rad = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      c.update(in, traj.evaluate(in.t_s));
    }
    EXPECT_EQ(g_allocations.load() - before, 0);
  }
}

TEST(CascadeController, HoldsTheLastCommandOnNonFiniteInput) {
  const model::VehicleParams veh;
  CascadeController c(veh, ControllerParams{});
  ControllerInput in = hover_input(veh, Vec3(0.0, 0.0, -2.0));
  c.reset(in);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(0.5, 0.0, -2.0);
  const Vec4 good = c.update(in, ref);
  ControllerInput bad = in;
  bad.gyro_B_radps[1] = std::numeric_limits<double>::quiet_NaN();
  const Vec4 held = c.update(bad, ref);
  EXPECT_EQ(held, good);
  EXPECT_FALSE(c.status().input_valid);
  TrajectoryPoint bad_ref = ref;
  bad_ref.a_W_mps2[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.update(in, bad_ref), good);
  c.update(in, ref);
  EXPECT_TRUE(c.status().input_valid);
}

TEST(CascadeController, StatusRepeatsTheScalarOmegaOnEveryAxis) {
  const model::VehicleParams veh;
  ControllerParams cp;
  cp.mrac.omega_mode = OmegaMode::kScalar;
  cp.mrac.gamma_omega = 50.0;
  CascadeController c(veh, cp);
  ControllerInput in = hover_input(veh, Vec3::Zero());
  c.reset(in);
  TrajectoryPoint ref;
  ref.p_W_m = Vec3(0.3, -0.2, 0.1);
  for (int k = 0; k < 200; ++k) {
    in.gyro_B_radps = Vec3(0.1, -0.2, 0.05);
    c.update(in, ref);
  }
  const Vec3& w = c.status().omega_hat;
  EXPECT_EQ(w[0], w[1]);
  EXPECT_EQ(w[1], w[2]);
}

TEST(CascadeController, RejectsInvalidParametersWithTheKey) {
  ControllerParams cp;
  cp.rate_hz = 0.0;
  try {
    CascadeController c(model::VehicleParams{}, cp);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate_hz = 0: expected"), std::string::npos) << e.what();
  }
  cp = ControllerParams{};
  cp.mrac.reference_poles_radps[2] = 1e4;  // a dt >= 1
  EXPECT_THROW(CascadeController(model::VehicleParams{}, cp), std::invalid_argument);
}

}  // namespace
}  // namespace rotorftc::control
