#include "cliffhop/planner/plan_request.hpp"

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/error.hpp"

namespace cliffhop::planner {
void PlanRequest::validate(int n) const {
  FieldChecker checker("plan");
  describe(*this, checker);
  if (hop_at_once >= n) {
    throw InputError("must be below the formation's " + std::to_string(n) + " robots, got " +
                         std::to_string(hop_at_once),
                     "plan.hop_at_once");
  }
  if (goal == GoalKind::place && planner == PlannerKind::fixed_gait) {
    throw InputError("the fixed gait climbs to a height; a place goal needs the stance search",
                     "plan.goal");
  }
  if (objective == PlanObjective::weighted &&
      !(weight_propellant_per_kg > 0.0 || weight_time_per_s > 0.0 || weight_risk > 0.0)) {
    throw InputError("objective weighted needs a weight > 0, got all three 0",
                     "plan.weight_propellant_per_kg");
  }
}

ClimbGoal PlanRequest::climbGoal() const {
  return goal == GoalKind::place ? ClimbGoal::ofPlace(goal_x_m, goal_z_m, goal_radius_m)
                                 : ClimbGoal::ofHeight(goal_height_m);
}

std::string PlanRequest::plannerName() const { return choiceName(kPlannerKindNames, planner); }

std::string PlanRequest::objectiveName() const {
  if (planner == PlannerKind::fixed_gait) return "none (fixed gait)";
  return choiceName(kPlanObjectiveNames, objective);
}

}  // namespace cliffhop::planner
