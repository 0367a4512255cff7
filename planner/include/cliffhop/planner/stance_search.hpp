#pragma once
/// \file stance_search.hpp
/// Search over the stance graph (Bretl): a node is an assignment of grip sites to the robots,
/// an edge a hop of one robot (or n together) to a usable site within reach that keeps the
/// stance valid. The climb is set up for OMPL (ompl/climb_setup.hpp) and solved by the planner
/// named in the options: our weighted-A* stance search (ompl/stance_search_planner.hpp), whose
/// admissible heuristic — the distance each robot still has to go times the least cost per
/// metre of the hop table — reaches climbs of hundreds of hops, or one of OMPL's control
/// planners, which sample hops and do not.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cliffhop/core/progress.hpp"
#include "cliffhop/planner/climb_goal.hpp"
#include "cliffhop/planner/climb_problem.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/hop_cost_model.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"
#include "cliffhop/planner/start_stance.hpp"

namespace cliffhop::planner {

/// Options of the search.
struct SearchOptions {
  SearchObjective objective{};
  /// The planner: "stance-search" (ours, weighted A* in receding-horizon segments) or one of
  /// OMPL's control planners "rrt", "kpiece", "sst", "est", "pdst" (ompl/climb_setup.hpp).
  std::string planner{"stance-search"};
  /// Give up after this long [s]; 0: 1e6 s for stance-search, 10 s else. A PathCheck's time
  /// (the hops planClimb solves as segments are committed) counts.
  double time_limit{0.0};
  double heuristic_weight{3.0};  ///< w of weighted A*: a segment costs at most w times the best
  double horizon{4.0};           ///< progress per committed segment [m]; 0: all at once
  std::size_t max_expansions{20000};  ///< stances a segment may expand before it gives up
  /// Seed of OMPL's sampling planners: the seed of every random number generator the search
  /// makes, so the same seed gives the same path (when the search ends by solving, not by the
  /// clock).
  std::uint32_t seed{1};
  /// The rules of the moves: reach, least rise, candidates, which robots may hop and how many
  /// together, the stance rules and the hops not to take. The search lets at least
  /// rules.hop_at_once of the robots farthest from the goal hop (rules.lowest_robots is
  /// raised to it).
  ClimbRules rules{};
};

/// A stance and the hops into it.
struct SearchStep {
  std::vector<std::uint32_t> stance;  ///< site per robot after the step
  std::vector<int> robots;            ///< robots that hopped (0-based; none for the start)
  std::vector<HopCost> costs;         ///< the hop table's cost of each robot's hop
  double contingency_margin{0.0};     ///< of the stance the hops left from
};

/// What a check of a search's path answers (searchStances' \p check).
struct PathVerdict {
  std::size_t refused{0};  ///< index in the path of the first step refused; 0: none is
  std::size_t resume{0};   ///< index of the stance to search on from when one is (< refused)
  std::vector<std::uint64_t> ban;  ///< hops (hopKey) the search must not take from here on
  bool stop{false};                ///< give up: the search ends before the refused step
};

/// A check of a search's path as the stance search commits it, segment by segment: given the
/// start and every step committed so far (their costs left empty), it answers which step, if
/// any, cannot be flown. The search then plans round it from the stance the check names.
using PathCheck = std::function<PathVerdict(const std::vector<SearchStep>& path)>;

/// The outcome of a search.
struct SearchResult {
  PlanStatus status{PlanStatus::no_route};
  std::string reason;            ///< when not: where the search got stuck and why
  std::string planner;           ///< which planner ran
  std::vector<SearchStep> path;  ///< from the start stance to the goal (or as far as it got)
  std::size_t expansions{0};     ///< stances expanded (stance-search)
  std::size_t generated{0};      ///< successor stances checked (stance-search)
  double best_height{0.0};       ///< highest lowest-robot height of the path [m]
  /// Highest grip of any robot over the stances searched (stance-search) or on the path,
  /// frame W [m].
  double top_z{0.0};
  /// When the search fails: the coarse route has no way from the start to the goal
  /// (ClimbProblem::cutOff), and how high it lets the formation go, frame W [m]
  /// (ClimbProblem::reachableTopZ).
  bool cut_off{false};
  double reachable_top_z{0.0};
  double seconds{0.0};           ///< time the planner ran [s]
  bool stopped_by_check{false};  ///< the path check said stop (searchStances' check)
  /// Why moves were refused, most frequent first: the search's view of where it is stuck.
  std::vector<std::pair<std::string, std::size_t>> rejections;
  [[nodiscard]] bool solved() const { return status == PlanStatus::solved; }
};

/// Search for stances from \p start until every robot's site is at \p goal: a height above the
/// start's lowest site (along the coarse route on a real cliff), or within a place's radius. \p
/// stop, when given, ends the search early when it returns true; \p progress hears of the height
/// reached and the stances expanded (stance-search). \p check, when given, sees the path as the
/// stance search commits it (PathCheck; the other planners ignore it). Throws InputError for
/// options out of range or an unknown planner.
[[nodiscard]] SearchResult searchStances(const Scenario& scenario, const SiteSource& sites,
                                         const HopCostModel& costs,
                                         const std::vector<std::uint32_t>& start,
                                         const ClimbGoal& goal, const SearchOptions& options,
                                         const std::function<bool()>& stop = {},
                                         const ProgressFn& progress = {},
                                         const PathCheck& check = {});
/// The search to \p goal_height [m] above the start.
[[nodiscard]] inline SearchResult searchStances(const Scenario& scenario, const SiteSource& sites,
                                                const HopCostModel& costs,
                                                const std::vector<std::uint32_t>& start,
                                                double goal_height, const SearchOptions& options,
                                                const std::function<bool()>& stop = {},
                                                const ProgressFn& progress = {},
                                                const PathCheck& check = {}) {
  return searchStances(scenario, sites, costs, start, ClimbGoal::ofHeight(goal_height), options,
                       stop, progress, check);
}

/// A plan from a search path: every hop solved exactly (exact_hop.hpp) at the robot's mass;
/// the hops of one step start together, the next step when the last of them has landed. Their
/// flown paths are not checked (ClimbRules::flown_slack): there is no search here to plan round
/// a hop; planClimb does.
[[nodiscard]] PlanResult planFromSearch(const Scenario& scenario, const SiteSource& sites,
                                        const SearchResult& search, double goal_height,
                                        const std::string& planner_name,
                                        const std::string& objective_name);

/// Hops planClimb bans and plans round before it gives up.
inline constexpr int kMaxRepairs = 100;

/// Search and solve: searchStances, then every hop of its path solved exactly
/// (planFromSearch's hops); a hop that cannot be solved, or whose flown path takes a tether of
/// its robot taut (ClimbRules::flown_slack, solveExactHop's flown path, tautAlongFlights), is
/// banned and the search goes on from a few stances before it, up to \p max_repairs times. The
/// plan's totals count every hop; a height goal is measured from \p start's lowest site
/// throughout (the plan's goal_height: for a place, its centre's height above that site). A goal
/// no search can reach (above every usable site; a place with none) is a no-route at once.
/// \p progress hears of the search and then of the exact hops solved.
[[nodiscard]] PlanResult planClimb(const Scenario& scenario, const SiteSource& sites,
                                   const HopCostModel& costs,
                                   const std::vector<std::uint32_t>& start, const ClimbGoal& goal,
                                   const SearchOptions& options, const std::string& objective_name,
                                   int max_repairs = kMaxRepairs, const ProgressFn& progress = {});
/// The climb to \p goal_height [m] above the start.
[[nodiscard]] inline PlanResult planClimb(const Scenario& scenario, const SiteSource& sites,
                                          const HopCostModel& costs,
                                          const std::vector<std::uint32_t>& start,
                                          double goal_height, const SearchOptions& options,
                                          const std::string& objective_name,
                                          int max_repairs = kMaxRepairs,
                                          const ProgressFn& progress = {}) {
  return planClimb(scenario, sites, costs, start, ClimbGoal::ofHeight(goal_height), options,
                   objective_name, max_repairs, progress);
}

/// Start places planFromStarts tries before it answers that there is no route.
inline constexpr int kStartsTried = 3;

/// The climb from the foot of the cliff: planClimb from the start stance findStartStance finds
/// with \p start_search; when the search from it finds no route, again from the next start at
/// least start_search.avoid_radius_m from those tried, up to \p starts of them (a start in a
/// pocket of the rock, its arcs blocked all round, says nothing of the wall a few metres
/// along). The answer is the first plan that reaches the goal or stops for another reason (the
/// time limit, hops that cannot be solved), else the attempt that climbed highest;
/// invalid_start when no start stance stands. Its search and exact-solve times and solves
/// count every attempt.
[[nodiscard]] PlanResult planFromStarts(const Scenario& scenario, const SiteSource& sites,
                                        const HopCostModel& costs, const ClimbGoal& goal,
                                        const SearchOptions& options, StartSearch start_search,
                                        const std::string& objective_name,
                                        int starts = kStartsTried, const ProgressFn& progress = {});

}  // namespace cliffhop::planner
