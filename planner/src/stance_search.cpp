#include "cliffhop/planner/stance_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/ompl/climb_setup.hpp"
#include "cliffhop/planner/ompl/climb_validity.hpp"
#include "cliffhop/planner/ompl/stance_search_planner.hpp"

namespace cliffhop::planner {

namespace ob = ompl::base;

namespace {

// The step into \p stance from \p prev: the robots that moved and the contingency margin of
// the stance they left (costs left to the caller).
SearchStep stepInto(const ClimbProblem& problem, const std::vector<std::uint32_t>& prev,
                    std::vector<std::uint32_t> stance) {
  SearchStep st;
  st.stance = std::move(stance);
  for (std::size_t r = 0; r < st.stance.size(); ++r) {
    if (st.stance[r] != prev[r]) st.robots.push_back(static_cast<int>(r));
  }
  int moved = 0;
  const formation::RobotMask mask = ompl_climb::movedRobots(prev, st.stance, moved);
  st.contingency_margin = problem.leave(prev, mask).contingency_margin;
  return st;
}

}  // namespace

SearchResult searchStances(const Scenario& s, const SiteSource& sites, const HopCostModel& costs,
                           const std::vector<std::uint32_t>& start, const ClimbGoal& goal,
                           const SearchOptions& o, const std::function<bool()>& stop,
                           const ProgressFn& progress, const PathCheck& check) {
  if (!(o.heuristic_weight >= 1.0)) {
    throw InputError("must be >= 1, got " + formatNumber(o.heuristic_weight),
                     "plan.heuristic_weight");
  }
  if (!(o.time_limit >= 0.0)) {
    throw InputError("must be >= 0, got " + formatNumber(o.time_limit), "plan.time_limit_s");
  }
  ClimbRules rules = o.rules;
  rules.lowest_robots = std::max(rules.lowest_robots, rules.hop_at_once);
  auto problem =
      std::make_shared<const ClimbProblem>(s, sites, costs, start, goal, rules, o.objective);
  // Every generator OMPL makes from here on is seeded from this one. OMPL says, once generators
  // exist, that a new seed cannot make sampling deterministic: it can for those made after, and
  // this search makes its own.
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(o.seed);
  ompl::msg::setLogLevel(level);
  ompl_climb::ClimbSetup setup(problem);
  const ob::PlannerPtr planner = setup.makePlanner(o.planner);
  auto* ours = dynamic_cast<ompl_climb::StanceSearchPlanner*>(planner.get());
  if (ours) {
    ours->setHeuristicWeight(o.heuristic_weight);
    ours->setHorizon(o.horizon);
    ours->setProgress(progress);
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
  if (!first.valid()) {
    out.status = PlanStatus::invalid_start;
    out.reason = "the start stance is not valid: " + first.reason;
    return out;
  }
  // The steps as the check last saw them: a commit after a repair changes only the tail.
  std::vector<SearchStep> checked;
  if (ours && check) {
    ours->setCommitCheck([&](const std::vector<std::vector<std::uint32_t>>& committed) {
      std::size_t same = 0;
      while (same < checked.size() && same < committed.size() &&
             checked[same].stance == committed[same]) {
        ++same;
      }
      checked.resize(same);
      for (std::size_t k = same; k < committed.size(); ++k) {
        if (k == 0) {
          checked.push_back(SearchStep{committed[0], {}, {}, first.equilibrium_margin});
        } else {
          checked.push_back(stepInto(*problem, committed[k - 1], committed[k]));
        }
      }
      const PathVerdict v = check(checked);
      problem->ban(v.ban);
      return ompl_climb::StanceSearchPlanner::CommitVerdict{v.refused, v.resume, v.stop};
    });
  }
  const ob::PlannerStatus status = setup.simpleSetup().solve(ptc);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // OMPL reports TIMEOUT for a search that ran out of moves too: only the condition itself
  // says whether the limit ended it.
  out.status = status == ob::PlannerStatus::EXACT_SOLUTION ? PlanStatus::solved
               : ptc()                                     ? PlanStatus::time_limit
                                                           : PlanStatus::no_route;
  for (const auto& [why, count] : problem->rejections()) out.rejections.emplace_back(why, count);
  std::sort(out.rejections.begin(), out.rejections.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  if (ours) {
    out.expansions = ours->expansions();
    out.generated = ours->generated();
    out.best_height = ours->bestHeight();
    out.stopped_by_check = ours->stoppedByCheck();
  }
  out.top_z = -std::numeric_limits<double>::infinity();
  for (std::uint32_t site : start) out.top_z = std::max(out.top_z, sites.site(site).position.z());
  if (ours) out.top_z = std::max(out.top_z, ours->topZ());
  // The path's hops as the search allowed them, bowed arcs included where it turned them on.
  problem->allowBowedArcs(true);
  for (const ompl_climb::ClimbSetup::Step& step : setup.solutionSteps()) {
    SearchStep st;
    if (!out.path.empty()) {
      const std::vector<std::uint32_t>& prev = out.path.back().stance;
      st = stepInto(*problem, prev, step.stance);
      for (int r : st.robots) {
        const auto rs = static_cast<std::size_t>(r);
        st.costs.push_back(problem->hop(prev[rs], st.stance[rs]).value_or(HopCost{}));
      }
    } else {
      st.stance = step.stance;
      st.contingency_margin = first.equilibrium_margin;
    }
    out.best_height = std::max(out.best_height, problem->heightClimbed(st.stance));
    for (std::uint32_t site : st.stance)
      out.top_z = std::max(out.top_z, sites.site(site).position.z());
    out.path.push_back(std::move(st));
  }
  if (!out.solved()) {
    // Only a failed search needs to know whether the coarse route could have got it there.
    out.cut_off = problem->cutOff(start);
    out.reachable_top_z = problem->reachableTopZ(start);
    if (ours && !ours->lastReason().empty()) {
      out.reason = ours->lastReason();
    } else {
      out.reason = (goal.isPlace() ? "stuck short of " + goal.text()
                                   : "stuck at height " + formatNumber(out.best_height, 4) +
                                         " m of " + formatNumber(goal.height_m, 4)) +
                   " (" + o.planner + " found no route in " + formatNumber(out.seconds, 3) + " s)";
      if (!out.rejections.empty()) {
        out.reason += "; most rejected: " + out.rejections.front().first + " (" +
                      std::to_string(out.rejections.front().second) + " times)";
      }
    }
  }
  return out;
}

namespace {

// The rule that refused the most moves of a search, with its count; the search's own reason when
// it refused none.
std::string refusedMost(const SearchResult& found) {
  if (found.rejections.empty()) return found.reason;
  return found.rejections.front().first + " (" + std::to_string(found.rejections.front().second) +
         " moves refused)";
}

// Why a search found no route, from the highest grip it reached (\p top_z, frame W) and the
// rock above it: bare rock beyond a hop's reach blocks the band up to the next usable site;
// usable rock within reach means the formation's rules stop it, the one refusing most named.
NoRoute noRouteOf(const SiteSource& sites, const SearchResult& found, double top_z, double start_z,
                  double goal_z, double reach) {
  NoRoute nr;
  nr.highest_m = top_z - start_z;
  // The next usable site above: within a hop's reach first, then anywhere above.
  double next = std::numeric_limits<double>::infinity();
  std::vector<std::uint32_t> above;
  for (const double to : {top_z + reach, std::numeric_limits<double>::infinity()}) {
    sites.inBand(top_z + 1e-9, to, above);
    for (std::uint32_t i : above) {
      const PlannerSite& s = sites.site(i);
      if (s.usable) next = std::min(next, s.position.z());
    }
    if (std::isfinite(next)) break;
  }
  if (!std::isfinite(next)) {
    nr.blocked_z_m = std::array<double, 2>{top_z, goal_z};
    nr.cause = NoRouteCause::sites_end;
    nr.reason = "the usable grip sites end at z = " + formatNumber(top_z, 4) + " m, below the goal";
  } else if (next - top_z > reach) {
    nr.blocked_z_m = std::array<double, 2>{top_z, next};
    nr.cause = NoRouteCause::bare_rock;
    nr.reason = "bare rock: no usable grip site from z = " + formatNumber(top_z, 4) + " to " +
                formatNumber(next, 4) + " m, beyond a hop's reach (" + formatNumber(reach, 3) +
                " m)";
  } else if (const auto band = bareBandAbove(sites, next, goal_z, reach)) {
    // Usable rock within reach, but a band across the whole wall above it that no hop crosses:
    // whatever stops the formation below it, the band stops every route.
    nr.blocked_z_m = band;
    nr.cause = NoRouteCause::bare_rock;
    nr.reason =
        "bare rock across the wall: no usable grip site from z = " + formatNumber((*band)[0], 4) +
        " to " + formatNumber((*band)[1], 4) + " m, beyond a hop's reach (" +
        formatNumber(reach, 3) +
        " m); below it the formation gets no higher than z = " + formatNumber(top_z, 4) +
        " m: " + refusedMost(found);
  } else {
    nr.reason = refusedMost(found);
  }
  return nr;
}

// The no-route of a goal no search can reach, found without one: a height above every usable
// site, or a place with none within its radius.
std::optional<NoRoute> unreachable(const SiteSource& sites, const ClimbGoal& goal, double goal_z,
                                   double start_z) {
  std::vector<std::uint32_t> band;
  if (goal.isPlace()) {
    sites.inBand(goal_z - goal.radius_m, goal_z + goal.radius_m, band);
    for (std::uint32_t i : band) {
      if (sites.site(i).usable && goal.fromPlace(sites.site(i).position) <= 0.0) {
        return std::nullopt;
      }
    }
    const double top_site = usableExtent(sites).z_hi;
    return NoRoute{std::max(0.0, top_site - start_z),
                   "no usable grip site lies within " + goal.text(), std::nullopt,
                   NoRouteCause::place_without_sites};
  }
  // A usable site just above the goal settles it without a scan of the whole wall.
  constexpr double kLookAbove = 10.0;  // [m]
  sites.inBand(goal_z - 1e-9, goal_z + kLookAbove, band);
  for (std::uint32_t i : band) {
    if (sites.site(i).usable) return std::nullopt;
  }
  const double top_site = usableExtent(sites).z_hi;
  if (top_site >= goal_z - 1e-9) return std::nullopt;
  return NoRoute{top_site - start_z,
                 "the goal (z = " + formatNumber(goal_z, 4) +
                     " m) is above the highest usable grip site of the terrain (z = " +
                     formatNumber(top_site, 4) + " m)",
                 std::array<double, 2>{top_site, goal_z}, NoRouteCause::goal_above_sites};
}

// Steps a search backs up from a hop that could not be solved exactly before it searches again.
constexpr std::size_t kRepairBackup = 3;

// Why a hop of a path failed: its robot (0-based), in words, and whether it was solved but its
// flown path takes a tether taut.
struct HopFailure {
  int robot{0};
  std::string why;
  bool flown_taut{false};
};

// A plan's hops solved exactly along a path that grows and is cut back: the steps solved so far
// (the start first) and where the plan stood before each, so that a path that changes from
// some step on is solved again from that step only. The robots' masses and the clock advance
// with the hops; the hops of one step start together, the next step when the last has landed.
class ExactPath {
 public:
  // \p flown_reach [m]: a step whose robots, flying their exact hops, take a tether of theirs
  // beyond it fails too (negative: not checked); with \p hold_slack the optimisers keep the
  // robots within it (ClimbRules::hold_tethers_slack).
  ExactPath(const Scenario& s, const SiteSource& sites, Plan& plan, double flown_reach,
            bool hold_slack)
      : s_(s),
        sites_(sites),
        plan_(plan),
        flown_reach_(flown_reach),
        hold_slack_(hold_slack && flown_reach >= 0.0),
        mass_(plan.start_sites.size(), s.robot.mass) {}

  // Make the plan's hops those of \p path, whose first stance is the step \p offset of the
  // steps solved: the steps it shares with them stand, the rest are solved. Returns the index
  // of the step that failed, counted from the start (0: none), its robot and why in \p failed;
  // the steps before it stand. \p progress hears of the hops solved of the new ones.
  std::size_t follow(const std::vector<SearchStep>& path, std::size_t offset, HopFailure& failed,
                     const ProgressFn& progress = {}) {
    if (path.empty()) return 0;
    if (steps_.empty()) {
      steps_.push_back(path.front());
      before_.push_back(here());
    }
    std::size_t i = 1;
    while (i < path.size() && offset + i < steps_.size() &&
           steps_[offset + i].stance == path[i].stance) {
      ++i;
    }
    const std::size_t g = offset + i;
    if (g < steps_.size()) {  // the path leaves the steps solved here: back to before it
      const Checkpoint& c = before_[g];
      plan_.hops.resize(c.hops);
      mass_ = c.mass;
      clock_ = c.clock;
      steps_.resize(g);
      before_.resize(g);
    }
    std::size_t total = 0;
    for (std::size_t k = i; k < path.size(); ++k) total += path[k].robots.size();
    std::size_t solved = 0;
    for (std::size_t k = i; k < path.size(); ++k) {
      if (progress) {
        progress(
            static_cast<double>(solved) / static_cast<double>(total),
            "exact hops: " + std::to_string(solved) + " of " + std::to_string(total) + " solved");
      }
      solved += path[k].robots.size();
      Checkpoint c = here();
      if (!solveStep(steps_.back(), path[k], failed)) return offset + k;
      before_.push_back(std::move(c));
      steps_.push_back(path[k]);
    }
    return 0;
  }

  // The steps solved, the start first.
  [[nodiscard]] const std::vector<SearchStep>& steps() const { return steps_; }
  // Hops solved exactly, repairs' re-solves included.
  [[nodiscard]] std::size_t hopsSolved() const { return hops_solved_; }

 private:
  // Where a plan stood before a step: hops planned, robots' masses, clock.
  struct Checkpoint {
    std::size_t hops{0};
    std::vector<double> mass;
    double clock{0.0};
  };
  [[nodiscard]] Checkpoint here() const { return {plan_.hops.size(), mass_, clock_}; }

  // Solve the hops of \p step from \p prev onto the plan; false, and why, when one fails.
  bool solveStep(const SearchStep& prev, const SearchStep& step, HopFailure& failed) {
    double longest = 0.0;
    std::vector<PlannedHop> hops;
    std::vector<std::vector<Eigen::Vector3d>> flown(step.robots.size());
    std::vector<Eigen::Vector3d> centres;
    for (std::uint32_t site : prev.stance) {
      centres.push_back(sites_.robotCentre(site, s_.robot.radius()));
    }
    for (std::size_t j = 0; j < step.robots.size(); ++j) {
      const int robot = step.robots[j];
      const auto r = static_cast<std::size_t>(robot);
      ++hops_solved_;
      // The optimisers keep the tethers slack that the flown path is checked for below.
      const std::vector<hop::TetherReach> reach =
          hold_slack_ ? tethersHeldSlack(s_.tethers, centres, step.robots, robot,
                                         flown_reach_ - kReachMargin)
                      : std::vector<hop::TetherReach>{};
      std::optional<PlannedHop> hop =
          solveExactHop(s_, sites_, robot, prev.stance[r], step.stance[r], mass_[r], clock_,
                        failed.why, nullptr, flown_reach_ >= 0.0 ? &flown[j] : nullptr, reach);
      if (!hop) {
        failed.robot = robot;
        failed.flown_taut = false;
        return false;
      }
      hop->contingency_margin = step.contingency_margin;
      longest = std::max(longest, hop->duration);
      hops.push_back(std::move(*hop));
    }
    if (flown_reach_ >= 0.0) {
      // The search kept the tethers slack along the chords; the robots fly their own paths.
      if (const auto taut = tautAlongFlights(s_.tethers, std::move(centres), step.robots, flown,
                                             kFlownPathInterval, flown_reach_)) {
        failed.robot = taut->robot;
        failed.flown_taut = true;
        const Eigen::Vector3d& p =
            sites_.site(step.stance[static_cast<std::size_t>(taut->robot)]).position;
        failed.why = "robot " + std::to_string(taut->robot + 1) + "'s hop to (" +
                     formatNumber(p.x(), 4) + ", " + formatNumber(p.z(), 4) +
                     "), flown, needs its tethers " + formatNumber(taut->span, 4) + " m long " +
                     formatNumber(taut->time, 3) +
                     " s after take-off to stay slack: " + std::string(kTautInFlight);
        return false;
      }
    }
    for (PlannedHop& h : hops) {
      mass_[static_cast<std::size_t>(h.robot - 1)] -= h.propellant;
      plan_.hops.push_back(std::move(h));
    }
    clock_ += longest;
    return true;
  }

  const Scenario& s_;
  const SiteSource& sites_;
  Plan& plan_;
  double flown_reach_;
  bool hold_slack_;
  std::vector<double> mass_;
  double clock_{0.0};
  std::vector<SearchStep> steps_;
  std::vector<Checkpoint> before_;  // before_[k]: where the plan stood before step k
  std::size_t hops_solved_{0};
};

void startPlan(const Scenario& s, const SiteSource& sites, const std::vector<std::uint32_t>& start,
               Plan& plan) {
  plan.scenario = s;
  for (std::uint32_t site : start) {
    plan.start_sites.push_back(site);
    plan.start_W.push_back(sites.robotCentre(site, s.robot.radius()));
  }
}

}  // namespace

PlanResult planFromSearch(const Scenario& s, const SiteSource& sites, const SearchResult& search,
                          double goal_height, const std::string& planner_name,
                          const std::string& objective_name) {
  PlanResult out;
  Plan& plan = out.plan;
  plan.planner = planner_name;
  plan.objective = objective_name;
  plan.goal_height = goal_height;
  plan.scenario = s;
  if (search.path.empty()) {
    out.status = search.status;
    out.reason = search.reason;
    return out;
  }
  startPlan(s, sites, search.path.front().stance, plan);
  ExactPath exact(s, sites, plan, -1.0, false);
  HopFailure why;
  const std::size_t failed = exact.follow(search.path, 0, why);
  plan.computeTotals();
  if (failed > 0) {
    out.status = PlanStatus::unsolved_hops;
    out.reason = "step " + std::to_string(failed) + " of the search's path: " + why.why;
    return out;
  }
  out.status = search.status;
  if (!out.solved()) out.reason = search.reason;
  return out;
}

PlanResult planClimb(const Scenario& s, const SiteSource& sites, const HopCostModel& costs,
                     const std::vector<std::uint32_t>& start, const ClimbGoal& goal,
                     const SearchOptions& options, const std::string& objective_name,
                     int max_repairs, const ProgressFn& progress) {
  goal.validate();
  PlanResult out;
  Plan& plan = out.plan;
  plan.planner = options.planner;
  plan.objective = objective_name;
  plan.scenario = s;
  auto lowest = [&](const std::vector<std::uint32_t>& stance) {
    double z = std::numeric_limits<double>::infinity();
    for (std::uint32_t site : stance) z = std::min(z, sites.site(site).position.z());
    return z;
  };
  const double goal_z = goal.isPlace() ? goal.place_xz_m->y() : lowest(start) + goal.height_m;
  plan.goal_height = goal.isPlace() ? goal_z - lowest(start) : goal.height_m;
  startPlan(s, sites, start, plan);
  if (std::optional<NoRoute> none = unreachable(sites, goal, goal_z, lowest(start))) {
    // Out of reach whatever the search does: say so at once.
    out.status = PlanStatus::no_route;
    out.reason = none->reason;
    out.no_route = std::move(none);
    plan.computeTotals();
    return out;
  }
  // The goal of a search from a stance: the same height of the wall, or the same place.
  auto goalFrom = [&](const std::vector<std::uint32_t>& from) {
    return goal.isPlace() ? goal : ClimbGoal::ofHeight(goal_z - lowest(from));
  };
  SearchOptions o = options;
  if (!o.rules.arc_cache) o.rules.arc_cache = std::make_shared<ArcScreenCache>();
  ExactPath exact(s, sites, plan,
                  o.rules.flight_slack >= 0.0 && o.rules.flown_slack >= 0.0
                      ? s.tethers.rest_length + o.rules.flight_slack + o.rules.flown_slack
                      : -1.0,
                  o.rules.hold_tethers_slack);
  using SteadyClock = std::chrono::steady_clock;
  auto since = [](SteadyClock::time_point t) {
    return std::chrono::duration<double>(SteadyClock::now() - t).count();
  };
  // The hops to ban for the step \p at of \p path that failed: its robot's hop, and when its flown
  // path took a tether taut, the landings beside it from the same site (flown the same way, they
  // take the same tether taut: ban them too, rather than find them one repair at a time).
  auto bansFor = [&](const std::vector<SearchStep>& path, std::size_t at, const HopFailure& why) {
    const auto r = static_cast<std::size_t>(why.robot);
    const std::uint32_t hop_from = path[at - 1].stance[r];
    const std::uint32_t hop_to = path[at].stance[r];
    std::vector<std::uint64_t> keys{hopKey(hop_from, hop_to)};
    if (why.flown_taut && o.rules.flown_ban_radius > 0.0) {
      std::vector<std::uint32_t> beside;
      sites.near(sites.site(hop_to).position, o.rules.flown_ban_radius, beside);
      for (std::uint32_t t : beside) {
        if (t != hop_to) keys.push_back(hopKey(hop_from, t));
      }
    }
    o.rules.banned_hops.insert(o.rules.banned_hops.end(), keys.begin(), keys.end());
    return keys;
  };
  std::string last_why;  // why the last hop planned round failed
  // A step of \p path (index \p at) whose hops failed, in a search's check or after it: a
  // repair, its hops banned and the search backed up a few stances (the stance just before may
  // have no other way on), or after max_repairs, stop.
  auto refuse = [&](const std::vector<SearchStep>& path, std::size_t at, const HopFailure& why) {
    PathVerdict v;
    v.refused = at;
    last_why = why.why;
    if (out.repairs >= max_repairs) {
      v.stop = true;
      return v;
    }
    ++out.repairs;
    v.ban = bansFor(path, at, why);
    v.resume = at - 1 - std::min<std::size_t>(at - 1, kRepairBackup);
    return v;
  };
  auto giveUp = [&] {
    out.status = PlanStatus::unsolved_hops;
    out.reason =
        std::to_string(out.repairs) + " hops could not be solved exactly; the last: " + last_why;
  };
  // The step of the steps solved that each search starts from.
  std::size_t offset = 0;
  std::vector<std::uint32_t> from = start;
  double top_z = -std::numeric_limits<double>::infinity();
  for (;;) {
    double checking_s = 0.0;  // of this search's time, the hops solved as it committed them
    // The stance search's segments are solved as it commits them: a hop that fails sends it
    // back a few steps, round the hop, and costs one segment's search.
    const PathCheck check = [&](const std::vector<SearchStep>& path) {
      const auto t = SteadyClock::now();
      HopFailure why;
      const std::size_t failed = exact.follow(path, offset, why);
      PathVerdict v = failed > 0 ? refuse(path, failed - offset, why) : PathVerdict{};
      checking_s += since(t);
      return v;
    };
    ProgressFn searching;
    if (progress) {
      // The search measures from where it starts: after a new search, from the stance it
      // backed to.
      searching = [&progress, &exact, &out](double f, const std::string& what) {
        std::string said =
            "search: " + what + ", " + std::to_string(exact.hopsSolved()) + " hops solved exactly";
        if (out.repairs > 0) said += ", " + std::to_string(out.repairs) + " planned round";
        progress(f, said);
      };
    }
    const SearchResult found =
        searchStances(s, sites, costs, from, goalFrom(from), o, {}, searching, check);
    out.exact_s = out.exact_s.value_or(0.0) + checking_s;
    out.search_s = out.search_s.value_or(0.0) + std::max(0.0, found.seconds - checking_s);
    top_z = std::max(top_z, found.top_z);
    if (found.stopped_by_check) {
      giveUp();
      break;
    }
    // The hops of the path that no check saw: a planner that does not commit segments, or a
    // path the search fell back to.
    const auto solving = SteadyClock::now();
    HopFailure why;
    const std::size_t failed = exact.follow(found.path, offset, why, progress);
    out.exact_s = *out.exact_s + since(solving);
    if (failed == 0) {
      out.status = found.status;
      if (!out.solved()) out.reason = found.reason;
      if (out.status == PlanStatus::no_route || out.status == PlanStatus::time_limit) {
        SearchResult evidence = found;
        if (!goal.isPlace() && found.cut_off &&
            found.reachable_top_z > lowest(from) + o.rules.min_rise) {
          // No way to the goal: every site is as far from it as any other, and the search
          // has nothing to climb for. Climbing as high as the cells of usable rock reach
          // shows how far the formation gets, and so where it is stopped.
          evidence = searchStances(s, sites, costs, from,
                                   ClimbGoal::ofHeight(found.reachable_top_z - lowest(from)), o);
          top_z = std::max(top_z, evidence.top_z);
        }
        out.no_route = goal.isPlace() ? NoRoute{top_z - lowest(start), refusedMost(evidence),
                                                std::nullopt, NoRouteCause::refused_moves}
                                      : noRouteOf(sites, evidence, top_z, lowest(start), goal_z,
                                                  o.rules.reach);
        if (goal.isPlace() && found.cut_off) {
          out.no_route->cause = NoRouteCause::bare_rock;
          out.no_route->reason =
              "no chain of cells of usable rock joins the start to " + goal.text();
          out.reason = "no way there: " + out.no_route->reason;
        } else if (found.cut_off) {
          out.reason = "no way up: the formation climbs to " +
                       formatNumber(out.no_route->highest_m, 4) +
                       " m and no higher: " + out.no_route->reason;
        }
      }
      break;
    }
    if (refuse(found.path, failed - offset, why).stop) {
      giveUp();
      break;
    }
    // Search again from a few steps before it, counted over the steps solved: a new search may
    // back up past its own start. The steps solved since are dropped when its path leaves them.
    offset = failed - 1 - std::min<std::size_t>(failed - 1, kRepairBackup);
    from = exact.steps()[offset].stance;
  }
  out.exact_solves = exact.hopsSolved();
  plan.computeTotals();
  return out;
}

PlanResult planFromStarts(const Scenario& s, const SiteSource& sites, const HopCostModel& costs,
                          const ClimbGoal& goal, const SearchOptions& options,
                          StartSearch start_search, const std::string& objective_name, int starts,
                          const ProgressFn& progress) {
  PlanResult best;
  // The time of every attempt, not only the answer's.
  double search_s = 0.0, exact_s = 0.0;
  std::size_t solves = 0;
  int tried = 0;
  for (; tried < std::max(starts, 1); ++tried) {
    const StartStance start = findStartStance(s, sites, start_search);
    if (!start.found()) {
      if (tried > 0) break;  // no other place to start: the attempts made stand
      best.status = PlanStatus::invalid_start;
      best.reason = start.reason;
      best.plan.scenario = s;
      best.plan.planner = options.planner;
      best.plan.goal_height = goal.isPlace() ? 0.0 : goal.height_m;
      return best;
    }
    PlanResult r = planClimb(s, sites, costs, start.sites, goal, options, objective_name,
                             kMaxRepairs, progress);
    search_s += r.search_s.value_or(0.0);
    exact_s += r.exact_s.value_or(0.0);
    solves += r.exact_solves;
    const bool higher = tried == 0 || (r.no_route && best.no_route &&
                                       r.no_route->highest_m > best.no_route->highest_m + 1e-9);
    if (r.status != PlanStatus::no_route || higher) best = std::move(r);
    if (best.status != PlanStatus::no_route) break;
    // A goal above every usable site, or a place without one, is out of reach from anywhere.
    if (best.no_route && (best.no_route->cause == NoRouteCause::goal_above_sites ||
                          best.no_route->cause == NoRouteCause::place_without_sites)) {
      break;
    }
    start_search.avoid_W.push_back(start.shift_W);
  }
  if (best.status == PlanStatus::no_route && tried > 1) {
    best.reason += " (the highest of " + std::to_string(tried) + " start places tried)";
  }
  best.search_s = search_s;
  best.exact_s = exact_s;
  best.exact_solves = solves;
  return best;
}

}  // namespace cliffhop::planner
