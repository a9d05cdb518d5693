#pragma once
// Deterministic random numbers: the same seed gives the same bits on every run, process and
// standard library (std::normal_distribution is implementation-defined, so it is not used).
//
// Engine: xoshiro256** (Blackman & Vigna), seeded through splitmix64. Gaussian: Marsaglia's
// polar method, which needs only sqrt (exact in IEEE 754) and log.
#include <cmath>
#include <cstdint>

namespace formsim::vehicle {

// Stream identifiers: one independent noise stream per (scenario seed, vehicle, source).
enum class NoiseStream : std::uint32_t {
  kSunSensor = 1,
  kHorizonSensor = 2,
  kStarTracker = 3,
  kGyro = 4,
  kGps = 5,
  kBeaconSensor = 6,
  kActuators = 7,
  kInitialState = 8,
  kDisturbance = 9,
  kMagnetometer = 10,
};

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& word : s_) word = splitmix64(x);
  }

  // The stream of `source` on `vehicle_index` for a scenario seed; streams do not overlap in practice.
  static Rng for_stream(std::uint64_t scenario_seed, std::uint32_t vehicle_index, NoiseStream source) {
    std::uint64_t x = scenario_seed;
    std::uint64_t mixed = splitmix64(x);
    mixed ^= (static_cast<std::uint64_t>(vehicle_index) << 32) | static_cast<std::uint32_t>(source);
    return Rng(splitmix64(mixed));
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

  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Standard normal N(0, 1).
  double gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    double v = 0.0;
    double s = 0.0;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

  double gaussian(double sigma) { return sigma * gaussian(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::uint64_t s_[4] = {};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace formsim::vehicle
