#include "cliffhop/api/climb_planner.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "cliffhop/core/error.hpp"
#include "cliffhop/dynamics/gravity.hpp"
#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/planner/stance_search.hpp"
#include "cliffhop/planner/start_stance.hpp"

namespace cliffhop {
namespace {

planner::SearchObjective weightsOf(const PlanRequest& r) {
  switch (r.objective) {
    case PlanObjective::propellant:
      return {1.0, 0.0, 0.0};
    case PlanObjective::time:
      return {0.0, 1.0, 0.0};
    case PlanObjective::risk:
      return {0.0, 0.0, 1.0};
    case PlanObjective::weighted:
      break;
  }
  return {r.weight_propellant_per_kg, r.weight_time_per_s, r.weight_risk};
}

}  // namespace

ClimbPlanner::ClimbPlanner(const Scenario& scenario, const Terrain& terrain)
    : scenario_(scenario), terrain_(terrain) {
  scenario_.resolve();
}

ClimbPlanner::~ClimbPlanner() = default;
ClimbPlanner::ClimbPlanner(ClimbPlanner&&) noexcept = default;
ClimbPlanner& ClimbPlanner::operator=(ClimbPlanner&&) noexcept = default;

const planner::HopCostModel& ClimbPlanner::hopCosts() {
  if (!table_) {
    hop::HopLimits limits;
    limits.touchdown_speed_max = scenario_.microspines.touchdown_speed_max;
    table_ = std::make_unique<planner::HopCostModel>(
        scenario_.robot, dynamics::GravityField::of(scenario_.body), limits);
  }
  return *table_;
}

PlanResult ClimbPlanner::plan(const PlanRequest& asked, const ProgressFn& progress) {
  asked.validate(scenario_.formation.robots);
  PlanRequest request = asked;
  if (request.planner == PlannerKind::automatic) {
    // The stance search climbs the flat wall too, in fewer hops and less propellant than the
    // paper's gait (254 m: 580 hops and 2.68 kg against 800 and 3.05 kg).
    request.planner = PlannerKind::stance_search;
  }
  const Scenario& s = scenario_;
  PlanResult r;
  if (request.planner == PlannerKind::fixed_gait) {
    // Sites every 1 cm on the flat wall: the gait's hops land where it says.
    const auto sites = terrain_.sites(s, request.goal_height_m, 0.01);
    planner::FixedGaitOptions gait;
    gait.hop_at_once = request.hop_at_once;
    gait.hop_rise = request.hop_rise_m;
    gait.site_radius = request.site_radius_m;
    gait.stance.dynamic_catch = request.dynamic_catch;
    r = planner::planFixedGait(s, *sites, request.goal_height_m, gait, progress);
  } else {
    // Sites every 5 cm on the flat wall, up to the goal: each expansion ranks every site
    // within reach.
    const planner::ClimbGoal goal = request.climbGoal();
    const double up_to =
        goal.isPlace() ? std::max(goal.place_xz_m->y() + goal.radius_m, 1.0) : goal.height_m;
    const auto sites = terrain_.sites(s, up_to, 0.05);
    planner::SearchOptions so;
    so.planner = request.plannerName();
    so.rules.hop_at_once = request.hop_at_once;
    so.rules.stance.dynamic_catch = request.dynamic_catch;
    so.time_limit = request.time_limit_s;
    so.horizon = request.horizon_m;
    so.heuristic_weight = request.heuristic_weight;
    so.seed = static_cast<std::uint32_t>(request.seed);
    so.objective = weightsOf(request);
    planner::StartSearch start_search;
    start_search.site_radius_m = request.site_radius_m;
    start_search.shift_max_m = request.start_search_radius_m;
    start_search.stance = so.rules.stance;
    r = planner::planFromStarts(s, *sites, hopCosts(), goal, so, start_search,
                                request.objectiveName(), planner::kStartsTried, progress);
  }
  r.plan.objective = request.objectiveName();
  r.plan.scenario.plan = request;  // the plan file records what it was made with
  if (const auto spines = terrain_.wallSpines()) r.plan.wall_spines = *spines;
  if (!terrain_.file().empty()) r.plan.terrain_file = terrain_.file().string();
  return r;
}

}  // namespace cliffhop
