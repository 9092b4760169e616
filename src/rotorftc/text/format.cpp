#include "rotorftc/text/format.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace rotorftc::text {
namespace {

std::string not_finite(double v) { return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"); }

template <class... Args>
std::string chars(double v, Args... args) {
  if (!std::isfinite(v)) return not_finite(v);
  std::string out(64, '\0');
  for (;;) {
    const auto r = std::to_chars(out.data(), out.data() + out.size(), v, args...);
    if (r.ec == std::errc()) {
      out.resize(static_cast<std::size_t>(r.ptr - out.data()));
      return out;
    }
    out.resize(out.size() * 4);  // 1e308 in fixed notation with many decimals
  }
}

}  // namespace

std::string shortest_text(double v) { return chars(v); }

std::string fixed_text(double v, int digits) {
  return chars(v, std::chars_format::fixed, digits < 0 ? 0 : digits);
}

std::string general_text(double v, int significant) {
  return chars(v, std::chars_format::general, significant < 1 ? 1 : significant);
}

std::string zero_padded(long long v, int width) {
  std::string s = std::to_string(v < 0 ? -v : v);
  if (static_cast<int>(s.size()) < width) s.insert(0, static_cast<std::size_t>(width) - s.size(), '0');
  return v < 0 ? "-" + s : s;
}

}  // namespace rotorftc::text
