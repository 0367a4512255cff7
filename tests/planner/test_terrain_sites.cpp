// A generated cliff as the planner's site source: where a robot rests at a grip, and a climb
// planned on it with every hop solved exactly.
#include "cliffhop/planner/terrain_sites.hpp"

#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/stance_search.hpp"
#include "cliffhop/planner/start_stance.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/microspine_model.hpp"

namespace cliffhop::planner {
namespace {

std::shared_ptr<const terrain::Terrain> smallCliff() {
  static const auto t = [] {
    terrain::CliffParams cp;
    cp.width_m = 12.0;
    cp.height_m = 24.0;
    cp.seed = 3;
    return std::make_shared<const terrain::Terrain>(
        terrain::generateCliff(cp, defaultScenario().microspines));
  }();
  return t;
}

TEST(TerrainSites, ARobotRestsWhereItsSphereClearsTheRock) {
  const Scenario s = defaultScenario();
  const double r = s.robot.radius();
  const TerrainSites sites(smallCliff(), s.robot.mass, r, s.body.surface_gravity);
  const TerrainSites bare(smallCliff(), s.robot.mass, 0.0, s.body.surface_gravity);
  const auto clearance = sites.clearance();
  ASSERT_TRUE(clearance);
  std::size_t pushed = 0, inside_without = 0;
  for (std::size_t i = 0; i < sites.size(); i += 7) {
    const PlannerSite& p = sites.site(i);
    EXPECT_GE(p.standoff, 0.0);
    if (p.standoff > 0.5 * r) {
      EXPECT_FALSE(p.usable) << i;
    }
    EXPECT_EQ(bare.site(i).standoff, 0.0);
    // Within 1 mm of resting against the rock (or at the 0.5 m cap, in a crack).
    const double d = (*clearance)(sites.robotCentre(i, r), nullptr);
    if (p.standoff < 0.5) {
      EXPECT_GE(d, r - 1.5e-3) << i;
    }
    if (p.standoff > 0.0) ++pushed;
    if ((*clearance)(bare.robotCentre(i, r), nullptr) < r - 1e-3) ++inside_without;
  }
  // The relief is rough at the robot's scale: one radius out along the normal, many spheres
  // would sit in the rock.
  EXPECT_GT(inside_without, 0u);
  EXPECT_GE(pushed, inside_without);
}

TEST(TerrainSites, TheSearchClimbsAGeneratedCliffAndEveryHopSolvesExactly) {
  const Scenario s = defaultScenario();
  const TerrainSites sites(smallCliff(), s.robot.mass, s.robot.radius(), s.body.surface_gravity);
  hop::HopLimits limits;
  limits.touchdown_speed_max = s.microspines.touchdown_speed_max;
  const HopCostModel table(s.robot, dynamics::GravityField::of(s.body), limits);
  std::string why;
  const auto start = layoutStance(s, sites, 0.35, why);
  ASSERT_FALSE(start.empty()) << why;
  const SearchResult found = searchStances(s, sites, table, start, 8.0, SearchOptions{});
  ASSERT_TRUE(found.solved()) << found.reason;
  const PlanResult plan = planFromSearch(s, sites, found, 8.0, "stance-search", "propellant");
  ASSERT_TRUE(plan.solved()) << plan.reason;
  EXPECT_GE(plan.plan.totals.height_climbed, 8.0 - 0.35);
  // Each exact hop is flown alone in the 6-DOF model: the plan says how far it lands from its
  // site open-loop (the PD loop lagging the thrust's turns), and most land within centimetres.
  std::size_t close = 0;
  for (const PlannedHop& h : plan.plan.hops) {
    EXPECT_GT(h.propellant, 0.0);
    EXPECT_GE(h.contingency_margin, 1.0);
    ASSERT_TRUE(h.flown_miss && h.flown_pointing_error_deg);
    EXPECT_GE(*h.flown_miss, 0.0);
    close += *h.flown_miss < 0.05 ? 1 : 0;
  }
  EXPECT_GT(close, plan.plan.hops.size() / 2);
}

// The statics' grip with a terrain rating's capacities and friction cone holds exactly what
// the terrain says the rating holds.
TEST(TerrainSites, TheStaticsGripOfARatingIsTerrainsHolds) {
  terrain::GripRating rating;
  rating.shear_capacity = 30.0;
  rating.pull_off_capacity = 3.0;
  rating.friction = 0.15;
  const formation::GripCapacity g{rating.shear_capacity, rating.pull_off_capacity, rating.friction};
  EXPECT_EQ(g.cone, 0.15);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  int agree = 0;
  for (int i = 0; i < 20000; ++i) {
    Eigen::Vector3d f(u(rng) * 0.2, u(rng) * 0.1, u(rng));
    if (i % 7 == 0) f.y() = 0.0;
    if (g.holds(f) == terrain::holds(rating, f)) ++agree;
  }
  EXPECT_EQ(agree, 20000);
  EXPECT_EQ(g.utilisation({5, 0, -10}), formation::GripCapacity::kInf);  // outside the hooks' cone
}

}  // namespace
}  // namespace cliffhop::planner
