#include <gtest/gtest.h>

#include "../support/rotor_vector.hpp"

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

}  // namespace
}  // namespace rotorftc::model
