#pragma once
// Seeds and random values of campaign runs, derived from the campaign seed and the run's index
// alone (math::derive_seed, stream math::Stream::kCampaign): the same for any order or --jobs.
#include <cstdint>
#include <string>

#include "rotorftc/campaign/campaign.hpp"

namespace rotorftc::campaign {

/// Largest scenario seed: the upper end of the registry's range of the key `seed` (so that
/// `--set seed=S` takes every run's seed).
std::uint64_t max_scenario_seed();

/// Scenario seed of run `index`: derive_seed(derive_seed(campaign_seed, kCampaign), index)
/// modulo max_scenario_seed() + 1.
std::uint64_t run_seed(std::uint64_t campaign_seed, std::int64_t index);

/// Value of sampled key `key_index` at point `point` (the same for every replicate of the
/// point), as YAML text. Its own stream per (point, key): adding a key changes no other's values.
std::string sample_value(const SampledKey& k, std::uint64_t campaign_seed, std::int64_t point,
                         std::size_t key_index);

/// Shortest text that reads back to the same double ("0.1", "1e-06", "3").
std::string number_text(double v);

}  // namespace rotorftc::campaign
