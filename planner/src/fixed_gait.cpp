#include "cliffhop/planner/fixed_gait.hpp"

#include <algorithm>
#include <cmath>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/exact_hop.hpp"
#include "cliffhop/planner/start_stance.hpp"

namespace cliffhop::planner {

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
  const StanceChecker checker(s, sites, o.stance);
  for (std::uint32_t site : stance) {
    plan.start_sites.push_back(site);
    plan.start_W.push_back(sites.robotCentre(site, s.robot.radius()));
  }
  const StanceVerdict first = checker.check(stance, s.robot.mass, 0);
  if (!first.valid()) {
    out.status = PlanStatus::invalid_start;
    out.reason = "the start stance is not valid: " + first.reason;
    return out;
  }
  double z_start = std::numeric_limits<double>::infinity();
  for (std::uint32_t site : stance) z_start = std::min(z_start, sites.site(site).position.z());

  std::vector<double> mass(static_cast<std::size_t>(n), s.robot.mass);
  double clock = 0.0;
  auto lowest = [&] {
    double z = std::numeric_limits<double>::infinity();
    for (std::uint32_t site : stance) z = std::min(z, sites.site(site).position.z());
    return z - z_start;
  };

  while (lowest() < goal_height - 1e-9) {
    // One round: groups of hop_at_once robots in order, each group hopping together.
    for (int g0 = 0; g0 < n; g0 += o.hop_at_once) {
      const int g1 = std::min(n, g0 + o.hop_at_once);
      const formation::RobotMask hopping = formation::robotRange(g0, g1);
      const double heaviest = *std::max_element(mass.begin(), mass.end());
      const StanceVerdict before = checker.check(stance, heaviest, hopping);
      if (!before.valid()) {
        out.reason =
            "stuck at height " + formatNumber(lowest(), 4) + " m before the hop of " +
            (g1 - g0 == 1 ? "robot " + std::to_string(g0 + 1)
                          : "robots " + std::to_string(g0 + 1) + "-" + std::to_string(g1)) +
            ": " + before.reason;
        plan.computeTotals();
        return out;
      }
      std::vector<std::uint32_t> next = stance;
      double group_time = 0.0;
      std::vector<PlannedHop> group;
      for (int k = g0; k < g1; ++k) {
        const auto ks = static_cast<std::size_t>(k);
        const Eigen::Vector3d from = sites.site(stance[ks]).position;
        const Eigen::Vector3d ideal = from + Eigen::Vector3d(0.0, 0.0, o.hop_rise);
        const auto to = sites.nearestUsable(ideal, o.site_radius);
        if (!to) {
          out.reason = "stuck at height " + formatNumber(lowest(), 4) + " m: robot " +
                       std::to_string(k + 1) + " finds no usable grip site within " +
                       formatNumber(o.site_radius, 3) + " m of " + wallPointText(ideal);
          plan.computeTotals();
          return out;
        }
        next[ks] = *to;
        std::optional<PlannedHop> ph =
            solveExactHop(s, sites, k, stance[ks], *to, mass[ks], clock, why);
        if (!ph) {
          out.reason =
              (why.find("propellant") != std::string::npos ? "out of propellant" : "stuck") +
              std::string(" at height ") + formatNumber(lowest(), 4) + " m: " + why;
          plan.computeTotals();
          return out;
        }
        ph->contingency_margin = before.contingency_margin;
        mass[ks] -= ph->propellant;
        group_time = std::max(group_time, ph->duration);
        group.push_back(std::move(*ph));
      }
      const StanceVerdict after =
          checker.check(next, *std::max_element(mass.begin(), mass.end()), 0);
      if (!after.valid()) {
        out.reason = "stuck at height " + formatNumber(lowest(), 4) +
                     " m: the stance after the hop is not valid: " + after.reason;
        plan.computeTotals();
        return out;
      }
      for (auto& h : group) plan.hops.push_back(std::move(h));
      stance = next;
      clock += group_time;
      if (progress) {
        const double h = lowest();
        progress(std::min(1.0, h / goal_height), std::to_string(plan.hops.size()) + " hops, " +
                                                     formatNumber(h, 4) + " of " +
                                                     formatNumber(goal_height, 4) + " m");
      }
      if (lowest() >= goal_height - 1e-9) break;
    }
  }
  plan.computeTotals();
  out.status = PlanStatus::solved;
  return out;
}

}  // namespace cliffhop::planner
