#pragma once
/// \file plan.hpp
/// A climb plan: the formation's starting stance and every hop, with its optimised thrust
/// profile, and the totals. Written by `cliffhop plan` as JSON and read back by
/// `cliffhop simulate`; the JSON carries the whole resolved scenario, so a plan file is all a
/// simulation needs (with the terrain file it names).

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/core/progress.hpp"
#include "cliffhop/dynamics/thrust_node.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::planner {

/// One hop of the plan.
struct PlannedHop {
  int robot{1};        ///< robot number, 1..N
  long from_site{-1};  ///< grip site index it leaves (-1: a point with no site)
  long to_site{-1};    ///< grip site index it lands on
  Eigen::Vector3d from_W{Eigen::Vector3d::Zero()};  ///< robot centre at take-off [m]
  Eigen::Vector3d to_W{Eigen::Vector3d::Zero()};    ///< robot centre at touchdown [m]
  double start_time{0.0};                           ///< since the start of the climb [s]
  double duration{0.0};                             ///< flight time [s]
  double propellant{0.0};                           ///< [kg]
  double mass_before{0.0};                          ///< robot mass at take-off [kg]
  /// Smallest ratio over the anchors of capacity to the load they would carry if this hop's
  /// robot failed to grip and hung from the tethers (>= 1: the formation holds it).
  double contingency_margin{0.0};
  std::vector<dynamics::ThrustNode> thrust;  ///< the optimised profile (linear between nodes)
  /// Optimiser that made the profile: "ipopt" (collocation), or "nlopt-slsqp" (shooting) for
  /// the few hops Ipopt does not converge on. JSON key "solver", optional ("ipopt").
  std::string solver{"ipopt"};
  /// The profile flown alone in the 6-DOF model, open-loop from the hop's start, the PD loop
  /// steering the engine (dynamics/hop_replay.hpp): how far it lands from to_W [m] and the
  /// worst angle between the body's axis and the commanded thrust [deg]. Large when the
  /// profile turns the thrust faster than the wheels can follow. Set by the exact solve of a
  /// terrain plan; JSON keys "flown_miss_m", "flown_pointing_error_deg", optional.
  std::optional<double> flown_miss;
  std::optional<double> flown_pointing_error_deg;
};

/// Totals of a plan.
struct PlanTotals {
  double height_climbed{0.0};           ///< rise of the formation's lowest robot [m]
  double time{0.0};                     ///< end of the last hop [s]
  std::vector<double> propellant_used;  ///< per robot [kg]
  std::vector<double> propellant_left;  ///< per robot [kg]
  double worst_contingency_margin{0.0};
};

/// A climb plan.
struct Plan {
  Scenario scenario{};
  std::string terrain_file;  ///< octree the plan was made on; empty: a flat wall
  std::string planner;       ///< name of the planner that made it
  std::string objective;     ///< propellant, time, risk or a mixture
  double goal_height{0.0};   ///< asked-for height of every robot's grip [m]
  /// Engaged spines of every grip on the flat wall (each holding microspines.capacity_mean):
  /// a grip holds GripCapacity::isotropic(wall_spines * capacity_mean, pull_off_fraction).
  /// Empty in plans made on a terrain, whose sites rate their own grips, and in plans written
  /// before the field existed (JSON key "wall_spines", optional).
  std::optional<double> wall_spines;
  std::vector<Eigen::Vector3d> start_W;  ///< robot centres at the start [m]
  std::vector<long> start_sites;         ///< their grip sites (-1 for none)
  std::vector<PlannedHop> hops;
  PlanTotals totals{};

  /// Fill \ref totals from the hops.
  void computeTotals();
};

/// How a planner's run ended.
enum class PlanStatus {
  solved,         ///< every robot reached the goal
  invalid_start,  ///< a robot has no usable site near its start, or the start stance fails
  no_route,       ///< the planner ran out of moves that keep the stance valid (see the reason)
  time_limit,     ///< the planner's time limit ended the search before it reached the goal
  unsolved_hops,  ///< the search's hops could not be solved exactly, even planned round
};
/// The names of PlanStatus in JSON and messages (`"status": "no_route"`).
inline constexpr Choice<PlanStatus> kPlanStatusNames[] = {
    {"solved", PlanStatus::solved},
    {"invalid_start", PlanStatus::invalid_start},
    {"no_route", PlanStatus::no_route},
    {"time_limit", PlanStatus::time_limit},
    {"unsolved_hops", PlanStatus::unsolved_hops},
};

/// What stops a climb that has no route.
enum class NoRouteCause {
  goal_above_sites,     ///< the goal is above every usable grip site (known without a search)
  place_without_sites,  ///< no usable grip site within the goal place's radius (likewise)
  sites_end,            ///< no usable grip site above the highest grip reached, below the goal
  bare_rock,            ///< bare rock beyond a hop's reach above the highest grip reached
  refused_moves,        ///< usable rock within reach, but the formation's rules refuse the moves
};

/// "goal_above_sites", "place_without_sites", "sites_end", "bare_rock" or "refused_moves".
[[nodiscard]] const char* toString(NoRouteCause cause) noexcept;

/// The evidence of a climb with no route: how high the formation got and what stopped it.
struct NoRoute {
  /// The highest any robot of the formation gripped, over every stance the search reached,
  /// above the start's lowest site [m].
  double highest_m{0.0};
  /// Which constraint stops it: bare rock beyond a hop's reach, or the rule that refused the
  /// most moves (a tether taut in flight, the contingency, ...).
  std::string reason;
  /// The band of the wall that blocks the way, frame W heights [m]: from the highest grip
  /// reached to the lowest usable site above it, when that is beyond a hop's reach; nothing
  /// when usable rock is within reach and a rule of the formation, not the rock, stops it.
  std::optional<std::array<double, 2>> blocked_z_m;
  NoRouteCause cause{NoRouteCause::refused_moves};
};

/// The outcome of a planner.
struct PlanResult {
  PlanStatus status{PlanStatus::no_route};
  std::string reason;  ///< when not solved: where the planner stopped and why
  Plan plan;           ///< the hops planned (up to where it stopped, when not solved)
  /// Hops the search planned round: no exact solve made them, or flown they took a tether of
  /// their robot taut (ClimbRules::flown_slack).
  int repairs{0};
  /// Where the planning time went [s], for a plan made by searches (planClimb; none for the
  /// fixed gait): the stance searches, and the hops solved exactly with their flown paths
  /// checked, repairs' re-solves included; and how many exact solves that was.
  std::optional<double> search_s;
  std::optional<double> exact_s;
  std::size_t exact_solves{0};
  /// When status is no_route (or time_limit): how far the search got, and what stopped it.
  std::optional<NoRoute> no_route;
  [[nodiscard]] bool solved() const { return status == PlanStatus::solved; }
};

/// The plan as JSON (schema "cliffhop_plan": 1).
[[nodiscard]] nlohmann::ordered_json toJson(const Plan& plan);

/// Read a plan; InputError naming \p source and the JSON path of a bad field.
[[nodiscard]] Plan planFromJson(const nlohmann::json& j, const std::string& source);

/// Read a plan file; InputError for a missing or unreadable file or a bad field.
[[nodiscard]] Plan loadPlan(const std::filesystem::path& path);

}  // namespace cliffhop::planner
