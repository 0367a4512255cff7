#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/stance_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/start_stance.hpp"
#include "masked_wall.hpp"

namespace cliffhop::planner {
namespace {

using ::testing::HasSubstr;

const HopCostModel& marsTable() {
  static const HopCostModel m = [] {
    HopTableGrid g;
    g.rise_min = 0.25;
    g.rise_max = 2.0;
    g.rise_step = 0.25;
    g.across_max = 1.0;
    g.across_step = 0.25;
    g.mass_levels = 2;
    return HopCostModel(dynamics::RobotParams{}, dynamics::GravityField::uniform(3.71),
                        hop::HopLimits{}, g);
  }();
  return m;
}

struct Wall {
  Scenario scenario = defaultScenario();
  FlatWallSites sites{-0.5, 2.0, -0.2, 12.0, 0.05, formation::GripCapacity::isotropic(45.0, 0.1)};
  std::vector<std::uint32_t> start;
  Wall() {
    std::string why;
    start = layoutStance(scenario, sites, 0.05, why);
  }
};

// The flat wall y = 0 with a ridge across it: a half-cylinder of \p ridge_m radius along x at
// height \p z_m, so that the rock stands out to y = ridge_m there. The sites under the ridge
// are unusable.
class RidgeWall final : public SiteSource {
 public:
  RidgeWall(double ridge_m, double z_m, double x1_m)
      : wall_(-1.0, x1_m, -0.2, z_m + 3.0, 0.05, formation::GripCapacity::isotropic(45.0, 0.1)),
        ridge_(ridge_m),
        z_(z_m) {
    for (std::size_t i = 0; i < wall_.size(); ++i) {
      PlannerSite site = wall_.site(i);
      site.usable = std::abs(site.position.z() - z_) >= ridge_;
      sites_.push_back(site);
    }
  }
  [[nodiscard]] std::size_t size() const override { return sites_.size(); }
  [[nodiscard]] const PlannerSite& site(std::size_t i) const override { return sites_[i]; }
  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override {
    wall_.near(p, radius, out);
  }
  [[nodiscard]] std::optional<SignedDistance> clearance() const override {
    return [this](const Eigen::Vector3d& p, Eigen::Vector3d*) {
      return std::min(p.y(), std::hypot(p.y(), p.z() - z_) - ridge_);
    };
  }

