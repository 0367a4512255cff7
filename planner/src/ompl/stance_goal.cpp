#include "cliffhop/planner/ompl/stance_goal.hpp"

#include <ompl/base/SpaceInformation.h>

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;

StanceGoal::StanceGoal(const ob::SpaceInformationPtr& si)
    : ob::GoalSampleableRegion(si),
      space_(si->getStateSpace()->as<StanceStateSpace>()),
      sampler_(std::make_unique<StanceSampler>(space_)) {
  setThreshold(1e-9);
}

double StanceGoal::distanceGoal(const ob::State* state) const {
  return space_->problem().stanceToGo(space_->stance(state));
}

void StanceGoal::sampleGoal(ob::State* state) const {
  const ClimbProblem& p = space_->problem();
  if (const auto& place = p.goal().place_xz_m) {
    sampler_->layoutAt(place->x(), place->y(), state);
    return;
  }
  double x = 0.0;
  for (std::uint32_t s : p.start()) x += p.sites().site(s).position.x();
  sampler_->layoutAt(x / p.robots(), p.startZ() + p.goalHeight() + 0.05, state);
}

}  // namespace cliffhop::planner::ompl_climb
