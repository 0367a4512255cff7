#pragma once
/// \file stance_goal.hpp
/// The goal of a climb as an OMPL goal region: every robot at or above the goal height (on a
/// real cliff: no robot with distance to go along the coarse route). The distance to the goal
/// is the largest distance to go over the robots [m]; goal stances are sampled by laying the
/// formation out at the goal height.

#include <ompl/base/goals/GoalSampleableRegion.h>

#include "cliffhop/planner/ompl/stance_state_space.hpp"

namespace cliffhop::planner::ompl_climb {

class StanceGoal final : public ompl::base::GoalSampleableRegion {
 public:
  explicit StanceGoal(const ompl::base::SpaceInformationPtr& si);
  [[nodiscard]] double distanceGoal(const ompl::base::State* state) const override;
  void sampleGoal(ompl::base::State* state) const override;
  [[nodiscard]] unsigned int maxSampleCount() const override { return 1000000U; }

 private:
  const StanceStateSpace* space_;
  std::unique_ptr<StanceSampler> sampler_;
};

}  // namespace cliffhop::planner::ompl_climb
