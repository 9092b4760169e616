// Scenario files, --set overrides, the key registry and its documentation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "rotorftc/text/error.hpp"
#include "rotorftc/io/schema_yaml.hpp"
#include "rotorftc/io/vehicle_file.hpp"
#include "rotorftc/scenario/keys.hpp"
#include "rotorftc/scenario/reference.hpp"
#include "rotorftc/scenario/runner.hpp"

namespace rotorftc::scenario {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = ROTORFTC_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(fs::temp_directory_path() /
              ("rotorftc_scn_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream(path_) << text;
  }
  ~TempFile() { fs::remove(path_); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

// Expects an InputError whose message contains every fragment.
template <class F>
void expect_input_error(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    FAIL() << "no error";
  } catch (const text::InputError& e) {
    for (const auto& s : fragments)
      EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

TEST(ScenarioDocs, KeyTableMatchesTheParser) {
  const std::string doc = read(kRoot + "/docs/scenarios.md");
  const auto b = doc.find("<!-- keys:begin -->\n");
  const auto e = doc.find("<!-- keys:end -->");
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::string table = doc.substr(b + 20, e - b - 20);
  EXPECT_EQ(table, key_reference_markdown())
      << "docs/scenarios.md is out of date: regenerate the table with `rotorftc keys`";
}

TEST(ScenarioKeys, EveryKeySetsAndReadsBackItsDefault) {
  // Applying each key's own default text must leave the scenario as it was.
  for (const auto& k : scenario_keys().fields) {
    if (k.optional) continue;  // unset by default: nothing to write back
    Scenario s;
    if (k.in_list()) {
      const auto& l = scenario_keys().lists[k.list];
      if (l.size(s) == 0) l.resize(s, 1);
    }
    const int index = k.in_list() ? 0 : -1;
    const YAML::Node before = io::get_field(k, s, index);
    io::set_field(k, s, index, YAML::Load(default_text(k)), k.path, io::Origin{"test", 0});
    YAML::Emitter a, c;
    a << YAML::Flow << before;
    c << YAML::Flow << io::get_field(k, s, index);
    EXPECT_STREQ(a.c_str(), c.c_str()) << k.path;
  }
}

TEST(ScenarioKeys, EveryRangeEndIsAcceptedWhereClosedAndRejectedWhereOpen) {
  // One declaration per key: the parser and the per-field validation agree on every bound (they
  // drifted apart before the schema; this is the class of defect it removes).
  int checked = 0;
  for (const auto& k : scenario_keys().fields) {
    if (k.kind != param::Kind::kNumber || k.in_list()) continue;
    for (const bool upper : {false, true}) {
      const double bound = upper ? k.range.hi : k.range.lo;
      const bool open = upper ? k.range.hi_open : k.range.lo_open;
      if (!std::isfinite(bound)) continue;
      Scenario s;
      const std::string text = param::format_number(bound);
      bool parsed = true;
      try {
        apply_override(s, k.path + "=" + text, "--set");
      } catch (const text::InputError&) {
        parsed = false;
      }
      EXPECT_EQ(parsed, !open) << k.path << " = " << text;
      if (parsed) {
        EXPECT_NO_THROW(param::check_fields(s)) << k.path << " = " << text;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(ScenarioKeys, VehicleOverridesAreKeysThatCampaignsCanSweepAndScenarioYamlRecords) {
  int index = -1;
  ASSERT_NE(find_key("vehicle_overrides.mass_kg", &index), nullptr);
  ASSERT_NE(find_key("vehicle_overrides.rotors.2.spin", &index), nullptr);
  EXPECT_EQ(index, 2);
  const Scenario s =
      load_scenario(kRoot + "/scenarios/paper/fault50.yaml", {"vehicle_overrides.mass_kg=1.55"});
  EXPECT_DOUBLE_EQ(s.vehicle.mass_kg, 1.55);
  TempFile f("overrides.yaml", to_yaml(s));
  EXPECT_DOUBLE_EQ(load_scenario(f.str()).vehicle.mass_kg, 1.55);
  // A vehicle file named after an override keeps the override.
  const Scenario t = default_scenario(
      {"vehicle_overrides.mass_kg=1.2", "vehicle=" + kRoot + "/vehicles/s500_x.yaml"});
  EXPECT_DOUBLE_EQ(t.vehicle.mass_kg, 1.2);
  EXPECT_TRUE(t.vehicle.rotor_reaction_torque);
  // Validated like the file, named with the real key and where it came from.
  expect_input_error(
      [] { default_scenario({"vehicle_overrides.mass_kg=-1"}); },
      {"--set vehicle_overrides.mass_kg=-1", "vehicle_overrides.mass_kg = '-1'", "(0, 10000) kg"});
  expect_input_error([] { default_scenario({"vehicle_overrides.rotors.1.speed_max_rpm=-5"}); },
                     {"vehicle_overrides.rotors.1.speed_max_rpm"});
}

TEST(ScenarioKeys, ErrorsNameTheRealKeyWhereTheValueCameFromAndTheRange) {
  expect_input_error([] { default_scenario({"controller.indi.filter.natural_freq_radps=2000"}); },
                     {"--set controller.indi.filter.natural_freq_radps=2000",
                      "controller.indi.filter.natural_freq_radps = 2000", "pi / dt"});
  TempFile f("late.yaml", "name: x\nsensors:\n  gyro:\n    bias_radps: [0, 0, 20]\n");
  expect_input_error([&] { load_scenario(f.str()); },
                     {f.str() + ":4", "sensors.gyro.bias_radps[2] = '20'", "(-10, 10) rad/s"});
  TempFile g("rate.yaml", "name: x\ncontroller:\n  rate_hz: 300\n");
  expect_input_error([&] { load_scenario(g.str()); }, {g.str() + ":3", "controller.rate_hz = 300"});
  expect_input_error([] { default_scenario({"controller.type=lqr"}); },
                     {"controller.type = 'lqr'", "one of indi_mrac, indi"});
}

TEST(Scenario, BuiltInVehicleEqualsTheVehicleFile) {
  const model::VehicleParams file = io::load_vehicle_file(kRoot + "/vehicles/s500.yaml");
  const model::VehicleParams def;
  EXPECT_NEAR(file.mass_kg, def.mass_kg, 1e-12);
  ASSERT_EQ(file.n_rotors(), def.n_rotors());
  for (int i = 0; i < def.n_rotors(); ++i) {
    EXPECT_LT((file.rotors[i].position_m - def.rotors[i].position_m).norm(), 1e-12);
    EXPECT_EQ(file.rotors[i].spin, def.rotors[i].spin);
  }
  EXPECT_EQ(file.rotor_reaction_torque, def.rotor_reaction_torque);
  EXPECT_NEAR(file.thrust_coeff_N_per_rpm2 / def.thrust_coeff_N_per_rpm2, 1.0, 1e-6);
  EXPECT_NEAR(file.torque_coeff_Nm_per_rpm2 / def.torque_coeff_Nm_per_rpm2, 1.0, 1e-6);
  EXPECT_LT((file.inertia_kgm2 - def.inertia_kgm2).norm(), 1e-12);
  EXPECT_NEAR(file.rotor_inertia_kgm2, def.rotor_inertia_kgm2, 1e-12);
  EXPECT_NEAR(file.motor_bandwidth_radps, def.motor_bandwidth_radps, 1e-12);
  EXPECT_NEAR(file.rotor_speed_max_rpm, def.rotor_speed_max_rpm, 1e-12);
  EXPECT_LT((file.drag_translational_Nspm - def.drag_translational_Nspm).norm(), 1e-12);
  EXPECT_LT((file.drag_rotational_Nms2 - def.drag_rotational_Nms2).norm(), 1e-12);
}

TEST(Scenario, PaperScenariosLoadWithTheirFaultOnRotor1) {
  for (const char* f : {"healthy", "fault20", "fault40", "fault50", "fault60"}) {
    const Scenario s = load_scenario(kRoot + "/scenarios/paper/" + f + ".yaml");
    EXPECT_EQ(s.name, f);
    EXPECT_EQ(s.trajectory.type, TrajectoryType::kHelix);
    EXPECT_DOUBLE_EQ(s.trajectory.helix.radius_m, 2.0);  // inherited from healthy.yaml
    if (std::string(f) == "healthy") {
      EXPECT_TRUE(s.faults.empty());
    } else {
      ASSERT_EQ(s.faults.size(), 1u);
      EXPECT_EQ(s.faults[0].rotor, 0);
      EXPECT_NEAR(s.faults[0].loss, std::stod(std::string(f).substr(5)) / 100.0, 1e-12);
    }
  }
}

TEST(Scenario, AblationScenariosAreThePaperScenariosFlownByTheIndiController) {
  for (const char* f : {"healthy", "fault20", "fault40", "fault50", "fault60"}) {
    const Scenario paper = load_scenario(kRoot + "/scenarios/paper/" + f + ".yaml");
    EXPECT_EQ(paper.controller_type, "indi_mrac") << f;
    Scenario ablation = load_scenario(kRoot + "/scenarios/ablation/" + f + "_indi_only.yaml");
    EXPECT_EQ(ablation.controller_type, "indi") << f;
    ablation.controller_type = "indi_mrac";
    ablation.name = paper.name;
    EXPECT_EQ(to_yaml(ablation), to_yaml(paper)) << f;
  }
}

TEST(VehicleFile, TheOldArmLengthFormIsRejectedWithTheRotorsBlockToPaste) {
  TempFile v("old.yaml", "name: old\nmass_kg: 1.6\narm_length_m:\n  value: 0.3\n  unit: m\n");
  expect_input_error(
      [&] { io::load_vehicle_file(v.str()); },
      {v.str() + ":3", "arm_length_m", "rotors:", "{position_m: [0.0, 0.3, 0.0], spin: ccw}"});
}

TEST(VehicleFile, UnitsAreCheckedAgainstTheDeclaration) {
  TempFile v("unit.yaml", "mass_kg:\n  value: 1.6\n  unit: g\n");
  expect_input_error([&] { io::load_vehicle_file(v.str()); },
                     {v.str() + ":3", "mass_kg.unit", "'kg'"});
  TempFile w("spin.yaml", "rotors:\n  value:\n    - {position_m: [0, 0.2, 0], spin: left}\n");
  expect_input_error([&] { io::load_vehicle_file(w.str()); },
                     {w.str() + ":3", "rotors.0.spin = 'left'", "one of ccw, cw"});
}

// The class of the fuzz finding (fuzz_vehicle, 2026-12-21): a name holding carriage returns
// loaded, but YAML folds line breaks, so the vehicle written into a run directory did not read
// back as the vehicle flown. Text with control characters is refused where it is read, and
// every printable name, however YAML-like, survives a write and a read.
TEST(VehicleFile, NamesWithControlCharactersAreRefusedAndPrintableNamesRoundTrip) {
  TempFile cr("cr.yaml", "mass_kg: 1.6\nname: \"s5\\r00\"\n");
  expect_input_error([&] { io::load_vehicle_file(cr.str()); },
                     {cr.str() + ":2", "name = \"s5\\x0d00\"", "no control characters"});
  TempFile plain("plain.yaml", "name: s5\r\r\r00\r\r\nmass_kg: 1.6\n");
  expect_input_error([&] { io::load_vehicle_file(plain.str()); }, {plain.str(), "name = "});
  TempFile tab("tab.yaml", "name: \"a\\tb\"\n");
  expect_input_error([&] { io::load_vehicle_file(tab.str()); }, {"name = \"a\\x09b\""});

  const model::VehicleParams s500 = io::load_vehicle_file(kRoot + "/vehicles/s500.yaml");
  for (const std::string name : {"null", "~", "true", "0x10", "1e3", " lead and trail ", "# hash",
                                 "a: b", "- dash", "'single' \"double\"", "{x}", "[1, 2]",
                                 "\xc3\xbcml\xc3\xa4ut", "&anchor *alias", "|", ">", "%TAG", ""}) {
    model::VehicleParams p = s500;
    p.name = name;
    TempFile w("named.yaml", io::vehicle_yaml(p, "test"));
    EXPECT_EQ(io::load_vehicle_file(w.str()).name, name) << io::vehicle_yaml(p, "test");
  }
}

TEST(Scenario, UnknownKeyNamesFileLineAndANearMiss) {
  TempFile f("typo.yaml", "name: x\ncontroller:\n  mrac:\n    gama_theta: 3\n");
  expect_input_error([&] { load_scenario(f.str()); },
                     {f.str() + ":4", "unknown key 'controller.mrac.gama_theta'",
                      "did you mean 'controller.mrac.gamma_theta'"});
  TempFile g("top.yaml", "colour: red\n");
  expect_input_error([&] { load_scenario(g.str()); }, {g.str() + ":1", "unknown key 'colour'"});
}

TEST(Scenario, WrongTypesAndRangesNameKeyValueAndRange) {
  TempFile a("type.yaml", "duration_s: long\n");
  expect_input_error([&] { load_scenario(a.str()); },
                     {a.str() + ":1", "duration_s = 'long'", "(0, 1000000]"});
  TempFile b("range.yaml", "faults:\n  - rotor: 5\n");
  expect_input_error([&] { load_scenario(b.str()); },
                     {b.str() + ":2", "faults.0.rotor = 5", "from 1 to 4", "'s500' has 4 rotors"});
  TempFile h("hexa.yaml", "vehicle: " + kRoot + "/vehicles/hexa_x.yaml\nfaults:\n  - rotor: 6\n");
  EXPECT_EQ(load_scenario(h.str()).faults[0].rotor, 5);  // rotor 6 exists on a hexarotor
  TempFile c("loss.yaml", "faults:\n  - {rotor: 1, loss: 1.5}\n");
  expect_input_error([&] { load_scenario(c.str()); }, {"faults.0.loss = '1.5'", "[0, 1]"});
  TempFile d("enum.yaml", "trajectory:\n  type: circle\n");
  expect_input_error([&] { load_scenario(d.str()); },
                     {d.str() + ":2", "'circle'", "helix, hover, waypoints"});
  TempFile e("vec.yaml", "wind:\n  mean_mps: [1, 2]\n");
  expect_input_error([&] { load_scenario(e.str()); },
                     {e.str() + ":2", "wind.mean_mps", "3 numbers"});
  TempFile g("bool.yaml", "controller:\n  mrac:\n    enabled: maybe\n");
  expect_input_error([&] { load_scenario(g.str()); }, {g.str() + ":3", "true or false"});
}

TEST(Scenario, CrossFieldChecksRunAfterEverythingIsApplied) {
  expect_input_error([] { default_scenario({"controller.rate_hz=300"}); },
                     {"controller.rate_hz", "whole number of physics steps"});
  expect_input_error([] { default_scenario({"trajectory.type=waypoints"}); },
                     {"trajectory.waypoints.points", "at least one waypoint"});
}

TEST(Scenario, SetOverridesAnyKeyWithTheSameChecks) {
  const Scenario s = default_scenario({"duration_s=400", "log.rate_hz=0", "faults.0.loss=0.3",
                                       "faults.0.rotor=2", "wind.mean_mps=[2, 0, 0]"});
  EXPECT_DOUBLE_EQ(s.duration_s, 400.0);
  EXPECT_DOUBLE_EQ(s.log_rate_hz, 0.0);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].rotor, 1);
  EXPECT_DOUBLE_EQ(s.faults[0].loss, 0.3);
  EXPECT_DOUBLE_EQ(s.wind.mean_W_mps.x(), 2.0);
  expect_input_error([] { default_scenario({"faults.3.loss=0.3"}); },
                     {"faults.3.loss", "does not exist"});
  expect_input_error([] { default_scenario({"nosuch=1"}); }, {"unknown key 'nosuch'"});
  expect_input_error([] { default_scenario({"duration_s=-1"}); },
                     {"--set duration_s=-1", "duration_s = '-1'"});
  expect_input_error([] { default_scenario({"duration_s"}); }, {"key.path=value"});
}

TEST(Scenario, ResolvedYamlRepeatsTheScenarioExactly) {
  const Scenario s = load_scenario(kRoot + "/scenarios/paper/fault40.yaml",
                                   {"seed=77", "wind.dryden.enabled=true"});
  const std::string text = to_yaml(s);
  TempFile f("resolved.yaml", text);
  const Scenario again = load_scenario(f.str());
  EXPECT_EQ(to_yaml(again), text);
  EXPECT_EQ(again.seed, 77u);
  EXPECT_TRUE(again.wind.dryden.enabled);
}

Scenario short_noisy_flight(std::uint64_t seed) {
  return default_scenario({"duration_s=3", "log.rate_hz=0", "wind.dryden.enabled=true",
                           "seed=" + std::to_string(seed), "faults.0.loss=0.3",
                           "faults.0.t_start_s=1"});
}

TEST(Scenario, SameSeedSameNumbersAndAnotherSeedOthers) {
  const Metrics a = run_scenario(short_noisy_flight(3)).metrics;
  const Metrics b = run_scenario(short_noisy_flight(3)).metrics;
  const Metrics c = run_scenario(short_noisy_flight(4)).metrics;
  EXPECT_EQ(a.position_rmse_m, b.position_rmse_m);
  EXPECT_EQ(a.rotor_speed_max_rpm, b.rotor_speed_max_rpm);
  EXPECT_NE(a.position_rmse_m, c.position_rmse_m);
}

TEST(Scenario, RunsInParallelThreadsGiveTheSerialNumbers) {
  const Metrics serial = run_scenario(short_noisy_flight(9)).metrics;
  Metrics t1, t2;
  std::thread a([&] { t1 = run_scenario(short_noisy_flight(9)).metrics; });
  std::thread b([&] { t2 = run_scenario(short_noisy_flight(9)).metrics; });
  a.join();
  b.join();
  EXPECT_EQ(t1.position_rmse_m, serial.position_rmse_m);
  EXPECT_EQ(t2.position_rmse_m, serial.position_rmse_m);
}

TEST(Scenario, HeavierPlantThanTheModelIsStatedAsModelErrorOnAHeavierVehicle) {
  // What uncertainty.mass_scale = 1.2 was: a plant 1.2 times the controller's model. Now the
  // vehicle is 1.2 times heavier and the controller's model 1 / 1.2 of it: hover needs 1.2
  // times the thrust, so the rotors spin sqrt(1.2) faster.
  const Metrics nominal =
      run_scenario(default_scenario({"duration_s=5", "log.rate_hz=0", "trajectory.type=hover"}))
          .metrics;
  const double m = default_scenario().vehicle.mass_kg;
  const Metrics heavy =
      run_scenario(default_scenario({"duration_s=5", "log.rate_hz=0", "trajectory.type=hover",
                                     "vehicle_overrides.mass_kg=" + std::to_string(1.2 * m),
                                     "model_error.mass_scale=" + std::to_string(1.0 / 1.2)}))
          .metrics;
  EXPECT_NEAR(heavy.rotor_speed_mean_rpm[0] / nominal.rotor_speed_mean_rpm[0], std::sqrt(1.2),
              0.01);
}

TEST(Scenario, UncertaintyKeysAreRefusedWithTheirModelErrorEquivalent) {
  try {
    default_scenario({"uncertainty.mass_scale=1.25"});
    FAIL() << "uncertainty.mass_scale was accepted";
  } catch (const text::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("uncertainty.mass_scale = 1.25"), std::string::npos) << what;
    EXPECT_NE(what.find("model_error.mass_scale = 0.8"), std::string::npos) << what;
  }
  const auto dir = std::filesystem::temp_directory_path() / "rotorftc_uncertainty_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "s.yaml").string();
  {
    std::ofstream f(file);
    f << "name: x\nuncertainty:\n  inertia_scale: 2\n";
  }
  try {
    load_scenario(file);
    FAIL() << "an uncertainty block was accepted";
  } catch (const text::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file + ":3: uncertainty.inertia_scale = 2"), std::string::npos) << what;
    EXPECT_NE(what.find("model_error.inertia_scale = 0.5"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rotorftc::scenario
