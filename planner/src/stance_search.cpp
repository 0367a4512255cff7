#include "cliffhop/planner/stance_search.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include <ompl/base/PlannerTerminationCondition.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/ompl/climb_setup.hpp"
#include "cliffhop/planner/ompl/climb_validity.hpp"
#include "cliffhop/planner/ompl/stance_search_planner.hpp"

namespace cliffhop::planner {

namespace ob = ompl::base;

SearchResult searchStances(const Scenario& s, const SiteSource& sites, const HopCostModel& costs,
                           const std::vector<std::uint32_t>& start, double goal_height,
                           const SearchOptions& o, const std::function<bool()>& stop) {
  if (!(o.heuristic_weight >= 1.0)) {
    throw InputError("must be >= 1, got " + formatNumber(o.heuristic_weight), "heuristic_weight");
  }
  if (!(o.time_limit >= 0.0)) {
    throw InputError("must be >= 0, got " + formatNumber(o.time_limit), "--time-limit");
  }
  ClimbRules rules;
  rules.reach = o.reach;
  rules.min_rise = o.min_rise;
  rules.candidates_per_robot = o.candidates_per_robot;
  rules.lowest_robots = std::max(o.lowest_robots, o.hop_at_once);
  rules.hop_at_once = o.hop_at_once;
  rules.stance = o.stance;
  auto problem =
      std::make_shared<const ClimbProblem>(s, sites, costs, start, goal_height, rules, o.objective);
  ompl_climb::ClimbSetup setup(problem);
  const ob::PlannerPtr planner = setup.makePlanner(o.planner);
  auto* ours = dynamic_cast<ompl_climb::StanceSearchPlanner*>(planner.get());
  if (ours) {
    ours->setHeuristicWeight(o.heuristic_weight);
    ours->setHorizon(o.horizon);
    ours->setMaxExpansions(static_cast<unsigned int>(
        std::min<std::size_t>(o.max_expansions, std::numeric_limits<unsigned int>::max())));
  }
  setup.simpleSetup().setPlanner(planner);
  const double limit = o.time_limit > 0.0 ? o.time_limit : ours ? 1e6 : 10.0;
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(limit),
      ob::PlannerTerminationCondition([&stop] { return stop && stop(); }));

  SearchResult out;
  out.planner = o.planner;
  const auto t0 = std::chrono::steady_clock::now();
  StanceVerdict first = problem->arrive(start);
  if (!first.valid) {
    out.reason = "the start stance is not valid: " + first.reason;
    return out;
  }
  const ob::PlannerStatus status = setup.simpleSetup().solve(ptc);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  for (const auto& [why, count] : problem->rejections()) out.rejections.emplace_back(why, count);
  std::sort(out.rejections.begin(), out.rejections.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  if (ours) {
    out.expansions = ours->expansions();
    out.generated = ours->generated();
  }
  if (ours) out.best_height = ours->bestHeight();
  for (const ompl_climb::ClimbSetup::Step& step : setup.solutionSteps()) {
    SearchStep st;
    st.stance = step.stance;
    st.robots = step.robots;
    if (!out.path.empty()) {
      const std::vector<std::uint32_t>& prev = out.path.back().stance;
      int moved = 0;
      const dynamics::RobotMask mask = ompl_climb::movedRobots(prev, st.stance, moved);
      for (int r : st.robots) {
        const auto rs = static_cast<std::size_t>(r);
        st.costs.push_back(problem->hop(prev[rs], st.stance[rs]).value_or(HopCost{}));
      }
      st.contingency_margin = problem->leave(prev, mask).contingency_margin;
    } else {
      st.contingency_margin = first.equilibrium_margin;
    }
    out.best_height = std::max(out.best_height, problem->heightClimbed(st.stance));
    out.path.push_back(std::move(st));
  }
  if (!out.solved) {
    if (ours && !ours->lastReason().empty()) {
      out.reason = ours->lastReason();
    } else {
      out.reason = "stuck at height " + formatNumber(out.best_height, 4) + " m of " +
                   formatNumber(goal_height, 4) + " (" + o.planner + " found no route in " +
                   formatNumber(out.seconds, 3) + " s)";
      if (!out.rejections.empty()) {
        out.reason += "; most rejected: " + out.rejections.front().first + " (" +
                      std::to_string(out.rejections.front().second) + " times)";
      }
    }
  }
  return out;
}

PlanResult planFromSearch(const Scenario& s, const SiteSource& sites, const SearchResult& search,
                          double goal_height, const std::string& planner_name,
                          const std::string& objective_name) {
  PlanResult out;
  Plan& plan = out.plan;
  plan.scenario = s;
  plan.planner = planner_name;
  plan.objective = objective_name;
  plan.goal_height = goal_height;
  if (search.path.empty()) {
    out.reason = search.reason;
    return out;
  }
  const std::vector<std::uint32_t>& start = search.path.front().stance;
  for (std::uint32_t site : start) {
    plan.start_sites.push_back(site);
    plan.start_W.push_back(sites.robotCentre(site, s.robot.radius()));
  }
  std::vector<double> mass(start.size(), s.robot.mass);
  double clock = 0.0;
  for (std::size_t k = 1; k < search.path.size(); ++k) {
    const SearchStep& prev = search.path[k - 1];
    const SearchStep& step = search.path[k];
    double longest = 0.0;
    for (int robot : step.robots) {
      const auto r = static_cast<std::size_t>(robot);
      std::string why;
      std::optional<PlannedHop> hop =
          solveExactHop(s, sites, robot, prev.stance[r], step.stance[r], mass[r], clock, why);
      if (!hop) {
        out.reason = "step " + std::to_string(k) + " of the search's path: " + why;
        plan.computeTotals();
        return out;
      }
      hop->contingency_margin = step.contingency_margin;
      mass[r] -= hop->propellant;
      longest = std::max(longest, hop->duration);
      plan.hops.push_back(std::move(*hop));
    }
    clock += longest;
  }
  plan.computeTotals();
  out.solved = search.solved;
  if (!out.solved) out.reason = search.reason;
  return out;
}

}  // namespace cliffhop::planner