 private:
  FlatWallSites wall_;
  std::vector<PlannerSite> sites_;
  double ridge_, z_;
};

TEST(StanceSearch, AnArcBowedAwayFromARidgeClearsItWhereTheChordDoesNot) {
  // From z = 1.9 to 3.1 m over a ridge standing 0.2 m out at z = 2.5 m: the chord between the
  // robot centres (0.15 m off the wall) passes through it; an arc bowed 0.3 m out passes 0.25
  // m clear. A ridge standing 0.5 m out blocks both.
  const Scenario s = defaultScenario();
  for (const double ridge : {0.2, 0.5}) {
    const RidgeWall wall(ridge, 2.5, 3.0);
    std::string why;
    const auto start = layoutStance(s, wall, 0.05, why);
    ASSERT_FALSE(start.empty()) << why;
    const std::uint32_t from = *wall.nearestUsable(Eigen::Vector3d(2.5, 0.0, 1.9), 0.01);
    const std::uint32_t to = *wall.nearestUsable(Eigen::Vector3d(2.5, 0.0, 3.1), 0.01);
    ClimbRules chord_only;
    chord_only.arc_bulge = 0.0;
    const ClimbProblem bowed(s, wall, marsTable(), start, 3.0);
    const ClimbProblem chord(s, wall, marsTable(), start, 3.0, chord_only);
    // Until the search allows bowed arcs, the chord alone is screened.
    std::string why_chord, why_bowed;
    EXPECT_FALSE(bowed.hop(from, to, &why_chord).has_value()) << ridge;
    EXPECT_EQ(why_chord, "the hop's arc hits the terrain");
    bowed.allowBowedArcs(true);
    chord.allowBowedArcs(true);
    EXPECT_FALSE(chord.hop(from, to).has_value()) << ridge;  // no bulge allowed at all
    EXPECT_EQ(bowed.hop(from, to, &why_bowed).has_value(), ridge < 0.5) << ridge << why_bowed;
  }
}

TEST(StanceSearch, ClimbsAFlatWallCheaperThanTheFixedGait) {
  const Wall w;
  SearchOptions o;
  const SearchResult r = searchStances(w.scenario, w.sites, marsTable(), w.start, 5.0, o);
  ASSERT_TRUE(r.solved()) << r.reason;
  EXPECT_GE(r.best_height, 5.0);
  // Every step moves one robot up, and every stance on the path is a valid one.
  const StanceChecker check(w.scenario, w.sites);
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    int moved = 0;
    for (std::size_t i = 0; i < r.path[k].stance.size(); ++i)
      moved += r.path[k].stance[i] != r.path[k - 1].stance[i];
    EXPECT_EQ(moved, 1);
    EXPECT_TRUE(check.check(r.path[k].stance, 3.0, 0).valid());
  }
  const PlanResult plan =
      planFromSearch(w.scenario, w.sites, r, 5.0, "stance-search", "propellant");
  ASSERT_TRUE(plan.solved()) << plan.reason;
  const PlanResult gait = planFixedGait(w.scenario, w.sites, 5.0);
  ASSERT_TRUE(gait.solved()) << gait.reason;
  double searched = 0.0, fixed = 0.0;
  for (double p : plan.plan.totals.propellant_used) searched += p;
  for (double p : gait.plan.totals.propellant_used) fixed += p;
  // Longer hops cost less per metre: the search uses them where the tethers allow.
  EXPECT_LT(searched, fixed);
  EXPECT_GE(plan.plan.totals.height_climbed, 5.0);
  EXPECT_GE(plan.plan.totals.worst_contingency_margin, 1.0);
}

// A climb of 3 m keeps to its band of the wall: on a wall 300 m tall it searches the same
// stances as on one of 12 m, and makes only the sites of the band.
TEST(StanceSearch, AShortClimbUpATallWallSearchesOnlyItsBand) {
  const Wall w;
  const FlatWallSites tall(-0.5, 2.0, -0.2, 300.0, 0.05,
                           formation::GripCapacity::isotropic(45.0, 0.1));
  std::string why;
  const std::vector<std::uint32_t> start = layoutStance(w.scenario, tall, 0.05, why);
  ASSERT_EQ(start, w.start) << why;  // the grids share their lower rows, index for index
  const SearchResult a = searchStances(w.scenario, w.sites, marsTable(), w.start, 3.0, {});
  const SearchResult b = searchStances(w.scenario, tall, marsTable(), start, 3.0, {});
  ASSERT_TRUE(a.solved()) << a.reason;
  ASSERT_TRUE(b.solved()) << b.reason;
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t k = 0; k < a.path.size(); ++k) EXPECT_EQ(a.path[k].stance, b.path[k].stance);
  // The band: 3 m of climb and the margin above it (20 m), of a wall of 300 m.
  EXPECT_LT(tall.sitesMade(), tall.size() / 8);
  EXPECT_GT(tall.sitesMade(), 0U);
}

// The table with sideways and downward hops as well (the default's extent, coarser in mass).
const HopCostModel& traverseTable() {
  static const HopCostModel m = [] {
    HopTableGrid g;
    g.rise_max = 2.0;
    g.mass_levels = 2;
    return HopCostModel(dynamics::RobotParams{}, dynamics::GravityField::uniform(3.71),
                        hop::HopLimits{}, g);
  }();
  return m;
}

TEST(StanceSearch, ARouteThatExistsOnlyRoundASlabIsFound) {
  // Bare rock from 3 to 5.5 m high across the wall, thicker than a hop reaches (1.8 m), but for
  // a gap from x = 3.5 to 5.5 m; the formation starts at x 0 to 1.5 m, left of the gap: the
  // only way up is a traverse to it, with hops sideways and down as well as up.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-0.5, 6.5, -0.2, 10.0, 0.1,
                              {{-1.0, 3.5, 3.0, 5.5}, {5.5, 7.0, 3.0, 5.5}});
  std::string why;
  const auto start = layoutStance(s, wall, 0.06, why);
  ASSERT_FALSE(start.empty()) << why;
  const SearchResult r = searchStances(s, wall, traverseTable(), start, 7.0, SearchOptions{});
  ASSERT_TRUE(r.solved()) << r.reason;
  // Every robot passed the slab's height, and so went through the gap.
  for (std::size_t robot = 0; robot < start.size(); ++robot) {
    bool through = false;
    for (const SearchStep& step : r.path) {
      const Eigen::Vector3d& p = wall.site(step.stance[robot]).position;
      // The gap's edge columns (x = 3.5 and 5.5 m) are rock that holds too.
      through = through || (p.z() > 3.0 + 1e-6 && p.z() < 5.5 - 1e-6 && p.x() > 3.5 - 1e-6 &&
                            p.x() < 5.5 + 1e-6);
    }
    EXPECT_TRUE(through) << "robot " << robot + 1;
  }
}

