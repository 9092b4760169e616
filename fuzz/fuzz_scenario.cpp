// libFuzzer target: a scenario file (scenarios/*.yaml). The input is written as
// scenarios/paper/input.yaml in a copy of the repository's scenarios and vehicles, so `base:`
// and `vehicle:` resolve as for the shipped files. Contract: load_scenario parses or throws
// text::InputError; a scenario that loads writes a scenario.yaml (to_yaml) that loads again to the
// same text.
#include "fuzz_support.hpp"
#include "scenario_round_trip.hpp"
#include "rotorftc/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  const fuzz::fs::path file = fuzz::scratch_dir() / "scenarios" / "paper" / "input.yaml";
  fuzz::write_input(file, data, size);
  fuzz::expect_parse_or_input_error([&] {
    fuzz::expect_yaml_round_trip(scenario::load_scenario(file.string()));
  });
  return 0;
}
