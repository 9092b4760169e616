// Sampled values and seeds: within their ranges, shared by a point's replicates, and a function
// of the campaign seed and the run index alone (not of the order runs are made in).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "cli_helpers.hpp"
#include "rotorftc/campaign/campaign.hpp"
#include "rotorftc/campaign/sampler.hpp"
#include "rotorftc/math/random.hpp"
#include "test_campaigns.hpp"

namespace rotorftc::testing {
namespace {

constexpr int kSamples = 400;
constexpr int kSeeds = 2;

campaign::CampaignSpec sampled(const TempDir& d) {
  write_text(d.path() / "s.yaml",
             campaign_head() + "seeds: " + std::to_string(kSeeds) +
                 "\nsample:\n  samples: " + std::to_string(kSamples) +
                 "\n  keys:\n"
                 "    faults.0.loss: {uniform: [0.1, 0.6]}\n"
                 "    faults.0.rotor: {integer: [1, 4]}\n"
                 "    faults.0.t_start_s: {normal: {mean: 1.0, sd: 0.5, lo: 0.5, hi: 1.5}}\n"
                 "    wind.dryden.enabled: {choice: [false, true]}\n");
  return campaign::load_campaign(d / "s.yaml");
}

TEST(Sampler, ValuesStayInTheirRangesAndCoverThem) {
  TempDir d("sampler_range");
  const auto c = sampled(d);
  ASSERT_EQ(c.runs(), kSamples * kSeeds);
  std::set<std::string> rotors, winds;
  double lo = 1, hi = 0, t_lo = 10, t_hi = 0;
  int clipped = 0;
  for (std::int64_t i = 0; i < c.runs(); ++i) {
    const auto r = campaign::run_spec(c, i);
    const double loss = std::stod(r.values[0]);
    EXPECT_GE(loss, 0.1);
    EXPECT_LT(loss, 0.6);
    lo = std::min(lo, loss);
    hi = std::max(hi, loss);
    const double rotor = std::stod(r.values[1]);
    EXPECT_EQ(rotor, std::floor(rotor));
    rotors.insert(r.values[1]);
    const double t = std::stod(r.values[2]);
    EXPECT_GE(t, 0.5);
    EXPECT_LE(t, 1.5);
    t_lo = std::min(t_lo, t);
    t_hi = std::max(t_hi, t);
    clipped += t == 0.5 || t == 1.5;
    winds.insert(r.values[3]);
  }
  EXPECT_EQ(rotors, (std::set<std::string>{"1", "2", "3", "4"}));
  EXPECT_EQ(winds, (std::set<std::string>{"false", "true"}));
  // 400 uniform draws on [0.1, 0.6): the extremes lie within 5% of the ends (failure odds ~1e-8).
  EXPECT_LT(lo, 0.1 + 0.025);
  EXPECT_GT(hi, 0.6 - 0.025);
  // N(1, 0.5) clipped at +-1 sd: about 32% of the draws sit on a bound.
  EXPECT_GT(clipped, kSamples * kSeeds / 5);
  EXPECT_LT(clipped, kSamples * kSeeds / 2);
}

TEST(Sampler, ReplicatesShareValuesAndHaveTheirOwnSeeds) {
  TempDir d("sampler_replicates");
  const auto c = sampled(d);
  std::set<std::uint64_t> seeds;
  for (std::int64_t p = 0; p < kSamples; ++p) {
    const auto a = campaign::run_spec(c, p * kSeeds), b = campaign::run_spec(c, p * kSeeds + 1);
    EXPECT_EQ(a.values, b.values);
    EXPECT_EQ(a.point, b.point);
    seeds.insert(a.seed);
    seeds.insert(b.seed);
    EXPECT_LE(a.seed, campaign::max_scenario_seed());
  }
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(kSamples * kSeeds));
}

TEST(Sampler, RunsDoNotDependOnTheOrderTheyAreMadeIn) {
  TempDir d("sampler_order");
  const auto c = sampled(d);
  std::vector<campaign::RunSpec> forward;
  for (std::int64_t i = 0; i < c.runs(); ++i) forward.push_back(campaign::run_spec(c, i));
  std::vector<std::int64_t> order(static_cast<std::size_t>(c.runs()));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::int64_t>(i);
  std::mt19937 shuffle_rng(12345);
  std::shuffle(order.begin(), order.end(), shuffle_rng);
  for (const auto i : order) {
    const auto r = campaign::run_spec(c, i);
    EXPECT_EQ(r.values, forward[static_cast<std::size_t>(i)].values) << i;
    EXPECT_EQ(r.seed, forward[static_cast<std::size_t>(i)].seed) << i;
  }
}

TEST(Sampler, SeedFollowsTheDocumentedDerivation) {
  constexpr std::uint64_t kCampaignSeed = 42;
  const std::uint64_t master =
      math::derive_seed(kCampaignSeed, static_cast<std::uint64_t>(math::Stream::kCampaign));
  for (std::int64_t i : {0, 1, 7, 1000}) {
    EXPECT_EQ(campaign::run_seed(kCampaignSeed, i),
              math::derive_seed(master, static_cast<std::uint64_t>(i)) %
                  (campaign::max_scenario_seed() + 1));
  }
  EXPECT_NE(campaign::run_seed(kCampaignSeed, 0), campaign::run_seed(kCampaignSeed + 1, 0));
}

TEST(Sampler, AddingAKeyLeavesTheOtherKeysValues) {
  TempDir d("sampler_add");
  const std::string head =
      campaign_head() +
      "sample:\n  samples: 20\n  keys:\n    faults.0.loss: {uniform: [0.1, 0.6]}\n";
  write_text(d.path() / "a.yaml", head);
  write_text(d.path() / "b.yaml", head + "    wind.dryden.enabled: {choice: [false, true]}\n");
  const auto a = campaign::load_campaign(d / "a.yaml"), b = campaign::load_campaign(d / "b.yaml");
  for (std::int64_t i = 0; i < a.runs(); ++i)
    EXPECT_EQ(campaign::run_spec(a, i).values[0], campaign::run_spec(b, i).values[0]);
}

TEST(Sampler, NumberTextReadsBackExactly) {
  for (const double v : {0.1, 1.0 / 3.0, 1e-300, 6250.0, -2.5e7})
    EXPECT_EQ(std::stod(campaign::number_text(v)), v);
  EXPECT_EQ(campaign::number_text(0.03), "0.03");
}

}  // namespace
}  // namespace rotorftc::testing
