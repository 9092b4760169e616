#pragma once
// Recorded rotor commands for open-loop replay: a CSV with the header
// t_s,omega1_cmd_rpm,...,omegaN_cmd_rpm for an N-rotor vehicle (columns in any order; other
// columns are ignored). Each row holds from its time until the next row (zero-order hold).
#include <string>
#include <vector>

#include "rotorftc/sim/simulation.hpp"

namespace rotorftc::scenario {

struct CommandTable {
  std::vector<double> t_s;                 // strictly increasing, >= 0
  std::vector<RotorVector> rotor_cmd_rpm;  // finite, >= 0, n_rotors entries each
};

/// Parses and validates a command file for a vehicle of `n_rotors` rotors; throws InputError
/// naming the file, line and column.
CommandTable load_command_table(const std::string& path, int n_rotors);

/// Zero-order hold over a CommandTable: before the first row, the first row applies.
class TableCommandSource final : public sim::CommandSource {
 public:
  explicit TableCommandSource(const CommandTable& table) : table_(table) {}
  RotorVector command(const sim::Observation& obs) override {
    const std::size_t n = table_.t_s.size();
    // Times only move forward in a run, so the cursor only advances (O(1) amortised).
    while (next_ < n && table_.t_s[next_] <= obs.t_s + 1e-12) ++next_;
    return table_.rotor_cmd_rpm[next_ == 0 ? 0 : next_ - 1];
  }

 private:
  const CommandTable& table_;
  std::size_t next_ = 0;
};

}  // namespace rotorftc::scenario