TEST(StanceSearch, ABandOfBareRockAcrossTheWallIsNoRouteWithItsBand) {
  // Bare rock across the whole wall from z = 4 to 8 m: the formation gets to the band and no
  // further. The answer says how high it got and which band stops it.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 4.0, -0.2, 12.0, 0.1, {{-2.0, 5.0, 4.0, 8.0}});
  std::string why;
  const auto start = layoutStance(s, wall, 0.06, why);
  ASSERT_FALSE(start.empty()) << why;
  const PlanResult r =
      planClimb(s, wall, marsTable(), start, 10.0, SearchOptions{}, "propellant", 0);
  EXPECT_EQ(r.status, PlanStatus::no_route) << r.reason;
  ASSERT_TRUE(r.no_route.has_value());
  EXPECT_NEAR(r.no_route->highest_m, 4.0, 0.11);
  ASSERT_TRUE(r.no_route->blocked_z_m.has_value()) << r.no_route->reason;
  EXPECT_NEAR((*r.no_route->blocked_z_m)[0], 4.0, 0.11);
  EXPECT_NEAR((*r.no_route->blocked_z_m)[1], 8.0, 0.11);
  EXPECT_THAT(r.no_route->reason, HasSubstr("bare rock"));
  EXPECT_THAT(r.reason, HasSubstr("no way up: the formation climbs to"));
}

TEST(StanceSearch, TheBandThatStopsEveryRouteIsTheFirstGapAcrossTheWallDeeperThanAHop) {
  // Usable rock to 4.5 m, one row at 5.5 m, then nothing to 9 m: the gaps are 1 m and 3.5 m,
  // and the first deeper than a hop of 1.8 m is from the row to 9 m, however high the
  // formation got below it.
  const test::MaskedWall wall(-1.0, 4.0, -0.2, 12.0, 0.1,
                              {{-2.0, 5.0, 4.5, 5.45}, {-2.0, 5.0, 5.55, 9.0}});
  const auto band = bareBandAbove(wall, 0.0, 10.0, 1.8);
  ASSERT_TRUE(band.has_value());
  EXPECT_NEAR((*band)[0], 5.5, 1e-6);
  EXPECT_NEAR((*band)[1], 9.0, 0.11);
  // A hop of 4 m crosses it; the goal below it is not blocked by it.
  EXPECT_FALSE(bareBandAbove(wall, 0.0, 10.0, 4.0).has_value());
  EXPECT_FALSE(bareBandAbove(wall, 0.0, 5.0, 1.8).has_value());
  // A patch of usable rock inside the band, on one side only, splits it into gaps of 1.5 m
  // and 2 m: the band that stops every route starts at the patch.
  const test::MaskedWall patched(-1.0, 4.0, -0.2, 12.0, 0.1,
                                 {{-2.0, 5.0, 4.5, 5.45},
                                  {-2.0, 5.0, 5.55, 6.95},
                                  {0.0, 5.0, 6.95, 7.05},
                                  {-2.0, 5.0, 7.05, 9.0}});
  const auto split = bareBandAbove(patched, 0.0, 10.0, 1.8);
  ASSERT_TRUE(split.has_value());
  EXPECT_NEAR((*split)[0], 7.0, 1e-6);
  EXPECT_NEAR((*split)[1], 9.0, 0.11);
}

