#include "cliffhop/planner/ompl/climb_setup.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/util/Console.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/planner/ompl/climb_objectives.hpp"
#include "cliffhop/planner/ompl/climb_validity.hpp"
#include "cliffhop/planner/ompl/hop_control.hpp"
#include "cliffhop/planner/ompl/stance_goal.hpp"
#include "cliffhop/planner/ompl/stance_search_planner.hpp"

namespace cliffhop::planner::ompl_climb {

namespace ob = ompl::base;
namespace oc = ompl::control;

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names{"stance-search", "rrt", "kpiece",
                                              "sst",           "est", "pdst"};
  return names;
}

ClimbSetup::ClimbSetup(std::shared_ptr<const ClimbProblem> problem) : problem_(std::move(problem)) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<StanceStateSpace>(problem_);
  auto controls = std::make_shared<HopControlSpace>(space);
  setup_ = std::make_unique<oc::SimpleSetup>(controls);
  const oc::SpaceInformationPtr& si = setup_->getSpaceInformation();
  si->setPropagationStepSize(1.0);  // one step is one hop
  si->setMinMaxControlDuration(1, 1);
  setup_->setStateValidityChecker(std::make_shared<StanceValidityChecker>(si));
  si->setMotionValidator(std::make_shared<HopMotionValidator>(si));
  setup_->setStatePropagator(std::make_shared<HopPropagator>(si));
  setStart(problem_->start());
  setup_->setGoal(std::make_shared<StanceGoal>(si));
  setup_->setOptimizationObjective(makeClimbObjective(si, problem_->objective()));
}

void ClimbSetup::setStart(std::span<const std::uint32_t> stance) {
  const auto space = setup_->getStateSpace();
  ob::ScopedState<> start(space);
  space->as<StanceStateSpace>()->set(start.get(), stance);
  setup_->clearStartStates();
  setup_->setStartState(start);
}

ob::PlannerPtr ClimbSetup::makePlanner(const std::string& name) const {
  const oc::SpaceInformationPtr& si = setup_->getSpaceInformation();
  if (name == "stance-search") return std::make_shared<StanceSearchPlanner>(si);
  if (name == "rrt") {
    auto p = std::make_shared<oc::RRT>(si);
    p->setGoalBias(0.05);
    return p;
  }
  if (name == "kpiece") return std::make_shared<oc::KPIECE1>(si);
  if (name == "sst") return std::make_shared<oc::SST>(si);
  if (name == "est") return std::make_shared<oc::EST>(si);
  if (name == "pdst") return std::make_shared<oc::PDST>(si);
  std::string known;
  for (const std::string& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown planner '" + name + "' (known: fixed-gait, " + known + ")",
                   "plan.planner");
}

std::vector<ClimbSetup::Step> ClimbSetup::solutionSteps() const {
  std::vector<Step> out;
  const ob::ProblemDefinitionPtr& pdef = setup_->getProblemDefinition();
  if (!pdef->hasSolution()) return out;
  const auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
  const auto* space = setup_->getStateSpace()->as<StanceStateSpace>();
  for (std::size_t k = 0; k < path->getStateCount(); ++k) {
    const auto st = space->stance(path->getState(static_cast<unsigned int>(k)));
    Step step{std::vector<std::uint32_t>(st.begin(), st.end()), {}};
    if (!out.empty()) {
      for (std::size_t r = 0; r < st.size(); ++r) {
        if (st[r] != out.back().stance[r]) step.robots.push_back(static_cast<int>(r));
      }
      if (step.robots.empty()) continue;  // a null control: nobody moved
    }
    out.push_back(std::move(step));
  }
  return out;
}

}  // namespace cliffhop::planner::ompl_climb
