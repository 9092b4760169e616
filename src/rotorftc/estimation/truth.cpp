#include "rotorftc/estimation/truth.hpp"

#include "rotorftc/math/rotation.hpp"

namespace rotorftc::estimation {

void TruthEstimator::update(const EstimatorInput& in, StateEstimate* out) {
  out->t_s = in.t_s;
  out->p_W_m = in.truth.p_W_m;
  out->v_W_mps = in.truth.v_W_mps;
  out->q_WB = in.truth.q_WB;
  out->euler_rad = math::euler_from_quat(in.truth.q_WB);
  out->omega_B_radps = in.truth.omega_B_radps;
  out->gyro_B_radps = in.sensors.imu.gyro_B_radps;
  out->accel_B_mps2 = specific_force_at_com(in.sensors.imu.accel_B_mps2,
                                            in.sensors.imu.gyro_B_radps, imu_position_m_);
}

}  // namespace rotorftc::estimation
