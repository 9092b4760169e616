#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include <cmath>

#include "rotorftc/sim/integrator.hpp"

namespace rotorftc::sim {
namespace {

// A manoeuvre that exercises every term: asymmetric rotor commands, tumbling, drag, gyroscopics.
model::StateVector fly(const model::MultirotorPlant& plant, Integrator m, double h, double t_end) {
  model::PlantState s = plant.hover_state(Vec3::Zero());
  s.omega_B_radps = Vec3(0.5, -0.3, 0.2);
  model::StateVector x = model::pack(s);
  model::PlantInput in;
  in.rotor_cmd_rpm = rotorftc::testing::rv({4700, 4300, 4500, 4350});
  in.wind_W_mps = Vec3(1.0, -0.5, 0.2);
  const long n = std::lround(t_end / h);
  const model::MultirotorPlant::StepInput step = plant.prepare(in);
  for (long k = 0; k < n; ++k) x = integrate(plant, m, x, step, h);
  return x;
}

TEST(Integrator, Rk4ErrorFallsAbout16FoldWhenTheStepHalves) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  const double t_end = 2.0;
  const model::StateVector ref = fly(plant, Integrator::kRk4, 1.0 / 3200.0, t_end);
  const double e1 = (fly(plant, Integrator::kRk4, 0.02, t_end) - ref).norm();
  const double e2 = (fly(plant, Integrator::kRk4, 0.01, t_end) - ref).norm();
  const double ratio = e1 / e2;
  EXPECT_GT(ratio, 12.0) << "e(h)=" << e1 << " e(h/2)=" << e2;
  EXPECT_LT(ratio, 20.0) << "e(h)=" << e1 << " e(h/2)=" << e2;
}

TEST(Integrator, EulerErrorFallsAboutTwofoldWhenTheStepHalves) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  const double t_end = 2.0;
  const model::StateVector ref = fly(plant, Integrator::kRk4, 1.0 / 3200.0, t_end);
  const double e1 = (fly(plant, Integrator::kEuler, 0.002, t_end) - ref).norm();
  const double e2 = (fly(plant, Integrator::kEuler, 0.001, t_end) - ref).norm();
  EXPECT_NEAR(e1 / e2, 2.0, 0.3);
}

TEST(Integrator, KeepsTheQuaternionUnit) {
  const model::MultirotorPlant plant{model::VehicleParams{}};
  const model::StateVector x = fly(plant, Integrator::kEuler, 0.005, 3.0);
  EXPECT_NEAR(x.segment<4>(6).norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace rotorftc::sim
