#pragma once
// The scenario targets' shared contract for a scenario that parsed: its scenario.yaml
// (to_yaml) loads again, to the same text.
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "rotorftc/scenario/scenario.hpp"

namespace rotorftc::fuzz {

inline void expect_yaml_round_trip(const scenario::Scenario& s) {
  const std::string yaml = scenario::to_yaml(s);
  const fs::path again = scratch_dir() / "resolved.yaml";
  write_input(again, reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
  expect_no_throw("loading the written scenario.yaml", [&] {
    if (scenario::to_yaml(scenario::load_scenario(again.string())) != yaml)
      throw std::runtime_error("scenario.yaml does not read back to the same scenario");
  });
}

}  // namespace rotorftc::fuzz
