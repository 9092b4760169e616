// libFuzzer target: a replay command table (t_s,omega1_cmd_rpm,...). The first byte picks the
// rotor count (1 to 8), the rest is the file. Contract: load_command_table parses or throws
// text::InputError; a table that loads has times that start at 0 or later and increase, and one
// command per rotor in each row.
#include <cmath>

#include "fuzz_support.hpp"
#include "rotorftc/scenario/command_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  if (size == 0) return 0;
  const int n_rotors = 1 + data[0] % 8;
  const fuzz::fs::path file = fuzz::scratch_dir() / "commands.csv";
  fuzz::write_input(file, data + 1, size - 1);
  fuzz::expect_parse_or_input_error([&] {
    const scenario::CommandTable t = scenario::load_command_table(file.string(), n_rotors);
    if (t.t_s.empty() || t.t_s.size() != t.rotor_cmd_rpm.size())
      fuzz::finding("a loaded table with no rows or mismatched columns");
    for (std::size_t i = 0; i < t.t_s.size(); ++i) {
      if (!std::isfinite(t.t_s[i]) || (i > 0 && !(t.t_s[i] > t.t_s[i - 1])))
        fuzz::finding("a loaded table whose times are not finite and increasing");
      if (t.rotor_cmd_rpm[i].size() != n_rotors)
        fuzz::finding("a loaded row without one command per rotor");
    }
  });
  return 0;
}
