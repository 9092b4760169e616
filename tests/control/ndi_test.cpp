// The NDI rate law in isolation. The truth it is checked against is the plant
// (model::MultirotorPlant::derivative, Euler's equations with p|p| drag and rotor gyroscopics,
// written independently of the controller) and, for the gyroscopic term, the angular momentum of
// the spinning rotors worked out here by hand.
#include "rotorftc/control/ndi_controller.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"

#include "../support/ring_vehicle.hpp"

#include "rotorftc/control/allocation.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/math/rotation.hpp"
#include "rotorftc/model/multirotor.hpp"

namespace rotorftc::control {
namespace {

constexpr double kDt = 1.0 / 500.0;

/// Angular acceleration of the true plant with the rotors held at `rpm` (instantaneous
/// actuators: the rotor state is the command).
Vec3 plant_angular_acceleration(const model::VehicleParams& v, const Vec3& omega,
                                const RotorVector& rpm) {
  const model::MultirotorPlant plant(v);
  model::PlantState s;
  s.q_WB = math::quat_from_euler(Vec3(0.1, -0.05, 0.3));
  s.omega_B_radps = omega;
  s.rotor_speed_rpm = rpm;
  model::PlantInput in;
  in.rotor_cmd_rpm = rpm;
  const model::StateVector dx = plant.derivative(model::pack(s), in);
  return dx.segment<3>(model::kRate);
}

/// The rotor speeds the allocator gives for hover thrust and moment M (must fit: checked).
RotorVector allocate(const model::VehicleParams& v, const Vec3& M) {
  Allocator a(AllocationParams{}, model::Airframe(v));
  const RotorVector cmd = a.allocate(v.mass_kg * v.gravity_mps2, M);
  EXPECT_FALSE(a.status().rotor_saturated) << "the test's moment must fit the rotors";
  EXPECT_NEAR((a.status().wrench_allocated.tail<3>() - M).norm(), 0.0, 1e-12);
  return cmd;
}

class NdiExactModel : public ::testing::TestWithParam<int> {};

TEST_P(NdiExactModel, ReachesTheCommandedAngularAccelerationInOneStep) {
  // Exact model (the plant's own parameters, rotational drag on, gyroscopic moment of the
  // rotors included), a body rotating about all three axes, instantaneous actuators: the moment
  // NDI asks for gives the commanded angular acceleration at once. The rotors' gyroscopic moment
  // depends on the speeds that realise the moment, so the inversion is evaluated at its own
  // allocation until that settles (J_T Omega is 1e-4 of J omega: two passes suffice).
  const model::VehicleParams v =
      GetParam() == 4 ? model::VehicleParams{} : testing::ring_vehicle(GetParam());
  NdiParams p;
  NdiRateController ndi(p, v, kDt);
  const Vec3 omega(1.2, -0.7, 0.5);
  const Vec3 nu(12.0, -7.0, 3.0);
  const Vec3 rate_cmd = omega + nu.cwiseQuotient(p.rate_gain_1ps);  // K (R - omega) = nu
  RotorVector rpm = model::Airframe(v).hover_speed_rpm(v.mass_kg * v.gravity_mps2);
  for (int pass = 0; pass < 4; ++pass) {
    const Vec3 M = ndi.update(omega, rate_cmd, rpm, /*has_rotor_speed=*/true);
    ASSERT_NEAR((ndi.status().nu_radps2 - nu).norm(), 0.0, 1e-12);
    rpm = allocate(v, M);
  }
  const Vec3 omega_dot = plant_angular_acceleration(v, omega, rpm);
  EXPECT_NEAR((omega_dot - nu).norm(), 0.0, 1e-9 * nu.norm()) << omega_dot.transpose();

  // Without the coupling terms (J nu alone) the same command misses: the test rotates fast
  // enough for omega x J omega to matter.
  const RotorVector rpm_plain = allocate(v, v.inertia_kgm2.cwiseProduct(nu));
  EXPECT_GT((plant_angular_acceleration(v, omega, rpm_plain) - nu).norm(), 0.5);
}

INSTANTIATE_TEST_SUITE_P(RotorCounts, NdiExactModel, ::testing::Values(4, 6, 8));

TEST(Ndi, InversionIsEulersEquationsWithTheRotorMomentum) {
  // By hand: M = J nu + omega x (J omega + H) + k omega|omega|, with H the angular momentum of
  // the rotors: J_T Omega_i about -z_B (FRD) for a counter-clockwise rotor seen from above.
  model::VehicleParams v;
  v.rotor_inertia_kgm2 = 1e-4;
  const NdiRateController ndi(NdiParams{}, v, kDt);
  const Vec3 w(0.8, -1.1, 0.4), nu(3.0, 1.0, -2.0);
  RotorVector rpm(4);
  rpm << 5000.0, 4000.0, 4500.0, 4200.0;  // rotors 1, 2 ccw; 3, 4 cw
  const double rad = 2.0 * kPi / 60.0;
  const double Hz = -1e-4 * rad * ((5000.0 + 4000.0) - (4500.0 + 4200.0));
  const Vec3 J = v.inertia_kgm2;
  const Vec3 Jw = J.cwiseProduct(w);
  const Vec3 expected(J[0] * nu[0] + w[1] * (Jw[2] + Hz) - w[2] * Jw[1] + 1e-3 * w[0] * w[0],
                      J[1] * nu[1] + w[2] * Jw[0] - w[0] * (Jw[2] + Hz) - 1e-3 * w[1] * w[1],
                      J[2] * nu[2] + w[0] * Jw[1] - w[1] * Jw[0] + 1e-3 * w[2] * w[2]);
  EXPECT_NEAR((ndi.moment_for(nu, w, rpm) - expected).norm(), 0.0, 1e-15);
  EXPECT_NEAR(ndi.rotor_momentum(rpm)[2], Hz, 1e-12 * std::abs(Hz));
}

TEST(Ndi, InertiaModelScalesTheMomentItAsksFor) {
  // At rest (no coupling) M = J nu: a controller believing twice the inertia asks for twice the
  // moment; the real vehicle then accelerates at 2 nu.
  model::VehicleParams v, heavy;
  heavy.inertia_kgm2 *= 2.0;
  NdiRateController a(NdiParams{}, v, kDt), b(NdiParams{}, heavy, kDt);
  const RotorVector rpm = model::Airframe(v).hover_speed_rpm(v.mass_kg * v.gravity_mps2);
  const Vec3 Ma = a.update(Vec3::Zero(), Vec3(0.1, 0.2, -0.1), rpm, true);
  const Vec3 Mb = b.update(Vec3::Zero(), Vec3(0.1, 0.2, -0.1), rpm, true);
  EXPECT_NEAR((Mb - 2.0 * Ma).norm(), 0.0, 1e-15);
}

TEST(Ndi, RotorModelIsTheFirstOrderLagOfTheCommands) {
  // Without measured speeds, H comes from Eq. 5 stepped exactly: after one step towards a held
  // command u from Omega_0 the model is u + (Omega_0 - u) e^{-omega_0 dt}.
  model::VehicleParams v;
  v.rotor_inertia_kgm2 = 1e-4;
  NdiRateController ndi(NdiParams{}, v, kDt);
  const RotorVector start = RotorVector::Constant(4, 4000.0);
  ndi.reset(start);
  const RotorVector u = RotorVector::Constant(4, 5000.0);
  ndi.commit(u, Vec3::Zero());
  ndi.update(Vec3::Zero(), Vec3::Zero(), RotorVector(), false);
  const double expected = 5000.0 + (4000.0 - 5000.0) * std::exp(-30.0 * kDt);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ndi.status().rotor_model_rpm[i], expected, 1e-9);
}

TEST(Ndi, IntegralHoldsOnAnAxisAllocationCannotFollow) {
  NdiParams p;
  p.rate_integral_gain_1ps2 = Vec3(50.0, 50.0, 5.0);
  const model::VehicleParams v;
  NdiRateController ndi(p, v, kDt);
  const RotorVector rpm = model::Airframe(v).hover_speed_rpm(v.mass_kg * v.gravity_mps2);
  const Vec3 e(0.2, 0.2, 0.0);
  // Roll asked for more than allocation gave (positive saturation), pitch given in full.
  for (int k = 0; k < 100; ++k) {
    const Vec3 M = ndi.update(Vec3::Zero(), e, rpm, true);
    ndi.commit(rpm, Vec3(M[0] - 0.1, M[1], M[2]));
  }
  ndi.update(Vec3::Zero(), e, rpm, true);
  EXPECT_EQ(ndi.status().integral_radps2[0], 0.0);
  EXPECT_NEAR(ndi.status().integral_radps2[1], 100 * kDt * 50.0 * 0.2, 1e-9);
  // An error pointing back out of the saturation still integrates.
  const Vec3 M = ndi.update(Vec3::Zero(), Vec3(-0.2, 0.0, 0.0), rpm, true);
  ndi.commit(rpm, Vec3(M[0] - 0.1, M[1], M[2]));
  ndi.update(Vec3::Zero(), Vec3::Zero(), rpm, true);
  EXPECT_NEAR(ndi.status().integral_radps2[0], -kDt * 50.0 * 0.2, 1e-12);
}

TEST(Ndi, RejectsARateLoopFasterThanTheController) {
  NdiParams p;
  p.rate_gain_1ps = Vec3(30.0, 600.0, 8.0);  // 600 * 1/500 > 1
  EXPECT_THROW(NdiRateController(p, model::VehicleParams{}, kDt), std::invalid_argument);
}

TEST(NdiController, UpdateAllocatesNothingForFourSixAndEightRotors) {
  for (const model::VehicleParams& veh :
       {model::VehicleParams{}, testing::ring_vehicle(6), testing::ring_vehicle(8)}) {
    NdiController c(veh, CascadeParams{}, NdiParams{});
    const HelixTrajectory traj{HelixParams{}};
    ControllerObservation in;
    in.p_W_m = traj.start_point_W_m();
    in.rotor_speed_rpm = model::Airframe(veh).hover_speed_rpm(veh.mass_kg * veh.gravity_mps2);
    in.has_rotor_speed = true;
    c.reset(in);
    std::vector<double> telemetry(c.telemetry_names().size());
    math::Rng rng(1);
    const long before = testing::allocations();
    for (int k = 0; k < 5000; ++k) {
      in.t_s = k * c.dt_s();
      in.gyro_B_radps = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      in.euler_rad = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.05;
      in.q_WB = math::quat_from_euler(in.euler_rad);
      in.ref = traj.evaluate(in.t_s);
      c.update(in);
      c.write_telemetry(telemetry.data());
    }
    EXPECT_EQ(testing::allocations() - before, 0) << veh.n_rotors() << " rotors";
  }
}

}  // namespace
}  // namespace rotorftc::control
