#pragma once
/// \file climb_planner.hpp
/// Planning a climb from a user's program: the scenario's formation up a Terrain to a goal
/// height, every stance checked for equilibrium and for the contingency of a slip, every hop
/// optimised (Ipopt). One call does what `cliffhop plan` does; the command is built on it.

#include <array>
#include <memory>
#include <span>
#include <string>

#include "cliffhop/api/terrain.hpp"
#include "cliffhop/planner/fixed_gait.hpp"
#include "cliffhop/planner/hop_cost_model.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/plan_request.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop {

using planner::GoalKind;
using planner::Plan;
using planner::PlannerKind;
using planner::PlanObjective;
using planner::PlanRequest;
using planner::PlanResult;
using planner::PlanStatus;
using planner::Scenario;

/// Plans climbs of one scenario's formation up one terrain. The hop cost table the search
/// ranks hops by is tabulated (NLopt) on the first search and kept for the next. Not
/// thread-safe: Ipopt is not; give each thread its own process, or plan in turn.
class ClimbPlanner {
 public:
  /// Resolves \p scenario (InputError naming the field of a bad value).
  ClimbPlanner(const Scenario& scenario, const Terrain& terrain);
  ~ClimbPlanner();
  ClimbPlanner(ClimbPlanner&&) noexcept;
  ClimbPlanner& operator=(ClimbPlanner&&) noexcept;

  /// Plan the climb. InputError naming the field for a bad request; a climb with no route is
  /// a result (PlanStatus, with the reason), not an error. The plan records the request, the
  /// scenario and the terrain file, so that `cliffhop simulate` can fly it.
  [[nodiscard]] PlanResult plan(const PlanRequest& request, const ProgressFn& progress = {});
  /// The request of the scenario's `plan:` section (its defaults when the file has none).
  [[nodiscard]] PlanResult plan() { return plan(scenario_.plan); }

  /// The hop cost table the search ranks hops by (propellant and time of a hop by rise, across
  /// and mass, NLopt's shooting), tabulated now if it is not yet: a second or two that the
  /// first search would otherwise spend.
  [[nodiscard]] const planner::HopCostModel& hopCosts();

  [[nodiscard]] const Scenario& scenario() const { return scenario_; }
  [[nodiscard]] const Terrain& terrain() const { return terrain_; }

 private:
  Scenario scenario_;
  Terrain terrain_;
  std::unique_ptr<planner::HopCostModel> table_;
};

}  // namespace cliffhop
