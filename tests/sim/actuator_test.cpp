#include <gtest/gtest.h>

#include "rotorftc/sim/actuator.hpp"

namespace rotorftc::sim {
namespace {

TEST(EscActuator, PassesCommandsThroughWithoutActuatorFaults) {
  model::FaultSchedule faults(4);
  model::FaultEvent rotor_loss;  // a rotor fault is the plant's, not the actuator's
  rotor_loss.loss = 1.0;
  faults.add(rotor_loss);
  EscActuator a(&faults);
  a.reset();
  const RotorVector u = (RotorVector(4) << 4000, 4100, 4200, 4300).finished();
  RotorVector out;
  a.apply(1.0, u, &out);
  EXPECT_EQ(out, u);
}

TEST(EscActuator, AStuckMotorHoldsItsCommandFromTheOnsetBlendedByTheLevel) {
  model::FaultSchedule faults(4);
  model::FaultEvent e;
  e.target = model::FaultTarget::kActuatorStuck;
  e.rotor = 2;
  e.loss = 0.75;
  e.t_start_s = 1.0;
  e.t_end_s = 3.0;
  faults.add(e);
  EscActuator a(&faults);
  a.reset();
  RotorVector u = RotorVector::Constant(4, 4000.0), out;
  a.apply(0.5, u, &out);
  EXPECT_EQ(out, u);
  a.apply(1.0, u, &out);  // onset: held at 4000
  EXPECT_EQ(out[2], 4000.0);
  u[2] = 5000.0;
  a.apply(2.0, u, &out);
  EXPECT_DOUBLE_EQ(out[2], 0.25 * 5000.0 + 0.75 * 4000.0);
  EXPECT_EQ(out[1], 4000.0);
  a.apply(3.0, u, &out);  // cleared
  EXPECT_EQ(out[2], 5000.0);
}

}  // namespace
}  // namespace rotorftc::sim
