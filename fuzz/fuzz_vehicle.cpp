// libFuzzer target: a vehicle file (vehicles/*.yaml). Contract: load_vehicle_file parses or
// throws text::InputError; a vehicle that loads is written by value (vehicle_yaml, as run
// directories keep it) and loads again to the same text.
#include "fuzz_support.hpp"
#include "rotorftc/io/vehicle_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  const fuzz::fs::path file = fuzz::scratch_dir() / "vehicles" / "input.yaml";
  fuzz::write_input(file, data, size);
  fuzz::expect_parse_or_input_error([&] {
    const model::VehicleParams p = io::load_vehicle_file(file.string());
    const std::string yaml = io::vehicle_yaml(p, "fuzz");
    const fuzz::fs::path again = fuzz::scratch_dir() / "vehicle_again.yaml";
    fuzz::write_input(again, reinterpret_cast<const std::uint8_t*>(yaml.data()), yaml.size());
    fuzz::expect_no_throw("loading the written vehicle", [&] {
      if (io::vehicle_yaml(io::load_vehicle_file(again.string()), "fuzz") != yaml)
        throw std::runtime_error("the written vehicle does not read back to the same vehicle");
    });
  });
  return 0;
}
