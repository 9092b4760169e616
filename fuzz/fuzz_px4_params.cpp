// libFuzzer target: a PX4 parameter file (QGroundControl's export) converted by
// `rotorftc vehicle from-px4` with the x500's vehicle keys. Contract: parsing and conversion
// either give a vehicle or throw text::InputError; a vehicle that converts is written with its
// provenance and reads back as the same vehicle.
#include "fuzz_support.hpp"
#include "rotorftc/io/px4_params.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/io/yaml_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rotorftc;
  const fuzz::fs::path file = fuzz::scratch_dir() / "input.params";
  fuzz::write_input(file, data, size);
  static const std::string keys_path =
      std::string(ROTORFTC_SOURCE_DIR) + "/examples/px4/x500_keys.yaml";
  static const YAML::Node keys = io::load_yaml_file(keys_path);
  fuzz::expect_parse_or_input_error([&] {
    const auto params = io::read_px4_params(file.string());
    const io::Px4Vehicle v = io::vehicle_from_px4(params, file.string(), keys, keys_path, "");
    const fuzz::fs::path again = fuzz::scratch_dir() / "px4_again.yaml";
    fuzz::write_input(again, reinterpret_cast<const std::uint8_t*>(v.yaml.data()), v.yaml.size());
    fuzz::expect_no_throw("loading the written vehicle", [&] {
      if (io::vehicle_yaml(io::load_vehicle_file(again.string()), "fuzz") !=
          io::vehicle_yaml(v.params, "fuzz"))
        throw std::runtime_error("the written vehicle does not read back to the same vehicle");
    });
  });
  return 0;
}
