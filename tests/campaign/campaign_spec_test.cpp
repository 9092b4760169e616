// Campaign files: counts, run order, base overrides, and every kind of bad input (one clear
// error naming the file, the line and the key).
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cli_helpers.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/campaign_dir.hpp"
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
