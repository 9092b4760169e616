// The controllers' event ring: events come out in the order they went in, a full ring drops the
// oldest (never the newest, which is the one a user is looking for after a fault), and long
// texts are cut to the fixed fields instead of overrunning them.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "rotorftc/control/controller.hpp"

namespace rotorftc::control {
namespace {

TEST(EventQueue, FirstInFirstOutAndEmptyAfterwards) {
  EventQueue<4> q;
  q.push(1.0, "a", "one");
  q.push(2.0, "b", "two");
  ControllerEvent e;
  ASSERT_TRUE(q.pop(&e));
  EXPECT_EQ(e.t_s, 1.0);
  EXPECT_STREQ(e.kind, "a");
  ASSERT_TRUE(q.pop(&e));
  EXPECT_STREQ(e.detail, "two");
  EXPECT_FALSE(q.pop(&e));
  EXPECT_FALSE(q.pop(nullptr));
}

TEST(EventQueue, AFullRingDropsTheOldest) {
  EventQueue<3> q;
  for (int i = 0; i < 7; ++i) q.push(i, "k", std::to_string(i).c_str());
  EXPECT_EQ(q.size(), 3);
  ControllerEvent e;
  for (int i = 4; i < 7; ++i) {
    ASSERT_TRUE(q.pop(&e));
    EXPECT_EQ(e.t_s, static_cast<double>(i));
  }
  EXPECT_FALSE(q.pop(&e));
  q.push(9.0, "k", "x");
  q.clear();
  EXPECT_FALSE(q.pop(&e));
}

TEST(EventQueue, LongTextsAreCutToTheFields) {
  EventQueue<2> q;
  const std::string long_kind(100, 'k'), long_detail(500, 'd');
  q.push(0.0, long_kind.c_str(), long_detail.c_str());
  ControllerEvent e;
  ASSERT_TRUE(q.pop(&e));
  EXPECT_EQ(std::strlen(e.kind), sizeof(e.kind) - 1);
  EXPECT_EQ(std::strlen(e.detail), sizeof(e.detail) - 1);
}

}  // namespace
}  // namespace rotorftc::control
