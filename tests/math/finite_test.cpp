// math::all_finite against std::isfinite value by value, over every kind of argument it takes.
#include "rotorftc/math/finite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "rotorftc/math/types.hpp"

namespace rotorftc::math {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kMax = std::numeric_limits<double>::max();

TEST(AllFinite, AgreesWithIsfiniteForEverySpecialValueInEveryPosition) {
  const double specials[] = {kInf, -kInf, kNan, -kNan};
  for (double bad : specials) {
    for (int i = 0; i < 3; ++i) {
      Vec3 v(1.0, -2.0, 3.0);
      EXPECT_TRUE(all_finite(v));
      v[i] = bad;
      EXPECT_FALSE(all_finite(v)) << "value " << bad << " at " << i;
      EXPECT_FALSE(all_finite(Vec3::Zero().eval(), v, 1.0));
    }
    EXPECT_FALSE(all_finite(bad));
    Quat q = Quat::Identity();
    q.x() = bad;
    EXPECT_FALSE(all_finite(q));
  }
}

TEST(AllFinite, HugeFiniteValuesDoNotOverflowIntoARejection) {
  // A plain sum of these overflows to inf (then inf - inf = NaN); every value is finite.
  const Vec3 big(kMax, kMax, -kMax);
  EXPECT_TRUE(std::isfinite(big[0]) && std::isfinite(big[1]) && std::isfinite(big[2]));
  EXPECT_TRUE(all_finite(big, kMax, -kMax));
  EXPECT_TRUE(all_finite(std::numeric_limits<double>::denorm_min(), -0.0));
}

TEST(AllFinite, EmptyRotorVectorAndNoArgumentsAreFinite) {
  RotorVector empty;
  EXPECT_TRUE(all_finite(empty));
  EXPECT_TRUE(all_finite());
  RotorVector r = RotorVector::Constant(6, 4400.0);
  EXPECT_TRUE(all_finite(r));
  r[5] = kNan;
  EXPECT_FALSE(all_finite(r));
}

}  // namespace
}  // namespace rotorftc::math
