// Campaign files: counts, run order, base overrides, and every kind of bad input (one clear
// error naming the file, the line and the key).
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include "cli_helpers.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
#include "rotorftc/scenario/scenario.hpp"
#include "rotorftc/text/error.hpp"
#include "test_campaigns.hpp"

namespace rotorftc::testing {
namespace {

using campaign::CampaignSpec;

CampaignSpec load(const TempDir& d, const std::string& text, const std::string& name = "c.yaml") {
  write_text(d.path() / name, text);
  return campaign::load_campaign(d / name);
}

TEST(CampaignSpec, RunsAreGridSizeTimesSeedsWithEveryCombinationSeedsTimes) {
  TempDir d("spec_grid");
  const CampaignSpec c = load(d, grid_campaign());
  constexpr int kLosses = 3, kWinds = 2, kSeeds = 2;
  EXPECT_EQ(c.grid_size(), kLosses * kWinds);
  EXPECT_EQ(c.runs(), kLosses * kWinds * kSeeds);
  std::map<std::pair<std::string, std::string>, int> count;
  for (std::int64_t i = 0; i < c.runs(); ++i) {
    const auto r = campaign::run_spec(c, i);
    ASSERT_EQ(r.values.size(), 2u);
    ++count[{r.values[0], r.values[1]}];
    EXPECT_EQ(r.replicate, i % kSeeds);
  }
  EXPECT_EQ(count.size(), static_cast<std::size_t>(kLosses * kWinds));
  for (const auto& [combo, n] : count) EXPECT_EQ(n, kSeeds) << combo.first << " " << combo.second;
  // The last axis varies fastest: runs 0,1 and 2,3 differ only in the wind.
  EXPECT_EQ(campaign::run_spec(c, 0).values[0], campaign::run_spec(c, 2).values[0]);
  EXPECT_NE(campaign::run_spec(c, 0).values[1], campaign::run_spec(c, 2).values[1]);
}

// Every shipped campaign file loads, and the scenarios of its first and last runs validate (a
// renamed key or a moved base scenario breaks a campaign that no other test flies).
TEST(ShippedCampaigns, EveryCampaignFileLoadsAndItsRunsValidate) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(ROTORFTC_SOURCE_DIR) + "/campaigns")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(e.path().string());
    const CampaignSpec c = campaign::load_campaign(e.path().string());
    ASSERT_GT(c.runs(), 0);
    for (const std::int64_t i : {std::int64_t{0}, c.runs() - 1}) {
      const scenario::Scenario sc = campaign::make_scenario(c, campaign::run_spec(c, i));
      EXPECT_NO_THROW(sc.validate(e.path().string()));
    }
  }
  EXPECT_GE(n, 10);
}

// campaigns/rotor_loss_robust.yaml draws what its header and docs/ftc.md 6b say: for every run,
// four per-rotor items with b and d within +-10 % and the motor bandwidth within +-50 % (as
// model / true ratios), the centre of mass within +-7 mm in x and y and +-5 mm in z (up to
// 11 mm, a little more than the 1 cm), 0 to 2 steps of unknown gyro delay, and
// every flight its own vehicle (no two runs share their mass scale).
TEST(ShippedCampaigns, TheRandomisedVehicleCampaignDrawsWhatItSays) {
  const CampaignSpec c = campaign::load_campaign(std::string(ROTORFTC_SOURCE_DIR) +
                                                 "/campaigns/rotor_loss_robust.yaml");
  EXPECT_EQ(c.runs(), 240);
  std::set<double> masses;
  for (std::int64_t i = 0; i < c.runs(); ++i) {
    const scenario::Scenario s = campaign::make_scenario(c, campaign::run_spec(c, i));
    const auto& e = s.model_error;
    EXPECT_EQ(s.controller_type, "ftc_indi");
    EXPECT_TRUE(s.ftc.latency.from_scenario);
    ASSERT_EQ(e.rotors.size(), 4u);
    for (const auto& r : e.rotors) {
      EXPECT_GE(r.thrust_coeff_scale, 1.0 / 1.1 - 1e-3);
      EXPECT_LE(r.thrust_coeff_scale, 1.0 / 0.9 + 1e-3);
      EXPECT_GE(r.torque_coeff_scale, 1.0 / 1.1 - 1e-3);
      EXPECT_LE(r.torque_coeff_scale, 1.0 / 0.9 + 1e-3);
      EXPECT_GE(r.motor_bandwidth_scale, 1.0 / 1.5 - 1e-3);
      EXPECT_LE(r.motor_bandwidth_scale, 1.0 / 0.5 + 1e-3);
    }
    EXPECT_LE(std::abs(e.com_offset_x_m), 0.007);
    EXPECT_LE(std::abs(e.com_offset_y_m), 0.007);
    EXPECT_LE(std::abs(e.com_offset_z_m), 0.005);
    EXPECT_GE(e.mass_scale, 1.0 / 1.1 - 1e-3);
    EXPECT_LE(e.mass_scale, 1.0 / 0.9 + 1e-3);
    EXPECT_GE(e.inertia_scale, 1.0 / 1.3 - 1e-3);
    EXPECT_LE(e.inertia_scale, 1.0 / 0.7 + 1e-3);
    EXPECT_GE(e.gyro_delay_steps, 0);
    EXPECT_LE(e.gyro_delay_steps, 2);
    masses.insert(e.mass_scale);
  }
  EXPECT_EQ(masses.size(), 240u);
}

