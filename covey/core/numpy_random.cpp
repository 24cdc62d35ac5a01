#include "covey/core/numpy_random.h"

#include <cstddef>
#include <random>

namespace covey {

namespace {

// SeedSequence's hash constants (numpy/random/bit_generator.pyx).
constexpr uint32_t kInitA = 0x43b0d7e5;
constexpr uint32_t kMultA = 0x931e8875;
constexpr uint32_t kInitB = 0x8b51f9dd;
constexpr uint32_t kMultB = 0x58f38ded;
constexpr uint32_t kMixMultL = 0xca01f9dd;
constexpr uint32_t kMixMultR = 0x4973f715;
constexpr int kPoolSize = 4;

// The multiplier changes with every use, so it is threaded through the whole pool construction.
uint32_t hashmix(uint32_t value, uint32_t& multiplier) {
  value ^= multiplier;
  multiplier *= kMultA;
  value *= multiplier;
  return value ^ (value >> 16);
}

uint32_t mix(uint32_t x, uint32_t y) {
  const uint32_t result = kMixMultL * x - kMixMultR * y;
  return result ^ (result >> 16);
}

// PCG's default 128-bit LCG multiplier.
constexpr unsigned __int128 kPcgMultiplier =
    (static_cast<unsigned __int128>(2549297995355413924ULL) << 64) | 4865540595714422341ULL;

}  // namespace

std::array<uint32_t, 8> numpy_seed_sequence_words(uint64_t seed) {
  // A Python int becomes its 32-bit words, least significant first; zero is one word, not none.
  uint32_t entropy[2] = {static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)};
  const int entropy_words = (seed >> 32) != 0 ? 2 : 1;

  // Entropy never exceeds the pool here, so numpy's pass over entropy beyond the pool never runs.
  uint32_t pool[kPoolSize];
  uint32_t multiplier = kInitA;
  for (int i = 0; i < kPoolSize; ++i) pool[i] = hashmix(i < entropy_words ? entropy[i] : 0, multiplier);
  for (int src = 0; src < kPoolSize; ++src) {
    for (int dst = 0; dst < kPoolSize; ++dst) {
      if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src], multiplier));
    }
  }

  std::array<uint32_t, 8> words{};
  uint32_t state_multiplier = kInitB;
  for (std::size_t i = 0; i < words.size(); ++i) {
    uint32_t value = pool[i % kPoolSize] ^ state_multiplier;
    state_multiplier *= kMultB;
    value *= state_multiplier;
    words[i] = value ^ (value >> 16);
  }
  return words;
}

NumpyRandom::NumpyRandom(uint64_t seed) {
  // generate_state(4, uint64) pairs the words little-endian; PCG64 reads the first pair as the
  // high half of its initial state, the next as the low half, then likewise for the sequence.
  const std::array<uint32_t, 8> w = numpy_seed_sequence_words(seed);
  uint64_t seed64[4];
  for (int k = 0; k < 4; ++k) seed64[k] = w[2 * k] | (static_cast<uint64_t>(w[2 * k + 1]) << 32);
  const u128 initial_state = (static_cast<u128>(seed64[0]) << 64) | seed64[1];
  const u128 sequence = (static_cast<u128>(seed64[2]) << 64) | seed64[3];
  // PCG's srandom: the increment must be odd, and the seed enters between two steps.
  increment_ = (sequence << 1) | 1;
  state_ = 0;
  step();
  state_ += initial_state;
  step();
}

void NumpyRandom::step() { state_ = state_ * kPcgMultiplier + increment_; }

uint64_t NumpyRandom::next_uint64() {
  step();
  // XSL-RR: fold the halves, rotate right by the top 6 bits.
  const uint64_t high = static_cast<uint64_t>(state_ >> 64);
  const uint64_t folded = high ^ static_cast<uint64_t>(state_);
  const unsigned rotation = static_cast<unsigned>(high >> 58);
  return (folded >> rotation) | (folded << ((64 - rotation) & 63));
}

uint32_t NumpyRandom::next_uint32() {
  if (has_kept_) {
    has_kept_ = false;
    return kept_;
  }
  const uint64_t next = next_uint64();
  has_kept_ = true;
  kept_ = static_cast<uint32_t>(next >> 32);
  return static_cast<uint32_t>(next);
}

double NumpyRandom::next_double() { return static_cast<double>(next_uint64() >> 11) * 0x1.0p-53; }

int64_t NumpyRandom::integer_below(int64_t n) {
  // numpy draws on the closed range [0, n - 1] and picks its method by that range's width.
  const uint64_t range = static_cast<uint64_t>(n) - 1;
  if (range == 0) return 0;
  if (range == 0xFFFFFFFFULL) return next_uint32();
  if (range < 0xFFFFFFFFULL) {
    // Lemire on 32-bit draws, so a choice can spend half of a 64-bit output and leave the rest.
    const uint32_t bound = static_cast<uint32_t>(range) + 1;
    uint64_t m = static_cast<uint64_t>(next_uint32()) * bound;
    if (static_cast<uint32_t>(m) < bound) {
      const uint32_t threshold = (0xFFFFFFFFU - static_cast<uint32_t>(range)) % bound;
      while (static_cast<uint32_t>(m) < threshold) m = static_cast<uint64_t>(next_uint32()) * bound;
    }
    return static_cast<int64_t>(m >> 32);
  }
  const uint64_t bound = range + 1;
  u128 m = static_cast<u128>(next_uint64()) * bound;
  if (static_cast<uint64_t>(m) < bound) {
    const uint64_t threshold = (~uint64_t{0} - range) % bound;
    while (static_cast<uint64_t>(m) < threshold) m = static_cast<u128>(next_uint64()) * bound;
  }
  return static_cast<int64_t>(m >> 64);
}

double numpy_legacy_first_rand(uint32_t seed) {
  std::mt19937 mt(seed);
  const uint32_t a = static_cast<uint32_t>(mt()) >> 5;
  const uint32_t b = static_cast<uint32_t>(mt()) >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

}  // namespace covey
