#include "cliffhop/terrain/cliff.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <string>

#include "cliffhop/core/check_fields.hpp"

namespace {

using namespace cliffhop::terrain;

/// A small cliff with a quick rating, for unit tests.
CliffParams small(double w = 8.0, double h = 20.0) {
  CliffParams p;
  p.width_m = w;
  p.height_m = h;
  p.sites.rating_spines = 24;
  p.sites.rating_resamples = 200;
  return p;
}

std::string keyOf(const CliffParams& p) {
  try {
    p.validate();
  } catch (const cliffhop::InputError& e) {
    return e.key();
  }
  return "";
}

TEST(Cliff, SameSeedSameCliffOtherSeedOtherCliff) {
  const CliffParams p = small();
  const Terrain a = generateCliff(p);
  const Terrain b = generateCliff(p);
  ASSERT_EQ(a.sites().size(), b.sites().size());
  for (std::size_t i = 0; i < a.sites().size(); ++i) {
    ASSERT_EQ(a.sites()[i].position, b.sites()[i].position);
    ASSERT_EQ(a.sites()[i].region, b.sites()[i].region);
  }
  EXPECT_EQ(a.heightField().heights(), b.heightField().heights());
  CliffParams q = p;
  q.seed = 2;
  EXPECT_NE(generateCliff(q).heightField().heights(), a.heightField().heights());
}

TEST(Cliff, WallFrameAndOctree) {
  CliffParams p = small();
  p.relief_m = 0.2;
  const Terrain t = generateCliff(p);
  const auto s = t.stats();
  EXPECT_NEAR(s.resolution, 0.1, 1e-12);
  EXPECT_NEAR(s.bounds_min.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.bounds_max.x(), 8.0, 1e-9);
  EXPECT_NEAR(s.bounds_min.z(), 0.0, 1e-9);
  EXPECT_NEAR(s.bounds_max.z(), 20.0, 1e-9);
  EXPECT_GE(s.occupied_voxels, 80U * 200U);  // at least one voxel a column
  // Every site lies within a voxel of the surface, with a unit outward normal.
  for (const auto& g : t.sites()) {
    EXPECT_NEAR(g.normal.norm(), 1.0, 1e-9);
    EXPECT_GT(g.normal.y(), 0.0);
    EXPECT_LE(g.position.y(), t.heightField().height(g.position.x(), g.position.z()) + 0.06);
    ASSERT_NE(t.octree().search(g.position.x(), g.position.y(), g.position.z()), nullptr);
  }
}

TEST(Cliff, SlopeLeansTheWall) {
  CliffParams p = small();
  p.slope_deg = 60.0;
  p.relief_m = 0.0;
  p.ledges_per_1000m2 = p.overhangs_per_1000m2 = p.cracks_per_1000m2 = p.slabs_per_1000m2 = 0.0;
  const Terrain t = generateCliff(p);
  const double cot = 1.0 / std::tan(60.0 * cliffhop::kDegToRad);
  EXPECT_NEAR(t.heightField().height(4.0, 10.05) - t.heightField().height(4.0, 0.05), -10.0 * cot,
              1e-4);
  for (const auto& g : t.sites()) EXPECT_NEAR(g.slope, 60.0 * cliffhop::kDegToRad, 1e-3);
}

TEST(Cliff, OverhangsAreWeakAndSlabsUnusable) {
  CliffParams p = small();
  p.slope_deg = 115.0;  // the whole wall leans out 25 deg
  p.relief_m = 0.0;
  p.ledges_per_1000m2 = p.overhangs_per_1000m2 = p.cracks_per_1000m2 = p.slabs_per_1000m2 = 0.0;
  p.rough_fraction = p.fine_fraction = 0.0;  // all ordinary rock
  const Terrain over = generateCliff(p);
  ASSERT_FALSE(over.sites().empty());
  for (const auto& g : over.sites()) {
    // The weight pulls the hooks partly off the rock: a fifth of the shear capacity.
    EXPECT_LT(g.weight_capacity, 0.25 * g.shear_capacity);
  }
  p.slope_deg = 150.0;  // 60 deg beyond vertical: a roof
  const Terrain roof = generateCliff(p);
  for (const auto& g : roof.sites()) {
    EXPECT_FALSE(g.usable) << g.position.transpose() << " n " << g.normal.transpose() << " w "
                           << g.weight_capacity << " s " << g.shear_capacity;
  }
  p.slope_deg = 90.0;
  const Terrain wall = generateCliff(p);
  EXPECT_GT(wall.stats().usable_grip_sites, 0.9 * static_cast<double>(wall.sites().size()));

  CliffParams q = small(12.0, 40.0);
  q.slabs_per_1000m2 = 10.0;
  const Terrain t = generateCliff(q);
  const auto st = t.stats();
  ASSERT_GT(st.sites_per_class[kClassSlab][0], 0U);
  EXPECT_EQ(st.sites_per_class[kClassSlab][1], 0U);
  EXPECT_EQ(t.regionClasses()[kClassSlab].rating.shear_capacity, 0.0);
  EXPECT_GT(t.regionClasses()[kClassRough].rating.shear_capacity,
            t.regionClasses()[kClassRock].rating.shear_capacity);
}

TEST(Cliff, FeaturesMakeLedgesAndRegions) {
  CliffParams p = small(20.0, 50.0);
  p.ledges_per_1000m2 = 10.0;
  p.cracks_per_1000m2 = 5.0;
  const Terrain t = generateCliff(p);
  int floors = 0, roofs = 0;
  for (const auto& g : t.sites()) {
    if (g.slope < 45.0 * cliffhop::kDegToRad) ++floors;
    if (g.slope > 100.0 * cliffhop::kDegToRad) ++roofs;
  }
  EXPECT_GT(floors, 0);  // ledge tops
  EXPECT_GT(roofs, 0);   // their overhanging undersides
  const auto st = t.stats();
  for (std::size_t c = 0; c < st.sites_per_class.size(); ++c) {
    if (c != kClassSlab) {
      EXPECT_GT(st.sites_per_class[c][0], 0U) << c;
    }
  }
  EXPECT_LT(st.usable_grip_sites, st.grip_sites);
}

TEST(Cliff, BadParametersNameTheKey) {
  CliffParams p = small();
  p.resolution_m = 0.0;
  EXPECT_EQ(keyOf(p), "resolution_m");
  p = small();
  p.width_m = -3.0;
  EXPECT_EQ(keyOf(p), "width_m");
  p = small();
  p.height_m = std::nan("");
  EXPECT_EQ(keyOf(p), "height_m");
  p = small();
  p.resolution_m = 0.001;  // 1.6e8 columns
  EXPECT_EQ(keyOf(p), "resolution_m");
  p = small();
  p.rough_fraction = 0.7;
  p.fine_fraction = 0.5;
  EXPECT_EQ(keyOf(p), "fine_fraction");
  p = small();
  p.slab.fractal_dimension = 3.5;
  EXPECT_EQ(keyOf(p), "slab.fractal_dimension");
  p = small();
  p.sites.spacing = 0.0;
  EXPECT_EQ(keyOf(p), "sites.spacing_m");
  EXPECT_THROW((void)generateCliff(p), cliffhop::InputError);
  EXPECT_EQ(keyOf(CliffParams{}), "");
}

TEST(Cliff, ReportsProgress) {
  double last = -1.0;
  bool monotone = true;
  (void)generateCliff(small(4.0, 8.0), {}, [&](double f, const std::string&) {
    monotone = monotone && f >= last;
    last = f;
  });
  EXPECT_TRUE(monotone);
  EXPECT_EQ(last, 1.0);
}

}  // namespace
