#pragma once
/// \file stance_search.hpp
/// Informed search over the stance graph (Bretl): a node is an assignment of grip sites to the
/// robots, an edge a hop of one robot (or n together) to a usable site within reach that keeps
/// the stance valid. Weighted A* with an admissible heuristic — the height each robot still has
/// to climb times the least cost per metre of the hop table — reaches climbs of hundreds of
/// hops, where blind sampling does not. The OMPL planner class (stance_planner.hpp) runs it.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/hop_cost_model.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/planner/site_source.hpp"
#include "cliffhop/planner/stance_checker.hpp"

namespace cliffhop::planner {

/// What the search minimises; the weights of a mixture (all three may be non-zero).
struct SearchObjective {
  double propellant{1.0};  ///< weight of propellant [1/kg]
  double time{0.0};        ///< weight of time [1/s]
  double risk{0.0};        ///< weight of risk: -log P(the grip holds), summed over hops [-]
  /// Cost of one hop of \p cost landing on a site gripped with probability \p p_grip.
  [[nodiscard]] double of(const HopCost& cost, double p_grip) const;
};

/// Options of the search.
struct SearchOptions {
  SearchObjective objective{};
  double heuristic_weight{3.0};  ///< w of weighted A*: the plan costs at most w times the best
  double reach{1.8};             ///< farthest hop considered [m]
  double min_rise{0.3};          ///< shortest rise a hop must gain [m] (no sideways shuffles)
  int candidates_per_robot{8};   ///< sites tried per robot and expansion, best first
  /// Only the lowest robots of a stance may hop (a climbing formation keeps together, and the
  /// search stays narrow enough for climbs of hundreds of hops).
  int lowest_robots{2};
  int hop_at_once{1};                 ///< robots hopping together (1: one at a time)
  std::size_t max_expansions{50000};  ///< give up after expanding this many stances
  StanceOptions stance{};
};

/// A stance and the hop into it.
struct SearchStep {
  std::vector<std::uint32_t> stance;  ///< site per robot after the hop
  int robot{-1};                      ///< robot that hopped (0-based; -1 for the start)
  HopCost cost{};                     ///< the hop table's cost of the hop
  double contingency_margin{0.0};     ///< of the stance the hop left from
};

/// The outcome of a search.
struct SearchResult {
  bool solved{false};
  std::string reason;            ///< when not: where the search got stuck and why
  std::vector<SearchStep> path;  ///< from the start stance to the goal
  std::size_t expansions{0};     ///< stances expanded
  std::size_t generated{0};      ///< successor stances checked
  double best_height{0.0};       ///< highest lowest-robot height reached [m]
  /// Why successors were rejected, most frequent first: the search's view of where it is stuck.
  std::vector<std::pair<std::string, std::size_t>> rejections;
};

/// Search for stances from \p start until every robot's site is \p goal_height [m] above the
/// start's lowest site. \p stop, when given, ends the search early when it returns true.
[[nodiscard]] SearchResult searchStances(const Scenario& scenario, const SiteSource& sites,
                                         const HopCostModel& costs,
                                         const std::vector<std::uint32_t>& start,
                                         double goal_height, const SearchOptions& options,
                                         const std::function<bool()>& stop = {});

/// A plan from a search path: every hop solved exactly (exact_hop.hpp) at the robot's mass,
/// one after the other.
[[nodiscard]] PlanResult planFromSearch(const Scenario& scenario, const SiteSource& sites,
                                        const SearchResult& search, double goal_height,
                                        const std::string& planner_name,
                                        const std::string& objective_name);

}  // namespace cliffhop::planner
