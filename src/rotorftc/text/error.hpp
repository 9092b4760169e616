#pragma once
// Errors in user input: the message names the file, the line or key, the value and what was
// expected, in the form "FILE:LINE: key: message" so editors can jump to it.
#include <stdexcept>
#include <string>

namespace rotorftc::text {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line: message" (line <= 0 omits the line).
std::string located(const std::string& file, long line, const std::string& message);

}  // namespace rotorftc::text
