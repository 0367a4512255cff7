#include "cliffhop/planner/ompl/climb_validity.hpp"

#include <ompl/base/SpaceInformation.h>

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;

formation::RobotMask movedRobots(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b,
                                 int& count) {
  formation::RobotMask mask = 0;
  count = 0;
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] != b[r]) {
      mask |= formation::robotBit(static_cast<int>(r));
      ++count;
    }
  }
  return mask;
}

StanceValidityChecker::StanceValidityChecker(const ob::SpaceInformationPtr& si)
    : ob::StateValidityChecker(si), space_(si->getStateSpace()->as<StanceStateSpace>()) {
  specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::EXACT;
}

bool StanceValidityChecker::isValid(const ob::State* state) const {
  if (state->as<StanceStateSpace::StateType>()->refused) return false;
  return space_->problem().arrive(space_->stance(state)).valid();
}

double StanceValidityChecker::clearance(const ob::State* state) const {
  return space_->problem().arrive(space_->stance(state)).equilibrium_margin;
}

HopMotionValidator::HopMotionValidator(const ob::SpaceInformationPtr& si)
    : ob::MotionValidator(si), space_(si->getStateSpace()->as<StanceStateSpace>()) {}

bool HopMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const ClimbProblem& p = space_->problem();
  const auto a = space_->stance(s1);
  const auto b = space_->stance(s2);
  int moved = 0;
  const formation::RobotMask mask = movedRobots(a, b, moved);
  if (moved == 0) return true;  // standing still
  if (moved > p.rules().hop_at_once) {
    p.reject("more robots hop at once than allowed");
    ++invalid_;
    return false;
  }
  std::string why;
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r] != b[r] && !p.hop(a[r], b[r], &why)) {
      p.reject(why);
      ++invalid_;
      return false;
    }
  }
  if (!p.slackInFlight(a, b)) {
    p.reject(std::string(kTautInFlight));
    ++invalid_;
    return false;
  }
  if (!p.leave(a, mask).valid() || !p.arrive(b).valid()) {
    ++invalid_;
    return false;
  }
  ++valid_;
  return true;
}

bool HopMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                     std::pair<ob::State*, double>& last_valid) const {
  const bool ok = checkMotion(s1, s2);
  if (!ok) {
    if (last_valid.first) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
  }
  return ok;
}

}  // namespace cliffhop::planner::ompl_climb
