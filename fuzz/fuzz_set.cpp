// libFuzzer target: `--set key=value` strings. The input is split at newlines into up to 16
// assignments, applied to the built-in defaults as `rotorftc run --set ...` does
// (`=vehicles/` names the repository's vehicles). Contract:
// default_scenario parses or throws text::InputError; a scenario that loads writes a
// scenario.yaml that loads again to the same text.
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "scenario_round_trip.hpp"
#include "rotorftc/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::size_t start = 0;
  while (start <= text.size() && sets.size() < 16) {
    const std::size_t nl = text.find('\n', start);
    sets.emplace_back(text.substr(start, nl == std::string_view::npos ? nl : nl - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  // `vehicle=vehicles/x.yaml` names the scratch copy (relative paths resolve against the working
  // directory, which is not changed: libFuzzer reads corpus paths relative to it).
  static const std::string vehicles = (fuzz::scratch_dir() / "vehicles").string() + "/";
  for (auto& a : sets)
    if (const auto at = a.find("=vehicles/"); at != std::string::npos)
      a.replace(at + 1, 9, vehicles);
  fuzz::expect_parse_or_input_error([&] {
    fuzz::expect_yaml_round_trip(scenario::default_scenario(sets));
  });
  return 0;
}
