#include "rotorftc/text/text_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <system_error>
#include <filesystem>

#include "rotorftc/text/error.hpp"

namespace rotorftc::io {

std::string located(const std::string& file, long line, const std::string& message) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ':' << line;
  os << ": " << message;
  return os.str();
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(located(path, 0, "no such file"));
  if (std::filesystem::is_directory(path, ec))
    throw InputError(located(path, 0, "is a directory, expected a file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located(path, 0, "cannot be opened for reading"));
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  long line = 1;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') ++line;
    if (u < 0x20 && c != '\n' && c != '\r' && c != '\t') {
      std::ostringstream os;
      os << "binary content (byte 0x" << std::hex << static_cast<int>(u)
         << "), expected a text file";
      throw InputError(located(path, line, os.str()));
    }
  }
  return text;
}

std::string_view trim(std::string_view s) {
  const char* blanks = " \t\r";
  const auto b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(blanks);
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> split(std::string_view s, char delim) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto pos = s.find(delim, start);
    if (pos == std::string_view::npos) {
      out.push_back(s.substr(start));
      return out;
    }
    out.push_back(s.substr(start, pos - start));
    start = pos + 1;
  }
}

bool parse_double(std::string_view s, double* out) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || ptr != s.data() + s.size()) return false;
  *out = v;
  return true;
}

bool parse_finite_double(std::string_view s, double* out) {
  double v = 0.0;
  if (!parse_double(s, &v) || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace rotorftc::io
