// numpy's default Generator, draw for draw, so covey can start an episode exactly where a Python
// reference (gymnasium's seeding.np_random, hence PettingZoo) starts it for the same seed.
//
// NumpyRandom(seed) is `np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))`
// (checked against numpy 1.24.2, the numpy of the recorded reference episodes): SeedSequence hashes the seed's 32-bit words into
// a 4-word pool and expands it into the PCG64 seed; PCG64 is the 128-bit LCG with the XSL-RR
// output (numpy's PCG64, not PCG64DXSM). Every draw consumes the bit generator exactly as numpy
// does, including numpy's habit of keeping the unused high half of a 64-bit output for the next
// 32-bit request, so any interleaving of the calls below stays in step with Python:
//   next_double()      Generator.random()
//   uniform(lo, hi)    Generator.uniform(lo, hi), one element (RandomSource's formula is numpy's)
//   integer_below(n)   Generator.integers(0, n) and the index Generator.choice(seq) draws,
//                      len(seq) == n: Lemire's method on 32-bit draws when n - 1 < 2^32
// Not thread-safe; one per reset.
#pragma once

#include <array>
#include <cstdint>

#include "covey/core/random.h"

namespace covey {

// SeedSequence(seed).generate_state(4, np.uint64) as 32-bit words, lowest first: PCG64's seed
// material. Exposed so tests can check the seeding on its own.
std::array<uint32_t, 8> numpy_seed_sequence_words(uint64_t seed);

class NumpyRandom final : public RandomSource {
 public:
  explicit NumpyRandom(uint64_t seed);

  // The bit generator's raw output (PCG64.random_raw()).
  uint64_t next_uint64();
  // 32 bits: the low half of a fresh 64-bit output, or the high half kept from the last one.
  uint32_t next_uint32();
  // (next_uint64() >> 11) * 2^-53; never touches the kept half.
  double next_double() override;
  // In [0, n), n >= 1; n == 1 draws nothing, as numpy skips the generator for an empty range.
  int64_t integer_below(int64_t n) override;

  // PCG64's 128-bit state and increment as (high, low) words, as bit_generator.state reports them.
  std::array<uint64_t, 2> state() const { return split(state_); }
  std::array<uint64_t, 2> increment() const { return split(increment_); }

 private:
  using u128 = unsigned __int128;
  static std::array<uint64_t, 2> split(u128 x) { return {static_cast<uint64_t>(x >> 64), static_cast<uint64_t>(x)}; }
  void step();

  u128 state_ = 0;
  u128 increment_ = 0;
  bool has_kept_ = false;
  uint32_t kept_ = 0;
};

// np.random.seed(seed); np.random.rand(): the first double of numpy's legacy RandomState, whose
// MT19937 is seeded as std::mt19937 is (init_genrand) and whose doubles take 27 + 26 bits of two
// 32-bit outputs.
double numpy_legacy_first_rand(uint32_t seed);

}  // namespace covey