TEST(StanceSearch, AStartInAPocketOfTheRockIsLeftForAnotherPlaceAlongTheFoot) {
  // The best place along the foot (lowest, nearest the layout) is a pocket: bare rock above it
  // beyond a hop's reach and bare rock beside it wider than a hop, the rest of the wall open
  // from x = 5 m. From the pocket there is no route; from the foot farther along there is.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 9.0, -0.2, 8.0, 0.1,
                              {{-2.0, 5.0, 2.0, 8.5}, {2.2, 5.0, -1.0, 2.5}});
  const StartStance first = findStartStance(s, wall, StartSearch{});
  ASSERT_TRUE(first.found()) << first.reason;
  for (std::uint32_t site : first.sites) ASSERT_LT(wall.site(site).position.x(), 2.2);

  const PlanResult once = planFromStarts(s, wall, marsTable(), ClimbGoal::ofHeight(5.0),
                                         SearchOptions{}, StartSearch{}, "propellant", 1);
  EXPECT_EQ(once.status, PlanStatus::no_route) << once.reason;

  const PlanResult r = planFromStarts(s, wall, marsTable(), ClimbGoal::ofHeight(5.0),
                                      SearchOptions{}, StartSearch{}, "propellant");
  ASSERT_TRUE(r.solved()) << r.reason;
  for (const Eigen::Vector3d& c : r.plan.start_W) EXPECT_GE(c.x(), 5.0 - 1e-9);
  for (const PlannedHop& h : r.plan.hops) EXPECT_GE(h.to_W.x(), 5.0 - 1e-9) << "robot " << h.robot;
}

TEST(StanceSearch, ProgressTellsOfTheHeightTheStancesAndTheHopsSolved) {
  // The stance search solves each segment's hops as it commits it: every report tells of the
  // height reached of the goal, the stances expanded and the hops solved exactly so far, each
  // share in [0, 1] and growing, the hops solved never fewer; the last, after the last segment,
  // counts every hop of the plan.
  const Wall w;
  std::vector<std::pair<double, std::string>> heard;
  const PlanResult r = planClimb(
      w.scenario, w.sites, marsTable(), w.start, 3.0, SearchOptions{}, "propellant", kMaxRepairs,
      [&heard](double f, const std::string& what) { heard.emplace_back(f, what); });
  ASSERT_TRUE(r.solved()) << r.reason;
  ASSERT_EQ(r.repairs, 0);  // so the hops solved are the plan's
  ASSERT_FALSE(heard.empty());
  std::vector<double> shares;
  std::vector<long> solved;
  for (const auto& [f, what] : heard) {
    EXPECT_GE(f, 0.0) << what;
    EXPECT_LE(f, 1.0) << what;
    EXPECT_EQ(what.rfind("search: ", 0), 0U) << what;
    EXPECT_THAT(what, HasSubstr("stances expanded"));
    const std::size_t at = what.find(" hops solved exactly");
    ASSERT_NE(at, std::string::npos) << what;
    const std::size_t comma = what.rfind(", ", at);
    ASSERT_NE(comma, std::string::npos) << what;
    solved.push_back(std::stol(what.substr(comma + 2, at - comma - 2)));
    shares.push_back(f);
  }
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_GE(shares.back(), 0.9);  // the last segment reaches the goal
  EXPECT_TRUE(std::is_sorted(solved.begin(), solved.end()));
  EXPECT_EQ(solved.back(), static_cast<long>(r.plan.hops.size()));
}

TEST(StanceSearch, APlannerWithoutSegmentsTellsOfTheExactHopsAfterItsSearch) {
  // OMPL's sampling planners hand over the whole path: its hops are solved after the search,
  // one report before each step's hops, from 0 and growing.
  const Wall w;
  SearchOptions o;
  o.planner = "rrt";
  o.time_limit = 10.0;
  std::vector<std::pair<double, std::string>> heard;
  const PlanResult r =
      planClimb(w.scenario, w.sites, marsTable(), w.start, 1.0, o, "propellant", kMaxRepairs,
                [&heard](double f, const std::string& what) { heard.emplace_back(f, what); });
  ASSERT_TRUE(r.solved()) << r.reason;
  std::vector<double> exact;
  for (const auto& [f, what] : heard) {
    if (what.rfind("exact hops: ", 0) == 0) exact.push_back(f);
  }
  ASSERT_FALSE(exact.empty());
  EXPECT_EQ(exact.front(), 0.0);
  EXPECT_TRUE(std::is_sorted(exact.begin(), exact.end()));
  EXPECT_LE(exact.size(), r.plan.hops.size());  // one before each step, of one hop or more
}

