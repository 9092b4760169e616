#pragma once
// Parameter checks shared by the control blocks: "key = value: expected ..." (as model/).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rotorftc/math/types.hpp"

namespace rotorftc::control::detail {

/// Throws std::invalid_argument "key = value: expected <expected>" unless ok and value is finite.
inline void require(bool ok, const char* key, double value, const char* expected) {
  if (!ok || !std::isfinite(value)) {
    std::ostringstream os;
    os << key << " = " << value << ": expected " << expected;
    throw std::invalid_argument(os.str());
  }
}

/// Same check per component of a 3-vector; the key gets the index ("key[1]").
template <typename Pred>
inline void require_each(const Vec3& v, Pred ok, const char* key, const char* expected) {
  for (int i = 0; i < 3; ++i) {
    if (!ok(v[i]) || !std::isfinite(v[i])) {
      std::ostringstream os;
      os << key << "[" << i << "] = " << v[i] << ": expected " << expected;
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace rotorftc::control::detail
