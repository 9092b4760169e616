#pragma once
// Shared by the libFuzzer targets: a scratch directory that mirrors the repository's scenarios/
// and vehicles/ (so `base:` and `vehicle:` paths of the seeds resolve), writing an input there,
// and the contract every target checks: an input either parses or throws text::InputError (exit
// 2). Any other exception is a finding: it is printed and the process aborts, which libFuzzer
// reports as a crash with the input saved.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "rotorftc/text/error.hpp"

namespace rotorftc::fuzz {

namespace fs = std::filesystem;

/// DIR/scenarios/{paper,ftc,ablation}, DIR/vehicles, DIR/campaigns: copies of the repository's,
/// made once per process.
inline const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    fs::path d = fs::path(tmp != nullptr && *tmp ? tmp : "/tmp") /
                 ("rotorftc_fuzz_" + std::to_string(::getpid()));
    fs::remove_all(d);
    const fs::path src(ROTORFTC_SOURCE_DIR);
    for (const char* sub : {"scenarios", "vehicles", "campaigns"}) {
      fs::create_directories(d / sub);
      fs::copy(src / sub, d / sub, fs::copy_options::recursive);
    }
    std::atexit([] { fs::remove_all(scratch_dir()); });
    return d;
  }();
  return dir;
}

inline void write_input(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "\nFUZZ FINDING: an exception other than text::InputError: %s\n", what);
  std::abort();
}

/// Runs `parse`; returns normally when it succeeds or throws text::InputError, aborts otherwise.
template <class F>
void expect_parse_or_input_error(F&& parse) {
  try {
    parse();
  } catch (const text::InputError&) {
    // the contract: bad input is reported as an input error (exit 2)
  } catch (const std::exception& e) {
    finding(e.what());
  } catch (...) {
    finding("(not a std::exception)");
  }
}

/// What must never fail: the program's own output read back (a round trip).
template <class F>
void expect_no_throw(const char* what, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nFUZZ FINDING: %s threw: %s\n", what, e.what());
    std::abort();
  }
}

}  // namespace rotorftc::fuzz
