#include "cliffhop/planner/fixed_gait.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/start_stance.hpp"

namespace cliffhop::planner {

namespace {

// The gait as it climbs: the stance, each robot's mass, the clock, and the plan so far.
class Gait {
 public:
  Gait(const Scenario& s, const SiteSource& sites, const FixedGaitOptions& o,
       std::vector<std::uint32_t> stance, Plan& plan)
      : s_(s),
        sites_(sites),
        o_(o),
        checker_(s, sites, o.stance),
        stance_(std::move(stance)),
        mass_(stance_.size(), s.robot.mass),
        plan_(plan) {
    z_start_ = lowestZ();
  }

  [[nodiscard]] const StanceChecker& checker() const { return checker_; }
  // Height of the lowest robot above the start [m].
  [[nodiscard]] double height() const { return lowestZ() - z_start_; }

  // Robots g0 to g1 - 1 (0-based) hop together, each hop_rise up. Empty when they have landed
  // in a valid stance, else why not.
  std::string hopGroup(int g0, int g1) {
    const formation::RobotMask hopping = formation::robotRange(g0, g1);
    const StanceVerdict before = checker_.check(stance_, heaviest(), hopping);
    if (!before.valid()) {
      return "stuck at height " + formatNumber(height(), 4) + " m before the hop of " +
             (g1 - g0 == 1 ? "robot " + std::to_string(g0 + 1)
                           : "robots " + std::to_string(g0 + 1) + "-" + std::to_string(g1)) +
             ": " + before.reason;
    }
    std::vector<std::uint32_t> next = stance_;
    double group_time = 0.0;
    std::vector<PlannedHop> group;
    std::vector<double> mass = mass_;
    for (int k = g0; k < g1; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      const Eigen::Vector3d ideal =
          sites_.site(stance_[ks]).position + Eigen::Vector3d(0.0, 0.0, o_.hop_rise);
      const auto to = sites_.nearestUsable(ideal, o_.site_radius);
      if (!to) {
        return "stuck at height " + formatNumber(height(), 4) + " m: robot " +
               std::to_string(k + 1) + " finds no usable grip site within " +
               formatNumber(o_.site_radius, 3) + " m of " + wallPointText(ideal);
      }
      next[ks] = *to;
      std::string why;
      HopRefusal refusal = HopRefusal::none;
      std::optional<PlannedHop> ph =
          solveExactHop(s_, sites_, k, stance_[ks], *to, mass[ks], clock_, why, &refusal);
      if (!ph) {
        return (refusal == HopRefusal::out_of_propellant ? "out of propellant" : "stuck") +
               std::string(" at height ") + formatNumber(height(), 4) + " m: " + why;
      }
      ph->contingency_margin = before.contingency_margin;
      mass[ks] -= ph->propellant;
      group_time = std::max(group_time, ph->duration);
      group.push_back(std::move(*ph));
    }
    const StanceVerdict after =
        checker_.check(next, *std::max_element(mass.begin(), mass.end()), 0);
    if (!after.valid()) {
      return "stuck at height " + formatNumber(height(), 4) +
             " m: the stance after the hop is not valid: " + after.reason;
    }
    for (auto& h : group) plan_.hops.push_back(std::move(h));
    stance_ = std::move(next);
    mass_ = std::move(mass);
    clock_ += group_time;
    return {};
  }

 private:
  [[nodiscard]] double lowestZ() const {
    double z = std::numeric_limits<double>::infinity();
    for (std::uint32_t site : stance_) z = std::min(z, sites_.site(site).position.z());
    return z;
  }
  [[nodiscard]] double heaviest() const { return *std::max_element(mass_.begin(), mass_.end()); }

  const Scenario& s_;
  const SiteSource& sites_;
  const FixedGaitOptions& o_;
  const StanceChecker checker_;
  std::vector<std::uint32_t> stance_;
  std::vector<double> mass_;
  Plan& plan_;
  double clock_{0.0};
  double z_start_{0.0};
};

}  // namespace

PlanResult planFixedGait(const Scenario& s, const SiteSource& sites, double goal_height,
                         const FixedGaitOptions& o, const ProgressFn& progress) {
  const int n = s.formation.robots;
  if (!(goal_height > 0.0) || !std::isfinite(goal_height)) {
    throw InputError("must be > 0 m, got " + formatNumber(goal_height), "plan.goal_height_m");
  }
  if (!(o.hop_rise > 0.0) || !std::isfinite(o.hop_rise)) {
    throw InputError("must be > 0 m, got " + formatNumber(o.hop_rise), "plan.hop_rise_m");
  }
  if (o.hop_at_once < 1 || o.hop_at_once >= n) {
    throw InputError("must be in [1, " + std::to_string(n - 1) + "] for " + std::to_string(n) +
                         " robots, got " + std::to_string(o.hop_at_once),
                     "plan.hop_at_once");
  }

  PlanResult out;
  Plan& plan = out.plan;
  plan.scenario = s;
  plan.planner = "fixed-gait";
  plan.objective = "none (fixed gait)";
  plan.goal_height = goal_height;
  std::string why;
  std::vector<std::uint32_t> stance = layoutStance(s, sites, o.site_radius, why);
  if (stance.empty()) {
    out.status = PlanStatus::invalid_start;
    out.reason = why;
    return out;
  }
  for (std::uint32_t site : stance) {
    plan.start_sites.push_back(site);
    plan.start_W.push_back(sites.robotCentre(site, s.robot.radius()));
  }
  Gait gait(s, sites, o, stance, plan);
  const StanceVerdict first = gait.checker().check(stance, s.robot.mass, 0);
  if (!first.valid()) {
    out.status = PlanStatus::invalid_start;
    out.reason = "the start stance is not valid: " + first.reason;
    return out;
  }
  while (gait.height() < goal_height - 1e-9) {
    // One round: groups of hop_at_once robots in order, each group hopping together.
    for (int g0 = 0; g0 < n && gait.height() < goal_height - 1e-9; g0 += o.hop_at_once) {
      out.reason = gait.hopGroup(g0, std::min(n, g0 + o.hop_at_once));
      if (!out.reason.empty()) {
        plan.computeTotals();
        return out;
      }
      if (progress) {
        const double h = gait.height();
        progress(std::min(1.0, h / goal_height), std::to_string(plan.hops.size()) + " hops, " +
                                                     formatNumber(h, 4) + " of " +
                                                     formatNumber(goal_height, 4) + " m");
      }
    }
  }
  plan.computeTotals();
  out.status = PlanStatus::solved;
  return out;
}

}  // namespace cliffhop::planner
