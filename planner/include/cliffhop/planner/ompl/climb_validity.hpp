#pragma once
/// \file climb_validity.hpp
/// OMPL's validity checking of the climb. A state (stance) is valid when its tethers are
/// within their stops and it is in equilibrium with what its sites hold (eq. 9). A motion
/// (the hop of one robot, or of hop_at_once together) is valid when each hop is within reach,
/// costed by the hop table and its arc clears the terrain, the stance it leaves survives the
/// hopping robots failing to grip (the contingency), and the stance it reaches is valid.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include "cliffhop/planner/ompl/stance_state_space.hpp"

namespace cliffhop::planner::ompl_climb {

/// Equilibrium and tether stops of a stance.
class StanceValidityChecker final : public ompl::base::StateValidityChecker {
 public:
  explicit StanceValidityChecker(const ompl::base::SpaceInformationPtr& si);
  [[nodiscard]] bool isValid(const ompl::base::State* state) const override;
  /// The equilibrium margin (smallest capacity / load over the anchors, >= 1 holds) [-].
  [[nodiscard]] double clearance(const ompl::base::State* state) const override;

 private:
  const StanceStateSpace* space_;
};

/// Hops between stances.
class HopMotionValidator final : public ompl::base::MotionValidator {
 public:
  explicit HopMotionValidator(const ompl::base::SpaceInformationPtr& si);
  [[nodiscard]] bool checkMotion(const ompl::base::State* s1,
                                 const ompl::base::State* s2) const override;
  /// A hop has no valid interior: lastValid is the start (time 0) when it fails.
  [[nodiscard]] bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                                 std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  const StanceStateSpace* space_;
};

/// The robots that differ between two stances, as a mask; \p count gets how many.
[[nodiscard]] formation::RobotMask movedRobots(std::span<const std::uint32_t> a,
                                               std::span<const std::uint32_t> b, int& count);

}  // namespace cliffhop::planner::ompl_climb
