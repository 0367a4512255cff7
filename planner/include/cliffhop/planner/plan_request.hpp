#pragma once
/// \file plan_request.hpp
/// What to plan and how: the goal, the planner, what it minimises and its options. Declared
/// once (describe()), so a scenario file's `plan:` section reads into it, `cliffhop params`
/// lists it, and a plan file records the request it was made with (in its scenario).

#include <span>
#include <string>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/planner/climb_goal.hpp"

namespace cliffhop::planner {

/// Which planner makes the plan.
enum class PlannerKind {
  automatic,      ///< the best planner for any wall: stance_search
  fixed_gait,     ///< the paper's gait: each robot in turn hops hop_rise_m straight up
  stance_search,  ///< weighted A* over grip-site stances in segments of horizon_m (ours)
  rrt,            ///< OMPL's control planners on the same problem, a hop being a control
  kpiece,
  sst,
  est,
  pdst,
};
inline constexpr Choice<PlannerKind> kPlannerKindNames[] = {
    {"auto", PlannerKind::automatic},
    {"fixed-gait", PlannerKind::fixed_gait},
    {"stance-search", PlannerKind::stance_search},
    {"rrt", PlannerKind::rrt},
    {"kpiece", PlannerKind::kpiece},
    {"sst", PlannerKind::sst},
    {"est", PlannerKind::est},
    {"pdst", PlannerKind::pdst},
};

/// What the search minimises (an OMPL optimization objective).
enum class PlanObjective {
  propellant,  ///< [kg]
  time,        ///< [s]
  risk,        ///< sum over hops of -log P(the grip holds) [-]
  weighted,    ///< weights_ . (propellant, time, risk)
};
inline constexpr Choice<PlanObjective> kPlanObjectiveNames[] = {
    {"propellant", PlanObjective::propellant},
    {"time", PlanObjective::time},
    {"risk", PlanObjective::risk},
    {"weighted", PlanObjective::weighted},
};

/// What ends a climb.
enum class GoalKind {
  height,  ///< every robot goal_height_m above the start
  place,   ///< every robot's grip within goal_radius_m of (goal_x_m, goal_z_m) on the wall
};
inline constexpr Choice<GoalKind> kGoalKindNames[] = {
    {"height", GoalKind::height},
    {"place", GoalKind::place},
};

/// What to plan and how. Fields are declared (describe()), so a `plan:` section of a scenario
/// file reads into it and validate() names the field of a bad value (`plan.goal_height_m`).
struct PlanRequest {
  double goal_height_m{10.0};       ///< height every robot must reach above the start [m]
  GoalKind goal{GoalKind::height};  ///< what ends the climb
  /// The place of a place goal, frame W (x along the wall, z up) [m], and how near it every
  /// robot must grip [m].
  double goal_x_m{0.0};
  double goal_z_m{0.0};
  double goal_radius_m{2.0};
  PlannerKind planner{PlannerKind::automatic};
  PlanObjective objective{PlanObjective::propellant};  ///< what the search minimises
  /// Weights of propellant [1/kg], time [1/s] and risk [-] for PlanObjective::weighted.
  double weight_propellant_per_kg{1.0};
  double weight_time_per_s{0.0};
  double weight_risk{0.0};
  int hop_at_once{1};          ///< robots hopping at the same time
  double hop_rise_m{1.27};     ///< rise of a fixed-gait hop [m] (the paper: 1.27 m)
  double site_radius_m{0.35};  ///< how far from its ideal point a robot may grip [m]
  /// How far the search may move the formation's layout to find a valid start stance [m]; 0:
  /// anywhere along the foot of the cliff.
  double start_search_radius_m{0.0};
  double time_limit_s{0.0};      ///< stop the search after this long [s]; 0: the planner's own
  double horizon_m{4.0};         ///< stance search: progress of each committed segment [m]
  double heuristic_weight{3.0};  ///< stance search: w of weighted A* [-]
  bool dynamic_catch{false};     ///< also require every stance to survive a fall's snatch
  /// Seed of the sampling planners (OMPL's): the same seed, the same plan. The stance search
  /// and the fixed gait draw no random numbers.
  int seed{1};
  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("goal_height_m", s.goal_height_m, Bounds::open(0.0, 1e5), "m",
             "height every robot must reach above the start");
    v.choice("goal", s.goal, std::span<const Choice<GoalKind>>(kGoalKindNames),
             "what ends the climb: height (every robot goal_height_m above the start) or place "
             "(every robot's grip within goal_radius_m of goal_x_m, goal_z_m on the wall, "
             "reached by climbing, traversing or descending; the stance search only)");
    v.number("goal_x_m", s.goal_x_m, Bounds::closed(-1e5, 1e5), "m",
             "place goal: x of the place along the wall (frame W)");
    v.number("goal_z_m", s.goal_z_m, Bounds::closed(-1e5, 1e5), "m",
             "place goal: height z of the place (frame W)");
    v.number("goal_radius_m", s.goal_radius_m, Bounds::open(0.0, 1e4), "m",
             "place goal: how near the place every robot must grip (the formation must fit: "
             "the default 4 robots span 1.5 m)");
    v.choice("planner", s.planner, std::span<const Choice<PlannerKind>>(kPlannerKindNames),
             "auto (the best planner, on the flat wall and on a terrain alike: stance-search), "
             "fixed-gait (the paper's gait, the baseline), stance-search (weighted A* over "
             "stances) or one of OMPL's control planners: rrt, kpiece, sst, est, pdst");
    v.choice("objective", s.objective, std::span<const Choice<PlanObjective>>(kPlanObjectiveNames),
             "what the search minimises: propellant, time, risk or weighted");
    v.number("weight_propellant_per_kg", s.weight_propellant_per_kg, Bounds::nonNegative(), "1/kg",
             "weight of propellant for objective weighted");
    v.number("weight_time_per_s", s.weight_time_per_s, Bounds::nonNegative(), "1/s",
             "weight of time for objective weighted");
    v.number("weight_risk", s.weight_risk, Bounds::nonNegative(), "-",
             "weight of risk (-log P(grip holds) per hop) for objective weighted");
    v.integer("hop_at_once", s.hop_at_once, IntBounds{1, 7}, "robots hopping at the same time");
    v.number("hop_rise_m", s.hop_rise_m, Bounds::open(0.0, 100.0), "m", "rise of a fixed-gait hop");
    v.number("site_radius_m", s.site_radius_m, Bounds::open(0.0, 100.0), "m",
             "how far from its ideal point (and from its start) a robot may grip");
    v.number("start_search_radius_m", s.start_search_radius_m, Bounds::closed(0.0, 1e5), "m",
             "how far the planner may move the formation from positions_m to find a valid start "
             "stance; 0: anywhere along the foot of the cliff (the fixed gait starts where the "
             "formation is put)");
    v.number("time_limit_s", s.time_limit_s, Bounds::closed(0.0, 1e7), "s",
             "stop the search after this long; 0: none for stance-search, 10 s for OMPL's");
    v.number("horizon_m", s.horizon_m, Bounds::closed(0.0, 1e5), "m",
             "stance-search: progress of each committed segment; 0 searches the whole climb");
    v.number("heuristic_weight", s.heuristic_weight, Bounds::closed(1.0, 1e6), "-",
             "stance-search: w of weighted A* (1 is optimal within its moves)");
    v.integer("seed", s.seed, IntBounds{1, 2147483647},
              "seed of OMPL's sampling planners (rrt, kpiece, sst, est, pdst): the same seed, the "
              "same plan (the stance search and the fixed gait draw no random numbers)");
    v.flag("dynamic_catch", s.dynamic_catch,
           "also require every stance to survive the snatch of a fall (slower)");
  }

  /// Declared ranges, hop_at_once below the formation's \p robots, a weight > 0 for the
  /// weighted objective. InputError naming the field (`goal_height_m`; the scenario's check
  /// puts it under `plan.`).
  void validate(int robots) const;
  /// The goal the request names: its height, or its place.
  [[nodiscard]] ClimbGoal climbGoal() const;
  /// The planner's name as the CLI and plan files spell it ("stance-search").
  [[nodiscard]] std::string plannerName() const;
  /// The objective's name ("propellant", ...).
  [[nodiscard]] std::string objectiveName() const;
};

}  // namespace cliffhop::planner