TEST(StanceSearch, AStepTheCheckRefusesIsPlannedRoundFromWhereItBacksUp) {
  // A check of the committed path refuses the last step of the first path of five stances or
  // more it sees and bans its hop, backing up two stances: the search keeps the stances before
  // those, searches on round the ban, and reaches the goal without the hop.
  const Wall w;
  SearchOptions o;
  o.horizon = 1.0;  // segments of a metre: the goal is several of them
  std::vector<std::vector<SearchStep>> seen;
  std::size_t refusing = 0, refused = 0, resume = 0;  // the check that refused, what, whence
  std::uint64_t banned = 0;
  const PathCheck check = [&](const std::vector<SearchStep>& path) {
    seen.push_back(path);
    PathVerdict v;
    if (refused == 0 && path.size() >= 5) {
      refusing = seen.size() - 1;
      refused = path.size() - 1;
      resume = refused - 2;
      const SearchStep& step = path[refused];
      const auto r = static_cast<std::size_t>(step.robots.at(0));
      banned = hopKey(path[refused - 1].stance[r], step.stance[r]);
      v.refused = refused;
      v.resume = resume;
      v.ban = {banned};
    }
    return v;
  };
  const SearchResult r =
      searchStances(w.scenario, w.sites, marsTable(), w.start, 3.0, o, {}, {}, check);
  ASSERT_TRUE(r.solved()) << r.reason;
  ASSERT_GT(refused, 0U);
  ASSERT_GE(seen.size(), refusing + 2);  // a segment round the refused step, at least
  // Every later check sees the stances up to the resume point unchanged.
  for (std::size_t c = refusing + 1; c < seen.size(); ++c) {
    ASSERT_GT(seen[c].size(), resume);
    for (std::size_t k = 0; k <= resume; ++k) {
      EXPECT_EQ(seen[c][k].stance, seen[refusing][k].stance) << "check " << c << ", stance " << k;
    }
  }
  // The path the search returns is the one the last check saw, without the banned hop.
  ASSERT_EQ(r.path.size(), seen.back().size());
  for (std::size_t k = 1; k < r.path.size(); ++k) {
    EXPECT_EQ(r.path[k].stance, seen.back()[k].stance) << k;
    for (int robot : r.path[k].robots) {
      const auto rs = static_cast<std::size_t>(robot);
      EXPECT_NE(hopKey(r.path[k - 1].stance[rs], r.path[k].stance[rs]), banned) << k;
    }
  }
  EXPECT_FALSE(r.stopped_by_check);
}

TEST(StanceSearch, ACheckThatSaysStopEndsTheSearchBeforeTheStepItRefuses) {
  const Wall w;
  SearchOptions o;
  o.horizon = 1.0;
  const PathCheck check = [](const std::vector<SearchStep>& path) {
    PathVerdict v;
    if (path.size() > 2) {
      v.refused = 2;
      v.stop = true;
    }
    return v;
  };
  const SearchResult r =
      searchStances(w.scenario, w.sites, marsTable(), w.start, 3.0, o, {}, {}, check);
  EXPECT_FALSE(r.solved());
  EXPECT_TRUE(r.stopped_by_check);
  ASSERT_EQ(r.path.size(), 2U);  // the start and the one step before the refused
  EXPECT_EQ(r.path.front().stance, w.start);
}

TEST(StanceSearch, AWallWithoutAPlaceToStartSaysSo) {
  // Every site bare: no start stance anywhere, and the answer is that, not a search.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 4.0, -0.2, 4.0, 0.1, {{-2.0, 5.0, -1.0, 5.0}});
  const PlanResult r = planFromStarts(s, wall, marsTable(), ClimbGoal::ofHeight(3.0),
                                      SearchOptions{}, StartSearch{}, "propellant");
  EXPECT_EQ(r.status, PlanStatus::invalid_start);
  EXPECT_THAT(r.reason, HasSubstr("no valid start stance"));
  EXPECT_TRUE(r.plan.hops.empty());
}

// Where each robot ends a plan: its last landing, or its start if it never hops [m].
std::vector<Eigen::Vector3d> endsOf(const Plan& plan) {
  std::vector<Eigen::Vector3d> at = plan.start_W;
  for (const PlannedHop& h : plan.hops) at[static_cast<std::size_t>(h.robot - 1)] = h.to_W;
  return at;
}

