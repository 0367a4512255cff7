#include "cliffhop/terrain/site_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cliffhop/core/random.hpp"

namespace {

using cliffhop::terrain::SiteIndex;

std::vector<Eigen::Vector3d> wallSites(int n, std::uint64_t seed) {
  cliffhop::Xoshiro256StarStar g(seed);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(20.0 * cliffhop::uniform01Fine(g()), 0.5 * cliffhop::uniform01Fine(g()),
                   50.0 * cliffhop::uniform01Fine(g()));
  }
  return p;
}

TEST(SiteIndex, RadiusMatchesBruteForce) {
  const auto p = wallSites(5000, 1);
  const SiteIndex idx(p);
  cliffhop::Xoshiro256StarStar g(2);
  std::vector<std::uint32_t> got;
  for (int t = 0; t < 200; ++t) {
    const Eigen::Vector3d q(-1.0 + 22.0 * cliffhop::uniform01Fine(g()),
                            -0.5 + 1.5 * cliffhop::uniform01Fine(g()),
                            -1.0 + 52.0 * cliffhop::uniform01Fine(g()));
    const double r = 0.2 + 1.5 * cliffhop::uniform01Fine(g());
    idx.radius(q, r, got);
    std::sort(got.begin(), got.end());
    std::vector<std::uint32_t> want;
    for (std::size_t i = 0; i < p.size(); ++i) {
      // Float positions: skip the 1e-5 m shell around the radius.
      const double d = (p[i] - q).norm();
      if (std::abs(d - r) < 1e-5) {
        want.clear();
        got.clear();
        break;
      }
      if (d <= r) want.push_back(static_cast<std::uint32_t>(i));
    }
    EXPECT_EQ(got, want);
    EXPECT_EQ(idx.countInRadius(q, r), got.size());
  }
}

TEST(SiteIndex, BandMatchesBruteForce) {
  const auto p = wallSites(5000, 3);
  const SiteIndex idx(p);
  std::vector<std::uint32_t> got;
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {-5.0, 60.0}, {10.0, 10.5}, {49.9, 80.0}, {-3.0, -1.0}, {20.0, 19.0}, {0.0, 0.0}}) {
    idx.band(lo, hi, got);
    std::sort(got.begin(), got.end());
    std::vector<std::uint32_t> want;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p[i].z() >= lo && p[i].z() <= hi) want.push_back(static_cast<std::uint32_t>(i));
    }
    EXPECT_EQ(got, want) << lo << " to " << hi;
  }
}

TEST(SiteIndex, NearestMatchesBruteForce) {
  const auto p = wallSites(3000, 3);
  const SiteIndex idx(p);
  cliffhop::Xoshiro256StarStar g(4);
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3d q(-5.0 + 30.0 * cliffhop::uniform01Fine(g()),
                            -2.0 + 4.0 * cliffhop::uniform01Fine(g()),
                            -5.0 + 60.0 * cliffhop::uniform01Fine(g()));
    std::size_t best = 0;
    for (std::size_t i = 1; i < p.size(); ++i) {
      if ((p[i] - q).squaredNorm() < (p[best] - q).squaredNorm()) best = i;
    }
    const auto got = idx.nearest(q);
    ASSERT_GE(got, 0);
    EXPECT_NEAR((p[static_cast<std::size_t>(got)] - q).norm(), (p[best] - q).norm(), 1e-5);
  }
  EXPECT_EQ(idx.nearest({10, 0, 25}, 1e-9), -1);
}

TEST(SiteIndex, EmptyIndexFindsNothing) {
  const SiteIndex idx;
  std::vector<std::uint32_t> out{1, 2};
  idx.radius({0, 0, 0}, 5.0, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(idx.nearest({0, 0, 0}), -1);
}

TEST(SiteIndex, OverhangingSitesAreSeparatedInY) {
  // Two sites over the same (x, z): a 2-D grid must still filter by 3-D distance.
  const std::vector<Eigen::Vector3d> p{{1, 0, 1}, {1, 3, 1}};
  const SiteIndex idx(p, 0.5);
  std::vector<std::uint32_t> out;
  idx.radius({1, 0.2, 1}, 1.0, out);
  EXPECT_EQ(out, std::vector<std::uint32_t>{0});
  EXPECT_EQ(idx.nearest({1, 2.5, 1}), 1);
}

}  // namespace
