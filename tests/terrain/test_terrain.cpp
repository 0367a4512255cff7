#include "cliffhop/terrain/terrain.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "cliffhop/core/error.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/site_file.hpp"

namespace {

using namespace cliffhop::terrain;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "cliffhop-test-terrain";
  fs::create_directories(d);
  return d / name;
}

const Terrain& smallCliff() {
  static const Terrain t = [] {
    CliffParams p;
    p.width_m = 6.0;
    p.height_m = 12.0;
    p.ledges_per_1000m2 = 20.0;
    p.sites.rating_spines = 24;
    p.sites.rating_resamples = 200;
    return generateCliff(p);
  }();
  return t;
}

TEST(Terrain, SavesAndLoadsBtAndOtWithItsSites) {
  const Terrain& t = smallCliff();
  for (const char* name : {"cliff.bt", "cliff.ot"}) {
    const fs::path p = scratch(name);
    t.save(p);
    EXPECT_TRUE(fs::exists(siteFilePath(p)));
    const Terrain u = Terrain::load(p);
    const auto a = t.stats();
    const auto b = u.stats();
    EXPECT_EQ(a.occupied_voxels, b.occupied_voxels) << name;
    EXPECT_EQ(a.grip_sites, b.grip_sites);
    EXPECT_EQ(a.usable_grip_sites, b.usable_grip_sites);
    EXPECT_EQ(a.bounds_min, b.bounds_min);
    EXPECT_EQ(a.bounds_max, b.bounds_max);
    EXPECT_EQ(u.heightField().heights(), t.heightField().heights());
    ASSERT_EQ(u.regionClasses().size(), 4U);
    EXPECT_EQ(u.regionClasses()[1].name, "rough");
    EXPECT_EQ(u.sites()[7].position, t.sites()[7].position);
  }
}

TEST(Terrain, LoadsAnOctreeWithoutSitesByDerivingThem) {
  const fs::path p = scratch("bare.bt");
  smallCliff().save(p);
  fs::remove(siteFilePath(p));
  SiteParams sp;
  sp.rating_spines = 24;
  sp.rating_resamples = 200;
  const Terrain u = Terrain::load(p, {}, sp);
  EXPECT_GT(u.sites().size(), 200U);
  EXPECT_EQ(u.regionClasses().size(), 1U);
  // The derived height field is the voxelised one: within a voxel of the original.
  const auto& a = smallCliff().heightField();
  const auto& b = u.heightField();
  for (double x = 0.5; x < 5.5; x += 0.7) {
    for (double z = 0.5; z < 11.5; z += 0.9) EXPECT_NEAR(a.height(x, z), b.height(x, z), 0.1);
  }
}

TEST(Terrain, ClearanceIsTheHopOptimisersQuery) {
  const Terrain& t = smallCliff();
  // The hop optimiser's HopRequest::terrain has exactly this type.
  const std::function<double(const Eigen::Vector3d&, Eigen::Vector3d*)> f = t.clearance();
  const double h = t.heightField().height(3.0, 6.0);
  Eigen::Vector3d g;
  const double d = f({3.0, h + 0.5, 6.0}, &g);
  EXPECT_GT(d, 0.0);
  EXPECT_LE(d, 0.5 + 1e-9);
  EXPECT_GT(g.y(), 0.0);
  EXPECT_LT(f({3.0, h - 0.2, 6.0}, nullptr), 0.0);
  EXPECT_TRUE(t.sphereCollides({3.0, h + 0.1, 6.0}, 0.15));
  EXPECT_FALSE(t.sphereCollides({3.0, h + 3.0, 6.0}, 0.15));
}