TEST(CampaignSpec, BaseOverridesAndRunValuesReachTheScenario) {
  TempDir d("spec_apply");
  const CampaignSpec c = load(d, grid_campaign());
  EXPECT_DOUBLE_EQ(c.base.duration_s, std::stod(kFlightS));
  const auto r = campaign::run_spec(c, 7);  // point 3 = (loss 0.5, turbulent), replicate 1
  const auto s = campaign::make_scenario(c, r);
  EXPECT_DOUBLE_EQ(s.faults.at(0).loss, 0.5);
  EXPECT_TRUE(s.wind.dryden.enabled);
  EXPECT_EQ(s.seed, r.seed);
  EXPECT_DOUBLE_EQ(s.faults.at(0).t_start_s, std::stod(kOnsetS));
}

TEST(CampaignSpec, RangeShorthandGivesRoundDecimalsInclusiveOfBothEnds) {
  TempDir d("spec_range");
  const CampaignSpec c =
      load(d, campaign_head() + "grid:\n  faults.0.loss: {from: 0.0, to: 0.70, step: 0.01}\n");
  ASSERT_EQ(c.grid.at(0).values.size(), 71u);  // 0.00, 0.01, ..., 0.70
  EXPECT_EQ(c.grid[0].values[3], "0.03");
  EXPECT_EQ(c.grid[0].values[70], "0.7");
}

TEST(CampaignSpec, NestedSetMapsFlattenToDottedKeys) {
  TempDir d("spec_nested");
  const CampaignSpec c =
      load(d, "base: " + base_scenario() +
                  "\nset:\n  wind:\n    dryden:\n      enabled: true\n  duration_s: 2\n");
  EXPECT_TRUE(c.base.wind.dryden.enabled);
  EXPECT_EQ(c.runs(), 1);
  EXPECT_EQ(c.name, "c");  // the file's stem by default
}

