#pragma once
// Deterministic random numbers: xoshiro256** seeded through splitmix64, and a normal generator
// written out here (std::normal_distribution is implementation-defined, so its numbers differ
// between standard libraries; ours are the same everywhere).
#include <cmath>
#include <cstdint>

namespace rotorftc::math {

/// splitmix64 step: a good 64-bit mixer, used to seed and to derive independent streams.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Seed of an independent stream `stream` derived from a master seed (e.g. one per component,
/// or one per Monte Carlo run index). Same inputs, same stream, on every platform.
constexpr std::uint64_t derive_seed(std::uint64_t master, std::uint64_t stream) {
  std::uint64_t s = master ^ (0xD1B54A32D192ED03ULL * (stream + 1));
  splitmix64(s);
  return splitmix64(s);
}

/// xoshiro256** 1.0 (Blackman and Vigna), 2^256 - 1 period.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    std::uint64_t sm = seed;
    for (auto& w : s_) w = splitmix64(sm);
    has_spare_ = false;
  }

  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  /// Standard normal N(0, 1) by Marsaglia's polar method (two values per accepted pair).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double m = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * m;
    has_spare_ = true;
    return u * m;
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Stream ids used with derive_seed, so that components never share random numbers.
enum class Stream : std::uint64_t {
  kTurbulence = 1,
  kGyro = 2,
  kAccel = 3,
  kGyroWalk = 4,     // gyro bias random walk
  kAccelWalk = 5,    // accelerometer bias random walk
  kPositionFix = 6,  // position / velocity fix noise
  kMag = 7,          // magnetometer noise
  kRotorSpeed = 8,   // rotor-speed telemetry noise
  kCampaign = 100
};

}  // namespace rotorftc::math