TEST(Terrain, SiteQueriesFindRatedSites) {
  const Terrain& t = smallCliff();
  std::vector<std::uint32_t> near;
  const auto& s = t.sites()[t.sites().size() / 2];
  t.siteIndex().radius(s.position, 1.0, near);
  EXPECT_GT(near.size(), 10U);
  EXPECT_EQ(t.siteIndex().nearest(s.position), static_cast<std::int64_t>(t.sites().size() / 2));
  EXPECT_EQ(t.ratingOf(s).force_mean, s.force_mean);
  const auto st = t.stats();
  EXPECT_GT(st.memory_bytes, 0U);
  EXPECT_GT(st.force_mean_max, st.force_mean_min);
}

TEST(Terrain, FailedSaveLeavesNothing) {
  const Terrain& t = smallCliff();
  EXPECT_THROW(t.save(scratch("no/dir/c.bt")), cliffhop::InputError);
  EXPECT_THROW(t.save(scratch("c.png")), cliffhop::InputError);
  EXPECT_FALSE(fs::exists(scratch("c.sites")));
  EXPECT_THROW((void)Terrain::load(scratch("missing.bt")), cliffhop::InputError);
}

TEST(Terrain, ASiteFileBesideAnotherOctreeIsRefused) {
  CliffParams other;
  other.width_m = 4.0;
  other.height_m = 6.0;
  other.sites.rating_spines = 24;
  other.sites.rating_resamples = 200;
  const fs::path a = scratch("a.bt");
  const fs::path b = scratch("b.bt");
  smallCliff().save(a);
  generateCliff(other).save(b);
  fs::copy_file(siteFilePath(b), siteFilePath(a), fs::copy_options::overwrite_existing);
  try {
    (void)Terrain::load(a);
    FAIL() << "the other terrain's sites were accepted";
  } catch (const cliffhop::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to another octree file"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("a.sites"), std::string::npos) << e.what();
  }
}

TEST(Terrain, AnOctreeWithBytesAfterItsTreeIsRefused) {
  const fs::path p = scratch("junk.bt");
  fs::remove(siteFilePath(p));
  smallCliff().save(p);
  fs::remove(siteFilePath(p));
  {
    std::ofstream out(p, std::ios::app | std::ios::binary);
    out << "junk";
  }
  try {
    (void)Terrain::load(p);
    FAIL() << "the appended bytes were dropped without a word";
  } catch (const cliffhop::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("4 bytes follow the end of its octree data"),
              std::string::npos)
        << e.what();
  }
}

TEST(Terrain, ALoadedTerrainBuildsItsOctreeWhenAskedAndSavesTheSame) {
  const fs::path p = scratch("lazy.bt");
  smallCliff().save(p);
  const Terrain u = Terrain::load(p);
  EXPECT_EQ(u.resolution(), smallCliff().resolution());
  EXPECT_EQ(u.octree().size(), smallCliff().octree().size());
  const fs::path q = scratch("lazy-again.bt");
  u.save(q);
  EXPECT_EQ(fs::file_size(q), fs::file_size(p));
  EXPECT_EQ(fs::file_size(siteFilePath(q)), fs::file_size(siteFilePath(p)));
}

TEST(Terrain, CorruptSiteFileIsAnError) {
  const fs::path p = scratch("corrupt.bt");
  smallCliff().save(p);
  fs::resize_file(siteFilePath(p), fs::file_size(siteFilePath(p)) - 10);
  EXPECT_THROW((void)Terrain::load(p), cliffhop::InputError);
}

}  // namespace

