// Random numbers for env resets.
//
// RandomSource is what an env's reset draws from: doubles in [0, 1), uniform reals in a range and
// integers below a bound. Two implementations exist: FastRandom (xoshiro256++, covey's default)
// and NumpyRandom (covey/core/numpy_random.h: numpy's PCG64 Generator, draw for draw, for
// reproducing a reference's starts). Resets draw a handful of numbers, so the virtual call is free.
//
// derive_seed() makes independent seeds from a root seed and stream indices (env index, episode),
// so env k's randomness depends only on (seed, k), never on thread count or scheduling.
#pragma once

#include <array>
#include <cstdint>

namespace covey {

class RandomSource {
 public:
  virtual ~RandomSource() = default;
  // A double in [0, 1) with 53 random bits.
  virtual double next_double() = 0;
  // An integer in [0, n), n >= 1, drawn the way this source's reference draws it.
  virtual int64_t integer_below(int64_t n) = 0;
  // low + (high - low) * next_double(), evaluated exactly so (numpy's `uniform`).
  double uniform(double low, double high) { return low + (high - low) * next_double(); }
};

// SplitMix64's finaliser: a bijective 64-bit mix.
constexpr uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

constexpr uint64_t derive_seed(uint64_t root, uint64_t stream) { return mix64(mix64(root) ^ mix64(~stream)); }
constexpr uint64_t derive_seed(uint64_t root, uint64_t stream, uint64_t sub) {
  return derive_seed(derive_seed(root, stream), sub);
}

// xoshiro256++ (Blackman & Vigna), seeded through SplitMix64.
class FastRandom final : public RandomSource {
 public:
  explicit FastRandom(uint64_t seed = 0) { reseed(seed); }
  void reseed(uint64_t seed) {
    uint64_t z = seed;
    for (auto& w : s_) {
      z += 0x9E3779B97F4A7C15ULL;
      w = mix64(z);
    }
  }
  uint64_t next_u64() {
    const uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double next_double() override { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // The generator's whole state, to save and restore it exactly (checkpoints).
  std::array<uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  void set_state(const std::array<uint64_t, 4>& s) {
    for (int i = 0; i < 4; ++i) s_[i] = s[i];
  }
  // Lemire's multiply-shift with rejection: unbiased.
  int64_t integer_below(int64_t n) override {
    const uint64_t bound = static_cast<uint64_t>(n);
    unsigned __int128 m = static_cast<unsigned __int128>(next_u64()) * bound;
    uint64_t low = static_cast<uint64_t>(m);
    if (low < bound) {
      const uint64_t threshold = -bound % bound;
      while (low < threshold) {
        m = static_cast<unsigned __int128>(next_u64()) * bound;
        low = static_cast<uint64_t>(m);
      }
    }
    return static_cast<int64_t>(m >> 64);
  }

 private:
  static constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace covey
