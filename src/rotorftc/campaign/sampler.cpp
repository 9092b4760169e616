#include "rotorftc/campaign/sampler.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "rotorftc/text/format.hpp"
#include "rotorftc/math/random.hpp"
#include "rotorftc/scenario/keys.hpp"

namespace rotorftc::campaign {
namespace {

// Stream of the sampled values, far above any run index (run indices are < kMaxRuns).
constexpr std::uint64_t kSampleStream = 0x5A3D'0000'0000'0000ULL;

std::uint64_t campaign_master(std::uint64_t campaign_seed) {
  return math::derive_seed(campaign_seed, static_cast<std::uint64_t>(math::Stream::kCampaign));
}

}  // namespace

std::string number_text(double v) { return text::shortest_text(v); }

std::uint64_t max_scenario_seed() {
  static const std::uint64_t max = [] {
    int index = -1;
    const scenario::KeySpec* k = scenario::find_key("seed", &index);
    return k != nullptr && k->range.hi >= 1.0 && k->range.hi < 1.8e19
               ? static_cast<std::uint64_t>(k->range.hi)
               : std::uint64_t{1} << 53;
  }();
  return max;
}

std::uint64_t run_seed(std::uint64_t campaign_seed, std::int64_t index) {
  return math::derive_seed(campaign_master(campaign_seed), static_cast<std::uint64_t>(index)) %
         (max_scenario_seed() + 1);
}

std::string sample_value(const SampledKey& k, std::uint64_t campaign_seed, std::int64_t point,
                         std::size_t key_index) {
  const std::uint64_t point_seed =
      math::derive_seed(math::derive_seed(campaign_master(campaign_seed), kSampleStream),
                        static_cast<std::uint64_t>(point));
  math::Rng rng(math::derive_seed(point_seed, key_index));
  switch (k.dist) {
    case Distribution::kUniform:
      return number_text(rng.uniform(k.lo, k.hi));
    case Distribution::kNormal:
      return number_text(std::clamp(k.mean + k.sd * rng.normal(), k.lo, k.hi));
    case Distribution::kInteger: {
      const double n = k.hi - k.lo + 1.0;  // inclusive range of whole numbers
      const double v = std::min(k.lo + std::floor(rng.uniform() * n), k.hi);
      return number_text(v);
    }
    case Distribution::kChoice: {
      const auto n = k.choices.size();
      const auto i =
          std::min(static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)), n - 1);
      return k.choices[i];
    }
  }
  return "";
}

}  // namespace rotorftc::campaign
