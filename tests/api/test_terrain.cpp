#include "cliffhop/api/terrain.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "cliffhop/api/climb_planner.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop {
namespace {

using ::testing::HasSubstr;

std::string keyOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(ApiTerrain, TheDefaultIsThePapersFlatWall) {
  const Terrain t;
  EXPECT_TRUE(t.isFlatWall());
  ASSERT_TRUE(t.wallSpines().has_value());
  EXPECT_EQ(*t.wallSpines(), 30.0);
  const planner::Scenario s = planner::defaultScenario();
  const auto sites = t.sites(s, 10.0, 0.05);
  // Every site holds 30 spines of the scenario's skin, up to 5 m above the goal.
  const double shear = 30.0 * s.microspines.capacity_mean;
  double z_top = -1e9;
  for (std::size_t i = 0; i < sites->size(); ++i) {
    z_top = std::max(z_top, sites->site(i).position.z());
    EXPECT_NEAR(sites->site(i).grip.shear, shear, 1e-9);
  }
  EXPECT_NEAR(z_top, 15.0, 0.05 + 1e-9);
  EXPECT_FALSE(sites->clearance().has_value());
}

TEST(ApiTerrain, FlatWallErrorsNameTheField) {
  EXPECT_EQ(keyOf([] { (void)Terrain::flatWall(0.0); }), "terrain.spines_per_grip");
  EXPECT_EQ(keyOf([] { (void)Terrain::flatWall(std::nan("")); }), "terrain.spines_per_grip");
  EXPECT_EQ(keyOf([] { (void)Terrain::flatWall(30.0, -1.0); }), "terrain.top_m");
  const Terrain wall = Terrain::flatWall(12.0, 4.0);
  EXPECT_EQ(*wall.wallSpines(), 12.0);
  const auto sites = wall.sites(planner::defaultScenario(), 100.0);
  double z_top = -1e9;
  for (std::size_t i = 0; i < sites->size(); ++i) {
    z_top = std::max(z_top, sites->site(i).position.z());
  }
  EXPECT_LE(z_top, 4.0 + 1e-9);  // the given top, not the goal's
}

TEST(ApiTerrain, AGeneratedCliffSavesAndLoadsWithItsSites) {
  TerrainSpec spec;
  spec.width_m = 4.0;
  spec.height_m = 6.0;
  spec.seed = 3;
  Terrain t = Terrain::generate(spec);
  ASSERT_FALSE(t.isFlatWall());
  EXPECT_FALSE(t.wallSpines().has_value());
  EXPECT_TRUE(t.file().empty());
  const auto dir = std::filesystem::temp_directory_path() / "cliffhop-test-api-terrain";
  std::filesystem::create_directories(dir);
  const auto path = dir / "cliff.bt";
  t.save(path);
  EXPECT_EQ(t.file(), path);
  const Terrain back = Terrain::load(path);
  EXPECT_EQ(back.cliff()->sites().size(), t.cliff()->sites().size());
  const planner::Scenario s = planner::defaultScenario();
  EXPECT_EQ(back.sites(s, 3.0)->size(), t.cliff()->sites().size());
  EXPECT_TRUE(back.sites(s, 3.0)->clearance().has_value());
  std::filesystem::remove_all(dir);
}

TEST(ApiTerrain, AWindowOfACliffIsTheSameClimbAsTheCliff) {
  // A 16 m wide cliff and its 8 m wide left part: the formation climbs 3 m at its left, the
  // same rock, so the same plan hop for hop (the coarse route's cells lie on the wall's own
  // lattice, not the terrain's extent or its first site).
  TerrainSpec spec;
  spec.width_m = 16.0;
  spec.height_m = 12.0;
  spec.seed = 2;
  const Terrain whole = Terrain::generate(spec);
  const Terrain part = whole.window(0.0, 8.0, 0.0, 12.0);
  ASSERT_LT(part.cliff()->sites().size(), whole.cliff()->sites().size() * 6 / 10);
  const planner::Scenario s = planner::defaultScenario();
  PlanRequest request;
  request.goal_height_m = 3.0;
  const PlanResult a = ClimbPlanner(s, whole).plan(request);
  const PlanResult b = ClimbPlanner(s, part).plan(request);
  ASSERT_TRUE(a.solved()) << a.reason;
  ASSERT_TRUE(b.solved()) << b.reason;
  ASSERT_EQ(a.plan.hops.size(), b.plan.hops.size());
  for (std::size_t h = 0; h < a.plan.hops.size(); ++h) {
    EXPECT_EQ(a.plan.hops[h].robot, b.plan.hops[h].robot) << h;
    EXPECT_NEAR((a.plan.hops[h].to_W - b.plan.hops[h].to_W).norm(), 0.0, 1e-12) << h;
    EXPECT_NEAR(a.plan.hops[h].propellant, b.plan.hops[h].propellant, 1e-12) << h;
  }
  try {
    (void)Terrain().window(0.0, 1.0, 0.0, 1.0);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "terrain");
  }
}

TEST(ApiTerrain, TheFlatWallIsNoFileToSave) {
  Terrain t;
  try {
    t.save("never.bt");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("flat wall"));
  }
  EXPECT_FALSE(std::filesystem::exists("never.bt"));
}

TEST(ApiTerrain, AMissingFileIsAnInputError) {
  EXPECT_THROW((void)Terrain::load("/nonexistent/cliff.bt"), InputError);
}

}  // namespace
}  // namespace cliffhop
