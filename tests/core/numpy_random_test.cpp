// NumpyRandom against numpy 1.24.2 itself. Every expected value below was printed by the Python
// snippet above its table (numpy 1.24.2, `import numpy as np`); none was derived from the C++.
#include "covey/core/numpy_random.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdint>
#include <vector>

namespace covey {
namespace {

// for s in seeds:
//     words = np.random.SeedSequence(s).generate_state(8)           # 32-bit words
//     st = np.random.PCG64(s).state['state']                         # split into (high, low)
//     raw = np.random.PCG64(s).random_raw(4)
struct SeedingCase {
  uint64_t seed;
  std::array<uint32_t, 8> words;
  std::array<uint64_t, 2> state, increment;
  std::array<uint64_t, 4> raw;
};
const SeedingCase kSeeding[] = {
    {0ULL,
     {0xb0f478be, 0xdb2cd7e7, 0x2c71ba49, 0xabf4641a, 0x9d7b8d41, 0x20c6ed6d, 0x223c39d4, 0x2c4099de},
     {0x1aa1b5345996452dULL, 0x09585eb7a69561e3ULL},
     {0x418ddadb3af71a82ULL, 0x588133bc447873a9ULL},
     {0xa30febcfd9c2825fULL, 0x4510bdf882d9d721ULL, 0x0a7d3da94ecde8b8ULL, 0x043b27b61342f01dULL}},
    {1ULL,
     {0x6d6791ff, 0x672d8ee5, 0x4eb1072c, 0x8ae19ca1, 0x1322fc4a, 0x4915796d, 0xaba049bd, 0xd0cc2bdc},
     {0x9c5b484bfedb756cULL, 0x2a6e7d6f320fbc7eULL},
     {0x922af2da2645f895ULL, 0xa19857b95740937bULL},
     {0x8306bdf37922e4ffULL, 0xf35196bbc152a866ULL, 0x24e7a4f608ec18cdULL, 0xf2dab0aed2ac6fd2ULL}},
    {42ULL,
     {0xcd540ab7, 0x9f1e2e6d, 0x79fb94b6, 0xd57873dc, 0x64d420b7, 0x7d282a1b, 0x4692d5ff, 0x33657971},
     {0xcea44f6798798f2aULL, 0xacbc7c9d68860ac8ULL},
     {0xfa505436c9a8416eULL, 0x66caf2e28d25abffULL},
     {0xc621fbcd16d92688ULL, 0x705a5661a791ffc1ULL, 0xdbcd12c26eda1624ULL, 0xb286b60e1600888dULL}},
    {12345ULL,
     {0xa03d837c, 0xb5ae6482, 0xfa1f7a2f, 0xbbe2996f, 0x37158f94, 0x64e39a9f, 0xa013fd73, 0x3ebb0f96},
     {0x1905e0335aae9634ULL, 0x9199b0d09775add5ULL},
     {0xc9c7353e6e2b1f28ULL, 0x7d761f2d4027fae7ULL},
     {0x3a32b18db2ffc19dULL, 0x51171315c9e4c4deULL, 0xcc2024823444efd9ULL, 0xad1f06aea486e910ULL}},
    {4294967295ULL,
     {0x76c1fe08, 0x2a05c5e2, 0xc20e8198, 0x2032e40f, 0x787f4396, 0xed4ac06d, 0xf3db80fd, 0x56896cb4},
     {0x4c233832246aa48cULL, 0xc57a3ce19c86ba9aULL},
     {0xda9580daf0fe872cULL, 0xad12d969e7b701fbULL},
     {0x407f5fa930d8fd9fULL, 0x3814b22eb9684802ULL, 0x498b7dcee8d8dc95ULL, 0x9e758f03369e8515ULL}},
    {4294967301ULL,
     {0xe249d9ac, 0xf9c15bd6, 0x36320ed7, 0xb2021b40, 0xe6dcf739, 0x9388b47f, 0xad6439e1, 0x5eeba8d9},
     {0x2931d0c6dbee79bfULL, 0xece8058fe085a345ULL},
     {0x271168ffcdb9ee72ULL, 0xbdd751b35ac873c3ULL},
     {0xc6323ec321deb8d1ULL, 0x78814821c73a0583ULL, 0xb22536d8e0ec17c0ULL, 0xd1089c74d9305a76ULL}},
    {9223372036854775819ULL,
     {0xf1fbfb24, 0x9283777b, 0xc82f068f, 0xf87457ca, 0xd734286b, 0xb4935ddb, 0x6cc8d438, 0xa86a48a4},
     {0x6f8827b3e012a19aULL, 0x01452f3f0eaad371ULL},
     {0x6926bbb7ae6850d7ULL, 0x50d49148d991a871ULL},
     {0x2b7fa4008afe6810ULL, 0xcec3c92e6ecf2f3bULL, 0x4382090b22851eccULL, 0x9543382643e0a3f6ULL}},
    {18446744073709551615ULL,
     {0x928cad0d, 0xaebca151, 0x8638dc7a, 0x119c3044, 0x59e642a7, 0x1bbb1556, 0xe8c4a8f6, 0xa76b11e3},
     {0xddc419442aebde79ULL, 0x4d8b0a3b048acdb0ULL},
     {0x37762aacb3cc854fULL, 0x4ed623c7d18951edULL},
     {0xae163a7a8c47568fULL, 0xd86659f5f3382359ULL, 0x01e52b195bc2d24aULL, 0xe5026aaf19a22db1ULL}},
};

TEST(NumpyRandom, SeedSequenceWordsMatchNumpy) {
  for (const auto& c : kSeeding) EXPECT_EQ(numpy_seed_sequence_words(c.seed), c.words) << "seed " << c.seed;
}

TEST(NumpyRandom, Pcg64StateAfterSeedingMatchesNumpy) {
  for (const auto& c : kSeeding) {
    const NumpyRandom random(c.seed);
    EXPECT_EQ(random.state(), c.state) << "seed " << c.seed;
    EXPECT_EQ(random.increment(), c.increment) << "seed " << c.seed;
  }
}

TEST(NumpyRandom, RawOutputsMatchNumpy) {
  for (const auto& c : kSeeding) {
    NumpyRandom random(c.seed);
    for (size_t i = 0; i < c.raw.size(); ++i) EXPECT_EQ(random.next_uint64(), c.raw[i]) << "seed " << c.seed << " i " << i;
  }
}

// The bit generator's own 32-bit, 64-bit and double calls interleaved, to pin down which half of a
// 64-bit output a 32-bit call returns and that 64-bit and double calls leave a kept half alone:
// pattern = "363d33d36d3336"    # 3: next_uint32, 6: next_uint64, d: next_double
// for s in [0, 42, 2**63 + 11]:
//     c = np.random.PCG64(s).ctypes
//     for p in pattern:   # doubles printed as their bits: np.float64(x).view(np.uint64)
//         c.next_uint32(c.state) / c.next_uint64(c.state) / c.next_double(c.state)
struct InterleavedCase {
  uint64_t seed;
  std::array<uint64_t, 14> values;
};
const char kPattern[] = "363d33d36d3336";
const InterleavedCase kInterleaved[] = {
    {0ULL, {0xd9c2825fULL, 0x4510bdf882d9d721ULL, 0xa30febcfULL, 0x3fa4fa7b529d9bd0ULL, 0x1342f01dULL, 0x043b27b6ULL, 0x3fea064f4f059bcaULL, 0xa6401c4eULL, 0x9b4c7b7180edb27fULL, 0x3fe758092bff1053ULL, 0xe9aa5979ULL, 0xa1dc7fbfULL, 0x8b2b01e7ULL, 0xef60e8078f56bfedULL}},
    {42ULL, {0x16d92688ULL, 0x705a5661a791ffc1ULL, 0xc621fbcdULL, 0x3feb79a2584ddb42ULL, 0x1600888dULL, 0xb286b60eULL, 0x3fb81c01b5339380ULL, 0x86c7538cULL, 0xc2da0d2fbc5a4471ULL, 0x3fe927705476f592ULL, 0xf9c262edULL, 0x8362d113ULL, 0x20cc0e16ULL, 0x734c7e29d6f9bd6eULL}},
    {9223372036854775819ULL, {0x8afe6810ULL, 0xcec3c92e6ecf2f3bULL, 0x2b7fa400ULL, 0x3fd0e08242c8a146ULL, 0x43e0a3f6ULL, 0x95433826ULL, 0x3fcc4408d8e5c848ULL, 0xfcd714eeULL, 0xd331683f18a49e09ULL, 0x3fec841af36eb966ULL, 0x0bb1838aULL, 0x15b58115ULL, 0xa2426743ULL, 0x555b80ffa663674cULL}},
};

TEST(NumpyRandom, InterleavedWidthsMatchNumpy) {
  for (const auto& c : kInterleaved) {
    NumpyRandom random(c.seed);
    for (size_t i = 0; i < c.values.size(); ++i) {
      uint64_t got = 0;
      switch (kPattern[i]) {
        case '3': got = random.next_uint32(); break;
        case '6': got = random.next_uint64(); break;
        default: got = std::bit_cast<uint64_t>(random.next_double()); break;
      }
      EXPECT_EQ(got, c.values[i]) << "seed " << c.seed << " call " << i << " (" << kPattern[i] << ")";
    }
  }
}

// Generator calls as PettingZoo's resets make them (choice over lists, uniform(lo, hi, 2)), mixed
// with integers() whose ranges reach every method numpy picks: 32-bit Lemire with frequent
// rejection (2**31 + 1), the full 32-bit range (2**32), and 64-bit Lemire (2**32 + 1, 2**62 + 1).
// Over these seeds the draws take Lemire's rejection loop 12 times in the 32-bit method and 4 times
// in the 64-bit one (counted by replaying them in Python on PCG64.random_raw), so both loops are pinned.
// schedule = [("choice", 3), ("uniform", 1.0), ("choice", 2), ("choice", 5), ("uniform", 0.9),
//             ("choice", 7), ("choice", 1), ("random", 0), ("choice", 3), ("choice", 3),
//             ("uniform", 1.0), ("integers", 2**31 + 1), ("integers", 2**31 + 1), ("integers", 2**31 + 1),
//             ("integers", 2**32), ("uniform", 0.9), ("integers", 2**32 + 1), ("integers", 2**62 + 1),
//             ("integers", 2**62 + 1), ("integers", 2**62 + 1), ("choice", 7), ("random", 0), ("choice", 5),
//             ("choice", 2)]
// for s in [0, 1, 42, 2**32 + 5, 2**63 + 11]:
//     rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(s)))
//     ints, reals = [], []
//     for op, arg in schedule:
//         if op == "choice": ints.append(int(rng.choice(list(range(arg)))))
//         elif op == "uniform": reals += [float(x) for x in rng.uniform(-arg, arg, 2)]
//         elif op == "random": reals.append(float(rng.random()))
//         else: ints.append(int(rng.integers(0, arg)))
//     print(s, ints, [repr(r) for r in reals])
enum class Op { kChoice, kUniform, kRandom, kIntegers };
struct Draw {
  Op op;
  int64_t n = 0;          // choice's list length, integers' bound
  double half_width = 0;  // uniform(-half_width, half_width, 2)
};
constexpr int64_t k2p31 = int64_t{1} << 31, k2p32 = int64_t{1} << 32, k2p62 = int64_t{1} << 62;
const Draw kSchedule[] = {
    {Op::kChoice, 3},         {Op::kUniform, 0, 1.0},   {Op::kChoice, 2},         {Op::kChoice, 5},
    {Op::kUniform, 0, 0.9},   {Op::kChoice, 7},         {Op::kChoice, 1},         {Op::kRandom},
    {Op::kChoice, 3},         {Op::kChoice, 3},         {Op::kUniform, 0, 1.0},   {Op::kIntegers, k2p31 + 1},
    {Op::kIntegers, k2p31 + 1}, {Op::kIntegers, k2p31 + 1}, {Op::kIntegers, k2p32}, {Op::kUniform, 0, 0.9},
    {Op::kIntegers, k2p32 + 1}, {Op::kIntegers, k2p62 + 1}, {Op::kIntegers, k2p62 + 1}, {Op::kIntegers, k2p62 + 1},
    {Op::kChoice, 7},         {Op::kRandom},            {Op::kChoice, 5},         {Op::kChoice, 2},
};
struct GeneratorCase {
  uint64_t seed;
  std::vector<int64_t> ints;
  std::vector<double> reals;
};
const GeneratorCase kGenerator[] = {
    {0ULL,
     {2, 1, 0, 0, 0, 2, 2, 1440696408, 72124473, 1818006483, 754435145, 1287252768, 1949300748165166524, 3092709236858665706, 2984634821799819439, 1, 3, 0},
     {-0.4604265724722594, -0.9180529521276106, 0.5638864305604904, 0.742960039099899, 0.6066357757671799, 0.08724998293084574, 0.8701448475755365, 0.6537220602297958, 0.0746301964483651, 0.38367755426188344}},
    {1ULL,
     {1, 1, 4, 6, 0, 0, 1, 1618157079, 1799343698, 1155653965, 3511327048, 1947758604, 618158221081026690, 1859030523444735319, 938271688801978709, 2, 0, 1},
     {0.9009273926518706, -0.7116807745607325, -0.3387033863811262, -0.13801239184936387, 0.8277025938204418, 0.09918737534611899, -0.9448817735138633, 0.5191716661711278, -0.354249307275039, 0.2623133404418495}},
    {42ULL,
     {0, 1, 0, 4, 0, 2, 2, 796282693, 392022359, 1990212659, 3356806662, 975982878, 294305147710025707, 3816775104292863644, 2913037877769563723, 4, 3, 0},
     {-0.12224312049589536, 0.7171958398227649, -0.7304807738022309, 0.8561202329461607, 0.761139701990353, -0.7437727346489083, -0.09922812420886573, 0.5809709038874941, -0.10185444211080397, 0.7580877400853738}},
    {4294967301ULL,
     {0, 1, 4, 5, 0, 2, 0, 1879969053, 2086732301, 47551221, 1853887047, 2103003955, 947520868683534843, 1487563458379276982, 3238585293910769197, 5, 2, 0},
     {-0.058554633623813857, 0.39176068868422975, 0.06828647238849428, 0.03113320116568663, 0.21022114520689128, -0.03996973099396417, 0.9851776627062607, -0.7936075477194509, -0.130836033382279, 0.034698697065821515}},
    {9223372036854775819ULL,
     {1, 0, 1, 4, 0, 1, 2, 1143290209, 1209304719, 569782501, 4107113907, 1459568217, 3910146478677686238, 3421449413281224273, 3273203302583928106, 3, 2, 0},
     {0.6153499104235547, -0.47259413677507855, -0.502512750022273, -0.8177806867803955, 0.8249726442378623, 0.2676514699518684, -0.3331450225552759, 0.535100566030433, -0.04925260221128758, 0.9575400128533679}},
};

TEST(NumpyRandom, ChoiceUniformAndIntegersSequencesMatchNumpy) {
  for (const auto& c : kGenerator) {
    NumpyRandom random(c.seed);
    std::vector<int64_t> ints;
    std::vector<double> reals;
    for (const Draw& d : kSchedule) {
      switch (d.op) {
        case Op::kChoice:
        case Op::kIntegers: ints.push_back(random.integer_below(d.n)); break;
        case Op::kUniform:
          reals.push_back(random.uniform(-d.half_width, d.half_width));
          reals.push_back(random.uniform(-d.half_width, d.half_width));
          break;
        case Op::kRandom: reals.push_back(random.next_double()); break;
      }
    }
    EXPECT_EQ(ints, c.ints) << "seed " << c.seed;
    EXPECT_EQ(reals, c.reals) << "seed " << c.seed;  // bit-identical, not merely close
  }
}

TEST(NumpyRandom, SingleChoiceDrawsNothing) {
  NumpyRandom random(7), untouched(7);
  EXPECT_EQ(random.integer_below(1), 0);
  EXPECT_EQ(random.next_uint64(), untouched.next_uint64());
}

}  // namespace
}  // namespace covey
