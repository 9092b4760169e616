#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rotorftc/environment/wind.hpp"
#include "rotorftc/sensors/imu.hpp"
#include "rotorftc/sim/simulation.hpp"
#include "rotorftc/sim/stepper.hpp"

namespace rotorftc::sim {
namespace {

/// A command that depends on what the source sees (time, state, IMU), so that any difference
/// in the order of faults, wind, IMU and integration between run() and Stepper shows.
RotorVector law(const model::MultirotorPlant& plant, double t, const model::PlantState& x,
                const sensors::ImuSample& imu) {
  const RotorVector hover =
      plant.airframe().hover_speed_rpm(plant.params().mass_kg * plant.params().gravity_mps2);
  RotorVector u = hover;
  for (int i = 0; i < u.size(); ++i)
    u[i] *= 1.0 + 0.05 * (x.p_W_m.z() + 2.0) + 0.05 * x.v_W_mps.z() +
            0.01 * imu.gyro_B_radps[i % 3] + 0.002 * std::sin(7.0 * t + i);
  return u;
}

class LawSource final : public CommandSource {
 public:
  explicit LawSource(const model::MultirotorPlant& p) : plant_(p) {}
  RotorVector command(const Observation& o) override { return law(plant_, o.t_s, o.truth, o.imu); }

 private:
  const model::MultirotorPlant& plant_;
};

struct Rig {
  model::MultirotorPlant plant{model::VehicleParams{}};
  SimConfig cfg;
  model::FaultSchedule faults{4};
  environment::WindParams wp;
  Rig(double duration_s, int decimation) {
    cfg.duration_s = duration_s;
    cfg.control_decimation = decimation;
    model::FaultEvent e;
    e.rotor = 0;
    e.loss = 0.3;
    e.t_start_s = 0.2035;  // not on a control step
    faults.add(e);
    wp.dryden.enabled = true;
  }
};

TEST(Stepper, SameNumbersAsRunWithTurbulenceFaultsAndNoise) {
  for (int decim : {1, 2, 5}) {
    Rig a(0.7, decim);
    environment::WindModel wind_a(a.wp, 11), wind_b(a.wp, 11);
    sensors::ImuParams ip;
    ip.gyro_noise_density_radps_rthz = 1e-3;
    ip.accel_noise_density_mps2_rthz = 2e-2;
    sensors::Imu imu_a(ip, 5), imu_b(ip, 5);
    const model::PlantState s0 = a.plant.hover_state(Vec3(0, 0, -2));

    Simulation sim(a.plant, a.cfg, a.faults, &wind_a, &imu_a);
    LawSource src(a.plant);
    const RunResult r = sim.run(s0, src, nullptr);

    Stepper st(a.plant, a.cfg, a.faults, &wind_b, &imu_b);
    st.reset(s0);
    int calls = 0;
    while (!st.done()) {
      st.step(law(a.plant, st.t_s(), st.state(), st.imu()));
      ++calls;
    }
    EXPECT_EQ(st.status(), r.status);
    EXPECT_EQ(st.physics_steps(), r.steps);
    EXPECT_EQ(calls, (r.steps + decim - 1) / decim) << "decimation " << decim;
    EXPECT_EQ(st.state().p_W_m, r.final_state.p_W_m) << "decimation " << decim;
    EXPECT_EQ(st.state().q_WB.coeffs(), r.final_state.q_WB.coeffs());
    EXPECT_EQ(st.state().rotor_speed_rpm, r.final_state.rotor_speed_rpm);
  }
}

TEST(Stepper, StopsOnACrashLikeRun) {
  Rig a(5.0, 2);
  a.cfg.crash_altitude_m = 0.0;
  const model::PlantState s0 = a.plant.hover_state(Vec3(0, 0, -1));
  Stepper st(a.plant, a.cfg, a.faults, nullptr, nullptr);
  st.reset(s0);
  const RotorVector off = RotorVector::Zero(4);
  while (!st.done()) st.step(off);  // rotors off: it falls
  EXPECT_EQ(st.status(), Status::kCrashed);
  EXPECT_EQ(st.message(), "altitude below crash_altitude_m");
  EXPECT_LT(st.t_s(), 1.0);
  const double t = st.t_s();
  st.step(off);  // nothing moves after the end
  EXPECT_EQ(st.t_s(), t);
}

}  // namespace
}  // namespace rotorftc::sim