TEST(StanceSearch, APlaceIsReachedByTraversingAndDescending) {
  // The formation grips 6 to 7.5 m up, 4 m along; the place is 1 m up at x = 0.5 m. Every
  // robot must end within 2 m of it (along the wall), which takes hops sideways and down.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 8.0, -0.2, 9.0, 0.1, {});
  std::string why;
  const auto start = layoutStance(s, wall, 0.06, why, Eigen::Vector3d(4.0, 0.0, 6.0));
  ASSERT_FALSE(start.empty()) << why;
  const ClimbGoal goal = ClimbGoal::ofPlace(0.5, 1.0, 2.0);
  // Hops whose flown paths take a tether taut are planned round, as for any climb.
  const PlanResult r =
      planClimb(s, wall, traverseTable(), start, goal, SearchOptions{}, "propellant");
  ASSERT_TRUE(r.solved()) << r.reason;
  for (const Eigen::Vector3d& c : endsOf(r.plan)) {
    // The sites are within the radius; the robot centres stand off them by its radius in y.
    EXPECT_LE(std::hypot(c.x() - 0.5, c.z() - 1.0), 2.0 + 1e-9) << c.transpose();
  }
  std::size_t down = 0;
  for (const PlannedHop& h : r.plan.hops) down += h.to_W.z() < h.from_W.z() - 0.1 ? 1 : 0;
  EXPECT_GT(down, 0u);
  EXPECT_LT(r.plan.goal_height, 0.0);  // the place's centre is below the start
}

TEST(StanceSearch, APlaceWithoutAUsableSiteIsNoRouteAtOnce) {
  // Bare rock for 3 m round the place: no search can get a robot there.
  const Scenario s = defaultScenario();
  const test::MaskedWall wall(-1.0, 8.0, -0.2, 9.0, 0.1, {{2.0, 8.0, 3.0, 9.5}});
  std::string why;
  const auto start = layoutStance(s, wall, 0.06, why);
  ASSERT_FALSE(start.empty()) << why;
  const PlanResult r = planClimb(s, wall, traverseTable(), start, ClimbGoal::ofPlace(5.0, 7.0, 1.5),
                                 SearchOptions{}, "propellant", 0);
  EXPECT_EQ(r.status, PlanStatus::no_route);
  ASSERT_TRUE(r.no_route.has_value());
  EXPECT_EQ(r.no_route->cause, NoRouteCause::place_without_sites);
  EXPECT_THAT(r.reason, HasSubstr("no usable grip site lies within the place (5, 7) within 1.5 m"));
  EXPECT_TRUE(r.plan.hops.empty());
}

TEST(StanceSearch, ABannedHopIsNeverTakenAndPlanClimbSolvesEveryHop) {
  // planClimb bans a hop whose exact solve fails and searches on without it: the search must
  // honour the ban. Ban the first hop of a free search; the next search takes another.
  const Wall w;
  const SearchOptions o;
  const SearchResult free = searchStances(w.scenario, w.sites, marsTable(), w.start, 3.0, o);
  ASSERT_TRUE(free.solved()) << free.reason;
  ASSERT_GE(free.path.size(), 2u);
  const int r = free.path[1].robots.front();
  const auto ru = static_cast<std::size_t>(r);
  const std::uint64_t first = hopKey(free.path[0].stance[ru], free.path[1].stance[ru]);
  SearchOptions banned = o;
  banned.rules.banned_hops = {first};
  const SearchResult again = searchStances(w.scenario, w.sites, marsTable(), w.start, 3.0, banned);
  ASSERT_TRUE(again.solved()) << again.reason;
  for (std::size_t k = 1; k < again.path.size(); ++k) {
    for (int q : again.path[k].robots) {
      const auto qu = static_cast<std::size_t>(q);
      EXPECT_NE(hopKey(again.path[k - 1].stance[qu], again.path[k].stance[qu]), first) << k;
    }
  }
  // On the flat wall every hop solves: planClimb is the search and its exact hops.
  const PlanResult plan =
      planClimb(w.scenario, w.sites, marsTable(), w.start, 3.0, o, "propellant");
  ASSERT_TRUE(plan.solved()) << plan.reason;
  EXPECT_EQ(plan.repairs, 0);
  EXPECT_EQ(plan.plan.hops.size(), free.path.size() - 1);
  EXPECT_GE(plan.plan.totals.height_climbed, 3.0);
}