// Expects load_campaign to throw an InputError naming the file, the line and every fragment.
void expect_bad(const std::string& text, int line, std::initializer_list<std::string> fragments) {
  TempDir d("spec_bad");
  write_text(d.path() / "bad.yaml", text);
  try {
    campaign::load_campaign(d / "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const text::InputError& e) {
    const std::string msg = e.what();
    const std::string where =
        d / "bad.yaml" + (line > 0 ? ":" + std::to_string(line) : std::string());
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "missing '" << f << "' in " << msg;
  }
}

// Line of the first key after the head (campaign_head() is 6 lines).
constexpr int kHeadLines = 6;

TEST(CampaignSpec, UnknownKeyIsAnErrorWithASuggestion) {
  expect_bad(campaign_head() + "grid:\n  faults.0.los: [0.1]\n", kHeadLines + 2,
             {"faults.0.los", "did you mean"});
  expect_bad(campaign_head() +
                 "sample:\n  samples: 3\n  keys:\n    wind.dryden.enable: {choice: [true]}\n",
             kHeadLines + 4, {"wind.dryden.enable"});
  expect_bad("base: " + base_scenario() + "\nset:\n  duration: 3\n", 3, {"duration"});
}

TEST(CampaignSpec, EmptyListsAndRangesAreErrors) {
  expect_bad(campaign_head() + "grid:\n  faults.0.loss: []\n", kHeadLines + 2,
             {"faults.0.loss", "empty"});
  expect_bad(campaign_head() + "grid:\n  faults.0.loss: {from: 0.5, to: 0.1, step: 0.1}\n",
             kHeadLines + 2, {"faults.0.loss", "empty"});
  expect_bad(campaign_head() +
                 "sample:\n  samples: 3\n  keys:\n    faults.0.loss: {uniform: [0.4, 0.4]}\n",
             kHeadLines + 4, {"faults.0.loss", "empty"});
  expect_bad(
      campaign_head() + "sample:\n  samples: 3\n  keys:\n    wind.dryden.enabled: {choice: []}\n",
      kHeadLines + 4, {"wind.dryden.enabled", "empty"});
}

TEST(CampaignSpec, SampleCountOfZeroOrAboveTheLimitIsAnError) {
  const std::string keys = "  keys:\n    faults.0.loss: {uniform: [0, 1]}\n";
  expect_bad(campaign_head() + "sample:\n  samples: 0\n" + keys, kHeadLines + 2, {"samples"});
  expect_bad(campaign_head() + "sample:\n  samples: 20000000\n" + keys, kHeadLines + 2,
             {"samples"});
  expect_bad(campaign_head() + "seeds: 0\n", kHeadLines + 1, {"seeds"});
  // Each count within the limit, their product above it.
  expect_bad(campaign_head() + "seeds: 1000\nsample:\n  samples: 100000\n" + keys, kHeadLines + 1,
             {"runs", "limit"});
}

TEST(CampaignSpec, ValuesOutsideTheKeysRangeAreErrors) {
  expect_bad(campaign_head() + "grid:\n  faults.0.loss: [0.2, 1.5]\n", kHeadLines + 2,
             {"faults.0.loss", "1.5", "[0, 1]"});
  expect_bad(
      campaign_head() + "sample:\n  samples: 3\n  keys:\n    faults.0.loss: {uniform: [0.5, 2]}\n",
      kHeadLines + 4, {"faults.0.loss", "[0, 1]"});
  expect_bad(campaign_head() + "grid:\n  faults.0.rotor: [1, 5]\n", kHeadLines + 2,
             {"faults.0.rotor"});
  expect_bad(campaign_head() + "grid:\n  faults.3.loss: [0.1]\n", kHeadLines + 2,
             {"faults.3.loss", "does not exist"});
}

TEST(CampaignSpec, DistributionsMustFitTheKeyType) {
  const std::string head = campaign_head() + "sample:\n  samples: 3\n  keys:\n";
  expect_bad(head + "    wind.dryden.enabled: {uniform: [0, 1]}\n", kHeadLines + 4,
             {"wind.dryden.enabled", "uniform"});
  expect_bad(head + "    faults.0.loss: {gaussian: {mean: 0.1, sd: 0.1}}\n", kHeadLines + 4,
             {"faults.0.loss", "gaussian"});
  expect_bad(head + "    faults.0.loss: {normal: {mean: 0.1, sd: 0}}\n", kHeadLines + 4,
             {"faults.0.loss", "sd"});
  expect_bad(head + "    faults.0.rotor: {integer: [1.5, 3]}\n", kHeadLines + 4,
             {"faults.0.rotor", "whole"});
}

TEST(CampaignSpec, StructuralMistakesAreErrors) {
  expect_bad(campaign_head() + "grids:\n  faults.0.loss: [0.1]\n", kHeadLines + 1, {"grids"});
  expect_bad("name: x\nseeds: 2\n", 0, {"base"});
  expect_bad("base: no_such_file.yaml\n", 1, {"no_such_file.yaml"});
  expect_bad(campaign_head() +
                 "grid:\n  faults.0.loss: [0.1]\nsample:\n  samples: 2\n  keys:\n    "
                 "faults.0.loss: {uniform: [0, 1]}\n",
             kHeadLines + 6, {"faults.0.loss", "twice"});
  expect_bad(campaign_head() + "grid:\n  seed: [1, 2]\n", kHeadLines + 2, {"seed"});
  expect_bad(campaign_head() + "grid:\n  faults: [[]]\n", kHeadLines + 2, {"faults", "list"});
}

TEST(CampaignSpec, CrossFieldErrorsOfAGridPointAreFoundBeforeAnyRun) {
  // 1 / (rate dt) must be whole: 300 Hz with 1 ms is not.
  expect_bad(campaign_head() + "grid:\n  controller.rate_hz: [500, 300]\n", kHeadLines + 2,
             {"controller.rate_hz"});
}

TEST(Shard, ParsesKOverNAndRejectsTheRest) {
  const auto s = campaign::parse_shard("1/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.size(10), 3);  // runs 1, 5, 9
  EXPECT_TRUE(s.contains(5));
  EXPECT_FALSE(s.contains(4));
  for (const char* bad : {"3/2", "2/2", "0/0", "a/b", "1", "/2", "1/", "-1/2", "1/2/3", " 1/2"})
    EXPECT_THROW(campaign::parse_shard(bad), text::InputError) << bad;
}

}  // namespace
}  // namespace rotorftc::testing
