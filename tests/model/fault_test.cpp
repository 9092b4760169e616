#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

#include <limits>
#include <stdexcept>

#include "rotorftc/model/fault.hpp"

namespace rotorftc::model {
namespace {

TEST(Fault, StepAppliesFromOnsetOn) {
  FaultSchedule s(4);
  FaultEvent e;
  e.rotor = 0;
  e.loss = 0.4;
  e.t_start_s = 10.0;
  s.add(e);
  EXPECT_EQ(s.effectiveness(9.999), RotorVector::Ones(4));
  EXPECT_DOUBLE_EQ(s.effectiveness(10.0)[0], 0.6);
  EXPECT_DOUBLE_EQ(s.loss(30.0)[0], 0.4);
  EXPECT_DOUBLE_EQ(s.effectiveness(30.0)[1], 1.0);
}

TEST(Fault, RampIsLinearBetweenLevels) {
  FaultEvent e;
  e.kind = FaultKind::kRamp;
  e.loss_start = 0.1;
  e.loss = 0.5;
  e.t_start_s = 2.0;
  e.ramp_s = 4.0;
  EXPECT_DOUBLE_EQ(e.loss_at(1.9), 0.0);
  EXPECT_DOUBLE_EQ(e.loss_at(2.0), 0.1);
  EXPECT_DOUBLE_EQ(e.loss_at(4.0), 0.3);
  EXPECT_DOUBLE_EQ(e.loss_at(100.0), 0.5);
}

TEST(Fault, IntermittentFollowsPeriodAndDuty) {
  FaultEvent e;
  e.kind = FaultKind::kIntermittent;
  e.loss = 0.7;
  e.t_start_s = 1.0;
  e.period_s = 2.0;
  e.duty = 0.25;
  EXPECT_DOUBLE_EQ(e.loss_at(1.1), 0.7);  // first 0.5 s of each 2 s period
  EXPECT_DOUBLE_EQ(e.loss_at(1.6), 0.0);
  EXPECT_DOUBLE_EQ(e.loss_at(3.2), 0.7);
  EXPECT_DOUBLE_EQ(e.loss_at(4.0), 0.0);
}

TEST(Fault, EventsOnOneRotorCombineMultiplicativelyAndClear) {
  FaultSchedule s(4);
  FaultEvent a;
  a.rotor = 2;
  a.loss = 0.5;
  FaultEvent b = a;
  b.loss = 0.2;
  b.t_end_s = 5.0;
  s.add(a);
  s.add(b);
  EXPECT_DOUBLE_EQ(s.effectiveness(1.0)[2], 0.5 * 0.8);
  EXPECT_DOUBLE_EQ(s.effectiveness(6.0)[2], 0.5);
}

TEST(Fault, ValidateRejectsOutOfRangeValuesNamingTheKey) {
  FaultEvent e;
  e.loss = 1.2;
  try {
    e.validate();
    FAIL() << "loss above 1 accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("loss = 1.2"), std::string::npos) << ex.what();
  }
  e.loss = 0.5;
  e.rotor = 4;  // rotor 5: a valid event, but not on a quadrotor
  EXPECT_NO_THROW(e.validate());
  FaultSchedule quad(4), hexa(6);
  try {
    quad.add(e);
    FAIL() << "rotor 5 accepted on a quadrotor";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("rotor = 5: expected a rotor number from 1 to 4"),
              std::string::npos)
        << ex.what();
  }
  EXPECT_NO_THROW(hexa.add(e));
  EXPECT_EQ(hexa.effectiveness(1e9).size(), 6);
  e.rotor = kMaxRotors;  // rotor 9: beyond any vehicle
  EXPECT_THROW(e.validate(), std::invalid_argument);
  e.rotor = 0;
  e.t_start_s = -1;
  EXPECT_THROW(e.validate(), std::invalid_argument);
  FaultEvent lost;
  lost.loss = 1.0;  // a lost rotor is a valid input
  EXPECT_NO_THROW(lost.validate());
}

// The simulator evaluates the schedule only at next_change_s(t): held in between, the
// effectiveness must equal a fresh evaluation at every step, for every kind of fault and
// overlapping events, on step grids that do and do not land on the breakpoints.
TEST(Fault, EffectivenessHeldUntilNextChangeEqualsEvaluationAtEveryStep) {
  FaultSchedule s(6);
  FaultEvent step;
  step.rotor = 0;
  step.loss = 0.5;
  step.t_start_s = 1.0;
  step.t_end_s = 3.0;
  s.add(step);
  FaultEvent ramp;
  ramp.rotor = 1;
  ramp.kind = FaultKind::kRamp;
  ramp.t_start_s = 0.5;
  ramp.ramp_s = 0.7;
  ramp.loss_start = 0.1;
  ramp.loss = 0.9;
  s.add(ramp);
  FaultEvent flicker;
  flicker.rotor = 1;
  flicker.kind = FaultKind::kIntermittent;
  flicker.t_start_s = 2.0;
  flicker.t_end_s = 2.5;
  flicker.period_s = 0.1;
  flicker.duty = 0.3;
  s.add(flicker);
  FaultEvent total = step;
  total.rotor = 5;
  total.loss = 1.0;
  total.t_start_s = 2.2;
  total.t_end_s = std::numeric_limits<double>::infinity();
  s.add(total);
  for (double dt : {1e-3, 7.3e-4, 0.05}) {
    RotorVector held = RotorVector::Ones(6);
    double next = -std::numeric_limits<double>::infinity();
    int evaluations = 0, steps = 0;
    for (int k = 0; k * dt < 4.0; ++k, ++steps) {
      const double t = k * dt;
      if (t >= next) {
        s.update_effectiveness(t, &held);
        next = s.next_change_s(t);
        ++evaluations;
      }
      ASSERT_EQ(held, s.effectiveness(t)) << "dt " << dt << " t " << t;
    }
    // Evaluated during the ramp and the intermittent window, not at every step.
    EXPECT_LT(evaluations, steps * 3 / 4) << "dt " << dt;
  }
  EXPECT_EQ(s.next_change_s(10.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(FaultSchedule(4).next_change_s(0.0), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace rotorftc::model
