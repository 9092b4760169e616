#pragma once
// RotorVector from a brace list, for tests: rv({4000, 4000, 3000, 3000}).
#include <initializer_list>

#include "rotorftc/math/types.hpp"

namespace rotorftc::testing {

inline RotorVector rv(std::initializer_list<double> values) {
  RotorVector r(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double v : values) r[i++] = v;
  return r;
}

}  // namespace rotorftc::testing
