#include "rotorftc/control/cascade_controller.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../support/ring_vehicle.hpp"

#include "../support/allocation_counter.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/model/airframe.hpp"

using rotorftc::testing::g_allocations;

namespace rotorftc::control {
namespace {

RotorVector hover_rpm(const model::VehicleParams& veh) {
  return model::Airframe(veh).hover_speed_rpm(veh.mass_kg * veh.gravity_mps2);
}

ControllerObservation hover_obs(const model::VehicleParams& veh, const Vec3& p) {
  ControllerObservation in;
  in.p_W_m = p;
  in.rotor_speed_rpm = hover_rpm(veh);
  in.has_rotor_speed = true;
  in.ref.p_W_m = p;
  return in;
}


TEST(CascadeController, HoldsHoverSpeedAtTheHoverEquilibrium) {
  // At rest at the reference, level, no noise: the command is the hover speed of Eq. 7, for the
  // paper's quadrotor and for 6 and 8 rotors alike.
  for (const model::VehicleParams& veh : {model::VehicleParams{}, testing::ring_vehicle(6), testing::ring_vehicle(8)}) {
    CascadeController c(veh, CascadeParams{});
    ASSERT_EQ(c.n_rotors(), veh.n_rotors());
    const ControllerObservation in = hover_obs(veh, Vec3(1.0, 2.0, -3.0));
    c.reset(in);
    for (int k = 0; k < 1000; ++k) {
      const RotorVector cmd = c.update(in);
      ASSERT_NEAR((cmd - hover_rpm(veh)).norm(), 0.0, 1e-6) << "k " << k;
    }
    EXPECT_NEAR(c.allocation().status().wrench_limited[0], veh.mass_kg * veh.gravity_mps2, 1e-9);
    EXPECT_NEAR(c.allocation().status().wrench_limited.tail<3>().norm(), 0.0, 1e-12);
  }
}

TEST(CascadeController, UpdateAllocatesNothingForFourSixAndEightRotors) {
  for (const model::VehicleParams& veh : {model::VehicleParams{}, testing::ring_vehicle(6), testing::ring_vehicle(8)}) {
    for (IndiFeedback fb : {IndiFeedback::kFilteredActuator, IndiFeedback::kCommandedMoment}) {
      CascadeParams cp;
      cp.indi.feedback = fb;
      CascadeController c(veh, cp);
      const HelixTrajectory traj{HelixParams{}};
      ControllerObservation in = hover_obs(veh, traj.start_point_W_m());
      c.reset(in);
      std::vector<double> telemetry(c.telemetry_names().size());
      math::Rng rng(1);
      const long before = g_allocations.load();
      for (int k = 0; k < 5000; ++k) {
        in.t_s = k * c.dt_s();
        in.gyro_B_radps = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
        in.euler_rad = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
        in.ref = traj.evaluate(in.t_s);
        c.update(in);
        c.write_telemetry(telemetry.data());
      }
      EXPECT_EQ(g_allocations.load() - before, 0) << veh.n_rotors() << " rotors";
    }
  }
}

TEST(CascadeController, HoldsTheLastCommandOnNonFiniteInput) {
  const model::VehicleParams veh;
  CascadeController c(veh, CascadeParams{});
  ControllerObservation in = hover_obs(veh, Vec3(0.0, 0.0, -2.0));
  c.reset(in);
  in.ref.p_W_m = Vec3(0.5, 0.0, -2.0);
  const RotorVector good = c.update(in);
  ControllerObservation bad = in;
  bad.gyro_B_radps[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.update(bad), good);
  EXPECT_FALSE(c.input_valid());
  ControllerObservation bad_ref = in;
  bad_ref.ref.a_W_mps2[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.update(bad_ref), good);
  c.update(in);
  EXPECT_TRUE(c.input_valid());
}

TEST(CascadeController, TelemetryRepeatsTheScalarOmegaOnEveryAxis) {
  const model::VehicleParams veh;
  CascadeParams cp;
  cp.mrac.omega_mode = OmegaMode::kScalar;
  cp.mrac.gamma_omega = 50.0;
  CascadeController c(veh, cp);
  ControllerObservation in = hover_obs(veh, Vec3::Zero());
  c.reset(in);
  in.ref.p_W_m = Vec3(0.3, -0.2, 0.1);
  for (int k = 0; k < 200; ++k) {
    in.gyro_B_radps = Vec3(0.1, -0.2, 0.05);
    c.update(in);
  }
  const std::vector<std::string> names = c.telemetry_names();
  std::vector<double> v(names.size());
  c.write_telemetry(v.data());
  auto at = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return v[i];
    ADD_FAILURE() << "no column " << n;
    return 0.0;
  };
  EXPECT_EQ(at("omega_hat_p"), at("omega_hat_q"));
  EXPECT_EQ(at("omega_hat_q"), at("omega_hat_r"));
  EXPECT_NE(at("omega_hat_p"), 1.0);  // it did adapt: the check can fail
  EXPECT_EQ(at("x_ref_m"), 0.3);
}

TEST(CascadeController, RejectsInvalidParametersWithTheKey) {
  CascadeParams cp;
  cp.rate_hz = 0.0;
  try {
    CascadeController c(model::VehicleParams{}, cp);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate_hz = 0: expected a number in [10, 100000] Hz"),
              std::string::npos)
        << e.what();
  }
  cp = CascadeParams{};
  cp.mrac.reference_poles_radps[2] = 1e4;  // a dt >= 1
  try {
    CascadeController c(model::VehicleParams{}, cp);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mrac.reference_poles_radps", 0), 0u) << e.what();
  }
  cp = CascadeParams{};
  cp.indi.filter.natural_freq_radps = 2000.0;  // above pi / dt at 500 Hz
  try {
    CascadeController c(model::VehicleParams{}, cp);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("indi.filter.natural_freq_radps", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace rotorftc::control