// The length robot r's tethers need at most, flying hop \p h of \p plan from the stance it
// leaves (the plan's hops before it), to stay slack [m]; solved as planClimb solves it, with its
// tethers held slack (ClimbRules::hold_tethers_slack) or not.
double flownSpan(const Scenario& s, const SiteSource& sites, const Plan& plan, std::size_t h,
                 bool held = false) {
  std::vector<std::uint32_t> stance;
  for (long site : plan.start_sites) stance.push_back(static_cast<std::uint32_t>(site));
  for (std::size_t k = 0; k < h; ++k) {
    stance[static_cast<std::size_t>(plan.hops[k].robot - 1)] =
        static_cast<std::uint32_t>(plan.hops[k].to_site);
  }
  const PlannedHop& hop = plan.hops[h];
  const int r = hop.robot - 1;
  std::vector<Eigen::Vector3d> centres;
  for (std::uint32_t site : stance) centres.push_back(sites.robotCentre(site, s.robot.radius()));
  const std::vector<int> movers{r};
  const std::vector<hop::TetherReach> reach =
      held ? tethersHeldSlack(s.tethers, centres, movers, r, s.tethers.rest_length - kReachMargin)
           : std::vector<hop::TetherReach>{};
  std::string why;
  std::vector<Eigen::Vector3d> path;
  const auto again = solveExactHop(s, sites, r, stance[static_cast<std::size_t>(r)],
                                   static_cast<std::uint32_t>(hop.to_site), hop.mass_before, 0.0,
                                   why, nullptr, &path, reach);
  EXPECT_TRUE(again) << why;
  EXPECT_NEAR(again->propellant, hop.propellant, 1e-12) << "not the plan's hop";
  const std::vector<std::vector<Eigen::Vector3d>> paths{path};
  const auto taut = tautAlongFlights(s.tethers, centres, movers, paths, kFlownPathInterval, 0.0);
  return taut ? taut->span : 0.0;
}

// Three robots in a chain of tethers on the flat wall, laid out at its foot.
struct ChainOfThree {
  Scenario scenario = [] {
    Scenario s = defaultScenario();
    s.tethers.topology = formation::TetherTopology::kChain;
    s.formation.robots = 3;
    s.formation.positions.clear();
    s.resolve();
    return s;
  }();
  FlatWallSites sites{-0.5, 4.0, -0.2, 8.0, 0.05, formation::GripCapacity::isotropic(45.0, 0.1)};
  std::string why;
  std::vector<std::uint32_t> start = layoutStance(scenario, sites, 0.05, why);
  /// The rules with the hops solved free of their tethers, the flown-path check alone refusing
  /// those that take one taut.
  SearchOptions flown_free = [] {
    SearchOptions o;
    o.rules.hold_tethers_slack = false;
    return o;
  }();

  /// The most length any hop of \p plan needs its tethers to have to stay slack (flownSpan,
  /// each solved \p held or free, as it was planned) [m].
  [[nodiscard]] double worstSpan(const Plan& plan, bool held = false) const {
    double worst = 0.0;
    for (std::size_t h = 0; h < plan.hops.size(); ++h) {
      worst = std::max(worst, flownSpan(scenario, sites, plan, h, held));
    }
    return worst;
  }
};

TEST(StanceSearch, EveryHopIsFlownWithItsTethersSlackOrPlannedRound) {
  // Three robots in a chain on the flat wall. The search keeps each flying robot's tether
  // within its rest length along the chord of the hop, and lands some robots with a tether at
  // its rest length: flown free, the hop's arc comes into the site past the chord and takes the
  // tether taut by millimetres. Checked along the flown paths, those hops are planned round,
  // and every hop of the plan is flown with its tethers slack.
  const ChainOfThree c;
  ASSERT_EQ(c.start.size(), 3u) << c.why;
  const Scenario& s = c.scenario;
  const FlatWallSites& sites = c.sites;
  const std::vector<std::uint32_t>& start = c.start;
  const double rest = s.tethers.rest_length;
  SearchOptions unchecked;
  unchecked.rules.flown_slack = -1.0;
  const PlanResult loose = planClimb(s, sites, marsTable(), start, 4.0, unchecked, "propellant");
  ASSERT_TRUE(loose.solved()) << loose.reason;
  EXPECT_EQ(loose.repairs, 0);
  const double loose_worst = c.worstSpan(loose.plan);
  EXPECT_GT(loose_worst, rest);         // taut...
  EXPECT_LT(loose_worst, rest + 0.02);  // ...by less than 2 cm: flown as solved
  const PlanResult checked =
      planClimb(s, sites, marsTable(), start, 4.0, c.flown_free, "propellant");
  ASSERT_TRUE(checked.solved()) << checked.reason;
  EXPECT_GT(checked.repairs, 0);
  EXPECT_LE(c.worstSpan(checked.plan), rest);
  EXPECT_GE(checked.plan.totals.height_climbed, 4.0);
}

