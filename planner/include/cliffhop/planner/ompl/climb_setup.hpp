#pragma once
/// \file climb_setup.hpp
/// A climb problem made into an OMPL control::SimpleSetup: the stance space, the hop controls
/// and propagator, the validity checker and motion validator, the goal and the objective, and
/// the planners that run on it by name — our stance search and OMPL's own control planners.
/// The same setup feeds ompl::tools::Benchmark.

#include <memory>
#include <string>
#include <vector>

#include <ompl/control/SimpleSetup.h>

#include "cliffhop/planner/climb_problem.hpp"

namespace cliffhop::planner::ompl_climb {

/// The planners that run on a climb: "stance-search" (ours) and OMPL's "rrt", "kpiece",
/// "sst", "est", "pdst".
[[nodiscard]] const std::vector<std::string>& plannerNames();

/// One climb, set up for OMPL.
class ClimbSetup {
 public:
  explicit ClimbSetup(std::shared_ptr<const ClimbProblem> problem);

  [[nodiscard]] ompl::control::SimpleSetup& simpleSetup() { return *setup_; }
  [[nodiscard]] const ClimbProblem& problem() const { return *problem_; }
  /// Make the planner \p name (plannerNames()); throws InputError naming --planner otherwise.
  [[nodiscard]] ompl::base::PlannerPtr makePlanner(const std::string& name) const;
  /// Start the climb from \p stance instead of the problem's start (the goal stays).
  void setStart(std::span<const std::uint32_t> stance);

  /// The stances of a solution path, start first, and the robots each step moved.
  struct Step {
    std::vector<std::uint32_t> stance;
    std::vector<int> robots;  ///< 0-based; empty for the start
  };
  [[nodiscard]] std::vector<Step> solutionSteps() const;

 private:
  std::shared_ptr<const ClimbProblem> problem_;
  std::unique_ptr<ompl::control::SimpleSetup> setup_;
};

}  // namespace cliffhop::planner::ompl_climb
