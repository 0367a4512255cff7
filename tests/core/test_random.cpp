#include "cliffhop/core/random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <random>
#include <set>
#include <thread>
#include <vector>

namespace cliffhop {
namespace {

static_assert(std::uniform_random_bit_generator<SplitMix64>);
static_assert(std::uniform_random_bit_generator<Xoshiro256StarStar>);

// Published outputs of splitmix64.c seeded with 1234567 (Rosetta Code "Pseudo-random
// numbers/Splitmix64", also quoted by many ports of the reference).
TEST(SplitMix64, MatchesPublishedOutputsForSeed1234567) {
  SplitMix64 g(1234567);
  const std::uint64_t expected[] = {6457827717110365317ULL, 3203168211198807973ULL,
                                    9817491932198370423ULL, 4593380528125082431ULL,
                                    16408922859458223821ULL};
  for (std::uint64_t e : expected) EXPECT_EQ(g(), e);
}

// Published outputs of splitmix64.c seeded with 0.
TEST(SplitMix64, MatchesPublishedOutputsForSeed0) {
  SplitMix64 g(0);
  EXPECT_EQ(g(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(g(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(g(), 0x06c45d188009454fULL);
}

TEST(SplitMix64, Mix64IsTheOutputOfOneStep) {
  // splitmix64's output is mix64(seed + golden gamma).
  EXPECT_EQ(mix64(1234567ULL + 0x9e3779b97f4a7c15ULL), 6457827717110365317ULL);
}

// The reference xoshiro256starstar.c from the state {1, 2, 3, 4}: the vector rand_xoshiro (Rust)
// and other ports test against.
TEST(Xoshiro256StarStar, MatchesPublishedOutputsFromState1234) {
  Xoshiro256StarStar g(std::array<std::uint64_t, 4>{1, 2, 3, 4});
  const std::uint64_t expected[] = {11520ULL,
                                    0ULL,
                                    1509978240ULL,
                                    1215971899390074240ULL,
                                    1216172134540287360ULL,
                                    607988272756665600ULL,
                                    16172922978634559625ULL,
                                    8476171486693032832ULL,
                                    10595114339597558777ULL,
                                    2904607092377533576ULL};
  for (std::uint64_t e : expected) EXPECT_EQ(g(), e);
}

TEST(Xoshiro256StarStar, SeedFillsTheStateWithSplitMix64) {
  SplitMix64 sm(42);
  const std::array<std::uint64_t, 4> s{sm(), sm(), sm(), sm()};
  Xoshiro256StarStar a(42);
  EXPECT_EQ(a.state(), s);
  Xoshiro256StarStar b(s);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(Xoshiro256StarStar, LanesAreScalarGeneratorsSeededInTurn) {
  constexpr std::size_t kL = 16;
  Xoshiro256StarStarLanes<kL> lanes(99);
  SplitMix64 sm(99);
  std::vector<Xoshiro256StarStar> scalar;
  for (std::size_t l = 0; l < kL; ++l) {
    const std::uint64_t a = sm(), b = sm(), c = sm(), d = sm();
    scalar.emplace_back(std::array<std::uint64_t, 4>{a, b, c, d});
  }
  std::array<std::uint64_t, kL> out{};
  for (int i = 0; i < 50; ++i) {
    lanes.next(out.data());
    for (std::size_t l = 0; l < kL; ++l) ASSERT_EQ(out[l], scalar[l]()) << "lane " << l;
  }
  // Summed doubles in [1, 2): exactly the scalar sums, in the same order.
  std::array<double, kL> acc{};
  lanes.addUniform12(acc.data(), 30);
  for (std::size_t l = 0; l < kL; ++l) {
    double sum = 0.0;
    for (int i = 0; i < 30; ++i) sum += uniform12(scalar[l]());
    EXPECT_EQ(acc[l], sum) << "lane " << l;
  }
  // One lane alone.
  EXPECT_EQ(lanes.nextLane(3), scalar[3]());
  EXPECT_EQ(lanes.lane(3).state(), scalar[3].state());
  EXPECT_EQ(lanes.lane(4).state(), scalar[4].state());
}

TEST(Uniform12, EndsOfTheRange) {
  EXPECT_EQ(uniform12(0), 1.0);
  EXPECT_EQ(uniform12(~std::uint64_t{0}), 2.0 - 0x1.0p-52);
  EXPECT_LT(uniform12(~std::uint64_t{0}), 2.0);
  EXPECT_EQ(uniform12(std::uint64_t{1} << 63), 1.5);
  // The low 12 bits do not matter.
  EXPECT_EQ(uniform12(0xfff), 1.0);
  EXPECT_EQ(uniform01(0), 0.0);
  EXPECT_EQ(uniform01Fine(~std::uint64_t{0}), 1.0 - 0x1.0p-53);
}

// Mean 1.5 and variance 1/12 of a million draws, within 5 standard errors:
// se(mean) = sqrt(1/12 / n), se(variance) = sqrt((mu4 - sigma^4) / n) with mu4 = 1/80.
TEST(Uniform12, MomentsOfAMillionDraws) {
  Xoshiro256StarStar g(2024);
  constexpr int n = 1000000;
  double sum = 0.0;
  double sum2 = 0.0;
  double lo = 2.0;
  double hi = 1.0;
  for (int i = 0; i < n; ++i) {
    const double x = uniform12(g());
    ASSERT_GE(x, 1.0);
    ASSERT_LT(x, 2.0);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
    sum += x;
    sum2 += (x - 1.5) * (x - 1.5);
  }
  const double mean = sum / n;
  const double var = sum2 / n - (mean - 1.5) * (mean - 1.5);
  EXPECT_NEAR(mean, 1.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 5.0 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  EXPECT_LT(lo, 1.0 + 1e-4);  // the ends are reached
  EXPECT_GT(hi, 2.0 - 1e-4);
}

// The documented definition, three SplitMix64 rounds: a = SplitMix64(7)(), b = SplitMix64(a ^ 3)(),
// c = SplitMix64(b ^ 11)(). The value was computed outside this code, from the reference
// splitmix64.c step in Python (a = 0x63cbe1e459320dd7, b = 0x6baa78681a99f995), so a change
// of the rounds, their order or the way the parts are combined fails here. Saved seeds and
// Monte Carlo results depend on it staying fixed.
TEST(BlockSeed, MatchesTheThreeSplitMix64Rounds) {
  EXPECT_EQ(SplitMix64(7)(), 0x63cbe1e459320dd7ULL);
  EXPECT_EQ(SplitMix64(0x63cbe1e459320dd7ULL ^ 3)(), 0x6baa78681a99f995ULL);
  EXPECT_EQ(blockSeed(7, 3, 11), 0x6fc9f6dc4fdd3c43ULL);
  static_assert(blockSeed(7, 3, 11) == 0x6fc9f6dc4fdd3c43ULL);  // and at compile time
}

// The same (seed, stream, block) gives the same stream from any thread: no hidden state.
TEST(BlockSeed, IsTheSameOnEveryThread) {
  std::array<std::uint64_t, 4> from_threads{};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < from_threads.size(); ++i) {
    threads.emplace_back([&from_threads, i] {
      Xoshiro256StarStar g = blockGenerator(7, 3, 11);
      for (int k = 0; k < 1000; ++k) (void)g();
      from_threads[i] = g();
    });
  }
  for (std::thread& t : threads) t.join();
  Xoshiro256StarStar g(0x6fc9f6dc4fdd3c43ULL);
  for (int k = 0; k < 1000; ++k) (void)g();
  const std::uint64_t expected = g();
  for (const std::uint64_t v : from_threads) EXPECT_EQ(v, expected);
}

TEST(BlockSeed, DependsOnEveryPart) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    for (std::uint64_t stream = 0; stream < 4; ++stream) {
      for (std::uint64_t block = 0; block < 64; ++block) {
        seen.insert(blockSeed(seed, stream, block));
      }
    }
  }
  EXPECT_EQ(seen.size(), 4u * 4u * 64u);
  Xoshiro256StarStar a = blockGenerator(1, 2, 3);
  Xoshiro256StarStar b(blockSeed(1, 2, 3));
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a(), b());
}

}  // namespace
}  // namespace cliffhop