TEST(StanceSearch, HopsSolvedWithTheirTethersHeldSlackNeedNoneOfTheRepairs) {
  // The chain of three again, its hops solved with each flying robot held within reach of its
  // gripping neighbours (the default): the hops that flown free took a tether taut are now made
  // within reach, at some more propellant, and none is planned round.
  const ChainOfThree c;
  ASSERT_EQ(c.start.size(), 3u) << c.why;
  const PlanResult loose =
      planClimb(c.scenario, c.sites, marsTable(), c.start, 4.0, c.flown_free, "propellant");
  ASSERT_TRUE(loose.solved()) << loose.reason;
  ASSERT_GT(loose.repairs, 0);
  const PlanResult held =
      planClimb(c.scenario, c.sites, marsTable(), c.start, 4.0, SearchOptions{}, "propellant");
  ASSERT_TRUE(held.solved()) << held.reason;
  EXPECT_EQ(held.repairs, 0);
  EXPECT_EQ(held.exact_solves, held.plan.hops.size());
  EXPECT_LE(c.worstSpan(held.plan, true), c.scenario.tethers.rest_length);
  EXPECT_GE(held.plan.totals.height_climbed, 4.0);
}

TEST(StanceSearch, AClimbWithNoRepairsLeftStopsBeforeTheHopItCannotFly) {
  // The chain of three on the flat wall, flown free, needs hops planned round (above); allowed
  // none, the climb stops at the first refused hop and says why, its plan the hops before it, each
  // flown with its tethers slack.
  const ChainOfThree c;
  ASSERT_EQ(c.start.size(), 3u) << c.why;
  const PlanResult r =
      planClimb(c.scenario, c.sites, marsTable(), c.start, 4.0, c.flown_free, "propellant", 0);
  EXPECT_EQ(r.status, PlanStatus::unsolved_hops);
  EXPECT_EQ(r.repairs, 0);
  EXPECT_THAT(r.reason, HasSubstr("0 hops could not be solved exactly; the last: "));
  EXPECT_THAT(r.reason, HasSubstr(std::string(kTautInFlight)));
  EXPECT_LE(c.worstSpan(r.plan), c.scenario.tethers.rest_length);
  EXPECT_LT(r.plan.totals.height_climbed, 4.0);
}

TEST(StanceSearch, TimeObjectiveIsFasterThanPropellantObjective) {
  const Wall w;
  // Plain A* (weight 1) is optimal within its moves: each objective wins on its own measure.
  SearchOptions prop;
  prop.heuristic_weight = 1.0;
  prop.max_expansions = 300000;
  SearchOptions time = prop;
  time.objective = SearchObjective{0.0, 1.0, 0.0};
  const SearchResult a = searchStances(w.scenario, w.sites, marsTable(), w.start, 1.5, prop);
  const SearchResult b = searchStances(w.scenario, w.sites, marsTable(), w.start, 1.5, time);
  ASSERT_TRUE(a.solved()) << a.reason << " after " << a.expansions;
  ASSERT_TRUE(b.solved()) << b.reason;
  double ta = 0.0, tb = 0.0;
  for (const auto& s : a.path)
    for (const auto& c : s.costs) ta += c.flight_time;
  for (const auto& s : b.path)
    for (const auto& c : s.costs) tb += c.flight_time;
  EXPECT_LE(tb, ta * (1 + 1e-9));
  double pa = 0.0, pb = 0.0;
  for (const auto& s : a.path)
    for (const auto& c : s.costs) pa += c.propellant;
  for (const auto& s : b.path)
    for (const auto& c : s.costs) pb += c.propellant;
  EXPECT_LE(pa, pb * (1 + 1e-9));
}

TEST(StanceSearch, SaysWhereItGotStuck) {
  Wall w;
  // Sites end at 12 m; the goal is above them.
  const SearchResult r =
      searchStances(w.scenario, w.sites, marsTable(), w.start, 20.0, SearchOptions{});
  EXPECT_FALSE(r.solved());
  EXPECT_THAT(r.reason, HasSubstr("stuck at height"));
  EXPECT_GT(r.best_height, 10.0) << r.reason;
}

}  // namespace
}  // namespace cliffhop::planner
