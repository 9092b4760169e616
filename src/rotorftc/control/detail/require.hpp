#pragma once
// Parameter checks of the control blocks: "key = value: expected ..." (math/require.hpp), plus a
// per-component check of 3-vectors.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "rotorftc/math/require.hpp"
#include "rotorftc/math/types.hpp"

namespace rotorftc::control::detail {

using rotorftc::require;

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
