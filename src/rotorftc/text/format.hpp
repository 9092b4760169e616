#pragma once
// Numbers as text without fixed-size buffers: every function returns a std::string of whatever
// length the value needs (a 1e300 in fixed notation is 300 digits, a name can be 5000 characters).
#include <string>

namespace rotorftc::text {

/// Shortest text that reads back to the same double (std::to_chars); "nan", "inf", "-inf".
std::string shortest_text(double v);
/// Fixed notation with `digits` decimals (printf's %.Nf, any magnitude); "nan", "inf", "-inf".
std::string fixed_text(double v, int digits);
/// `significant` significant digits, like printf's %.Ng (shortest of fixed and scientific).
std::string general_text(double v, int significant);
/// A non-negative integer zero-padded to at least `width` digits (printf's %0*lld).
std::string zero_padded(long long v, int width);

}  // namespace rotorftc::text
