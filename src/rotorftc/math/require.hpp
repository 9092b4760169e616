#pragma once
// Parameter checks for validate() functions: throw std::invalid_argument with
// "key = value: expected ..." (Drake's DRAKE_THROW_UNLESS style), so callers can add the file
// and line.
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rotorftc {

/// Unless `ok` and `value` is finite, throws "key = value: expected <expected>".
inline void require(bool ok, const char* key, double value, const char* expected) {
  if (!ok || !std::isfinite(value)) {
    std::ostringstream os;
    os << key << " = " << value << ": expected " << expected;
    throw std::invalid_argument(os.str());
  }
}

/// As require(), but an infinite value passes when `ok` (for limits where inf means "none").
inline void require_not_nan(bool ok, const char* key, double value, const char* expected) {
  if (!ok || std::isnan(value)) {
    std::ostringstream os;
    os << key << " = " << value << ": expected " << expected;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace rotorftc
