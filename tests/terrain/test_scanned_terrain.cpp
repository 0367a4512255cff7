#include "cliffhop/terrain/scanned_terrain.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/random.hpp"
#include "cliffhop/terrain/octree_file.hpp"

namespace {

using namespace cliffhop::terrain;

ImportParams quick() {
  ImportParams p;
  p.sites.rating_spines = 24;
  p.sites.rating_resamples = 200;
  return p;
}

/// A scan of a wall y = 0.2 sin(x) leaning back 20 deg, with a hole in it.
std::vector<Eigen::Vector3d> wallScan() {
  cliffhop::Xoshiro256StarStar g(1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 40000; ++i) {
    const double x = 6.0 * cliffhop::uniform01Fine(g());
    const double z = 8.0 * cliffhop::uniform01Fine(g());
    if (std::abs(x - 3.0) < 0.4 && std::abs(z - 4.0) < 0.4) continue;
    p.emplace_back(x, 0.2 * std::sin(x) - std::tan(20.0 * cliffhop::kDegToRad) * z, z);
  }
  return p;
}

TEST(ScannedTerrain, WallScanGivesSitesWithOutwardNormals) {
  const auto pts = wallScan();
  const Terrain t = terrainFromPoints(pts, quick());
  const auto s = t.stats();
  EXPECT_GT(s.occupied_voxels, 4000U);
  EXPECT_GT(s.grip_sites, 200U);
  EXPECT_EQ(s.usable_grip_sites, s.grip_sites);  // default rock on a 70-deg wall
  for (const auto& g : t.sites()) {
    const double x = g.position.x();
    const Eigen::Vector3d want =
        Eigen::Vector3d(-0.2 * std::cos(x), 1.0, std::tan(20.0 * cliffhop::kDegToRad)).normalized();
    EXPECT_GT(g.normal.dot(want), 0.97) << g.position.transpose();
  }
  // The height field spans the scan, its hole filled.
  const double h = t.heightField().height(3.0, 4.0);
  EXPECT_NEAR(h, 0.2 * std::sin(3.0) - std::tan(20.0 * cliffhop::kDegToRad) * 4.0, 0.5);
  EXPECT_NEAR(t.clearance()({1.0, 2.0, 1.0}, nullptr),
              (2.0 - (0.2 * std::sin(1.0) - std::tan(20.0 * cliffhop::kDegToRad))) *
                  std::cos(20.0 * cliffhop::kDegToRad),
              0.1);
}

TEST(ScannedTerrain, ImportsACloudFile) {
  const auto path = std::filesystem::temp_directory_path() / "cliffhop-test-scan.xyz";
  {
    std::ofstream out(path);
    out << "# wall\n";
    for (const auto& p : wallScan()) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  ImportParams p = quick();
  p.resolution = 0.2;
  const Terrain t = importPointCloud(path, p);
  EXPECT_NEAR(t.resolution(), 0.2, 1e-12);
  EXPECT_GT(t.sites().size(), 100U);
}

TEST(ScannedTerrain, BadCloudsAreErrors) {
  EXPECT_THROW((void)terrainFromPoints(std::vector<Eigen::Vector3d>{}, quick()),
               cliffhop::InputError);
  std::vector<Eigen::Vector3d> nan{{0, 0, 0}, {1, std::nan(""), 0}};
  try {
    (void)terrainFromPoints(nan, quick());
    FAIL();
  } catch (const cliffhop::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos);
  }
  ImportParams zero = quick();
  zero.resolution = 0.0;
  try {
    (void)terrainFromPoints(wallScan(), zero);
    FAIL();
  } catch (const cliffhop::InputError& e) {
    EXPECT_EQ(e.key(), "resolution_m");
  }
  std::vector<Eigen::Vector3d> far{{0, 0, 0}, {1e7, 0, 0}};
  EXPECT_THROW((void)terrainFromPoints(far, quick()), cliffhop::InputError);
}

TEST(ScannedTerrain, TheCorridorScanBecomesATerrain) {
  std::shared_ptr<octomap::OcTree> tree =
      readOctree(std::string(CLIFFHOP_TEST_DATA_DIR) + "/octomap-fr079-corridor.bt");
  ImportParams p = quick();
  p.sites.spacing = 0.5;
  const Terrain t = terrainFromOctree(tree, p);
  EXPECT_NEAR(t.resolution(), 0.08, 1e-12);
  EXPECT_GT(t.stats().occupied_voxels, 10000U);
  EXPECT_GT(t.sites().size(), 1000U);
}

}  // namespace
