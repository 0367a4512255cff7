// The arc screen's table: what goes in comes out, through every growth, and an arc screened once
// is found, not screened again.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include "cliffhop/core/random.hpp"
#include "cliffhop/planner/climb_problem.hpp"

namespace cliffhop::planner {
namespace {

TEST(ArcScreenCache, HoldsWhatWasStoredThroughEveryGrowth) {
  ArcScreenCache cache;
  std::map<std::uint64_t, std::int8_t> want;
  Xoshiro256StarStar g(5);
  for (int n = 0; n < 50000; ++n) {
    // Sites of a real terrain: neighbours, so keys share their high and low words.
    const auto from = static_cast<std::uint32_t>(g() % 4000);
    const auto to = static_cast<std::uint32_t>(from + 1 + g() % 60);
    const std::uint64_t key = hopKey(from, to);
    const auto level = static_cast<std::int8_t>(static_cast<int>(g() % 5) - 2);
    auto [slot, fresh] = cache.findOrInsert(key, level);
    EXPECT_EQ(fresh, !want.contains(key));
    if (fresh) want[key] = level;
    EXPECT_EQ(*slot, want[key]);
  }
  EXPECT_EQ(cache.size(), want.size());
  for (const auto& [key, level] : want) {
    auto [slot, fresh] = cache.findOrInsert(key, 9);
    EXPECT_FALSE(fresh);
    EXPECT_EQ(*slot, level);
  }
  // Written through the slot, read back.
  auto [slot, fresh] = cache.findOrInsert(want.begin()->first, 0);
  *slot = 2;
  EXPECT_EQ(*cache.findOrInsert(want.begin()->first, 0).first, 2);
  EXPECT_FALSE(fresh);
}

}  // namespace
}  // namespace cliffhop::planner