namespace {

// Whether \p p (a point of frame W) lies in the window [x0, x1] x [z0, z1].
bool within(const Eigen::Vector3d& p, double x0, double x1, double z0, double z1) {
  return p.x() >= x0 && p.x() <= x1 && p.z() >= z0 && p.z() <= z1;
}

TEST(Terrain, AWindowIsTheSameRockAsTheTerrainThere) {
  const Terrain& t = smallCliff();
  const double x0 = 1.0, x1 = 4.5, z0 = 2.0, z1 = 9.0;
  const Terrain w = t.window(x0, x1, z0, z1);

  // The sites: exactly those of the terrain in the window, rated the same.
  std::size_t expected = 0;
  for (const GripSite& s : t.sites()) expected += within(s.position, x0, x1, z0, z1) ? 1 : 0;
  ASSERT_GT(expected, 100u);
  ASSERT_EQ(w.sites().size(), expected);
  std::size_t k = 0;
  for (const GripSite& s : t.sites()) {
    if (!within(s.position, x0, x1, z0, z1)) continue;
    const GripSite& c = w.sites()[k++];
    EXPECT_EQ(c.position, s.position);
    EXPECT_EQ(c.force_mean, s.force_mean);
    EXPECT_EQ(c.usable, s.usable);
    EXPECT_EQ(w.regionClasses()[c.region].name, t.regionClasses()[s.region].name);
  }

  // The height field: the same heights and clearances inside, none beyond.
  const HeightField& f = w.heightField();
  EXPECT_GE(f.x0(), x0);
  EXPECT_LE(f.x0() + (f.nx() - 1) * f.spacing(), x1 + 1e-9);
  EXPECT_GE(f.z0(), z0);
  EXPECT_LE(f.z0() + (f.nz() - 1) * f.spacing(), z1 + 1e-9);
  EXPECT_GT(f.x0(), x0 - f.spacing());
  const cliffhop::SignedDistance whole = t.clearance(), part = w.clearance();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(2.0, 0.3, 4.0), Eigen::Vector3d(3.3, 0.1, 7.7),
                                   Eigen::Vector3d(1.6, -0.2, 2.9)}) {
    EXPECT_NEAR(f.height(p.x(), p.z()), t.heightField().height(p.x(), p.z()), 1e-6);
    EXPECT_NEAR(part(p, nullptr), whole(p, nullptr), 1e-6) << p.transpose();
  }

  // The octree: every occupied voxel of the terrain in the window, and nothing outside it.
  const octomap::OcTree& a = t.octree();
  const octomap::OcTree& b = w.octree();
  std::size_t inside = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    if (!a.isNodeOccupied(*it) || it.getSize() > a.getResolution() * 1.5) continue;
    const octomap::point3d c = it.getCoordinate();
    if (!within(Eigen::Vector3d(c.x(), c.y(), c.z()), x0, x1, z0, z1)) continue;
    ++inside;
    const octomap::OcTreeNode* n = b.search(c);
    ASSERT_NE(n, nullptr) << c;
    EXPECT_TRUE(b.isNodeOccupied(n));
  }
  EXPECT_GT(inside, 1000u);
  for (auto it = b.begin_leafs(), end = b.end_leafs(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const double half = 0.5 * it.getSize();
    EXPECT_TRUE(c.x() + half >= x0 && c.x() - half <= x1 && c.z() + half >= z0 &&
                c.z() - half <= z1)
        << c;
  }
}

TEST(Terrain, AWindowOutsideTheTerrainOrInvertedIsRefusedNamingItsBound) {
  const Terrain& t = smallCliff();
  const auto key = [&](double x0, double x1, double z0, double z1) {
    try {
      (void)t.window(x0, x1, z0, z1);
    } catch (const cliffhop::InputError& e) {
      return e.key();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(key(3.0, 2.0, 0.0, 5.0), "x_max_m");
  EXPECT_EQ(key(0.0, 3.0, 5.0, 5.0), "z_max_m");
  EXPECT_EQ(key(std::nan(""), 3.0, 0.0, 5.0), "x_min_m");
  EXPECT_EQ(key(0.0, 3.0, 0.0, 1e308 * 10.0), "z_max_m");
  EXPECT_EQ(key(50.0, 60.0, 0.0, 5.0), "x_min_m");  // beyond the terrain
  EXPECT_EQ(key(0.0, 3.0, 2.0, 2.01), "z_min_m");   // no two nodes of the height field
  EXPECT_EQ(key(0.0, 3.0, 0.0, 5.0), "accepted");
}

}  // namespace
