#include "cliffhop/planner/stance_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <unordered_map>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/planner/exact_hop.hpp"

namespace cliffhop::planner {
namespace {

struct StanceHash {
  std::size_t operator()(const std::vector<std::uint32_t>& s) const noexcept {
    std::uint64_t h = 0x9E3779B97F4A7C15ULL;
    for (std::uint32_t v : s) {
      h ^= v + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

struct Node {
  std::vector<std::uint32_t> stance;
  double g{0.0};
  long parent{-1};
  int robot{-1};
  HopCost cost{};
  double margin{0.0};
};

}  // namespace

double SearchObjective::of(const HopCost& c, double p_grip) const {
  const double risk_term = p_grip > 0.0 ? -std::log(std::min(p_grip, 1.0)) : 1e9;
  return propellant * c.propellant + time * c.flight_time + risk * risk_term;
}

SearchResult searchStances(const Scenario& s, const SiteSource& sites, const HopCostModel& costs,
                           const std::vector<std::uint32_t>& start, double goal_height,
                           const SearchOptions& o, const std::function<bool()>& stop) {
  if (o.hop_at_once != 1) {
    throw InputError("the stance search moves one robot at a time; use the fixed gait for " +
                         std::to_string(o.hop_at_once) + " at once",
                     "--hop-at-once");
  }
  if (!(o.heuristic_weight >= 1.0)) {
    throw InputError("must be >= 1, got " + formatNumber(o.heuristic_weight), "heuristic_weight");
  }
  SearchResult out;
  const int n = static_cast<int>(start.size());
  const double mass = s.robot.mass;  // statics at the heaviest (take-off) mass: conservative
  const StanceChecker checker(s, sites, o.stance);
  double z0 = std::numeric_limits<double>::infinity();
  for (std::uint32_t site : start) z0 = std::min(z0, sites.site(site).position.z());
  const double goal_z = z0 + goal_height;
  const double per_metre =
      o.objective.propellant * costs.leastPropellantPerMetre(s.robot.dryMass()) +
      o.objective.time * costs.leastTimePerMetre();
  auto heuristic = [&](const std::vector<std::uint32_t>& st) {
    double h = 0.0;
    for (std::uint32_t site : st) h += std::max(0.0, goal_z - sites.site(site).position.z());
    return per_metre * h;
  };
  auto lowest = [&](const std::vector<std::uint32_t>& st) {
    double z = std::numeric_limits<double>::infinity();
    for (std::uint32_t site : st) z = std::min(z, sites.site(site).position.z());
    return z;
  };
  std::map<std::string, std::size_t> rejected;

  const StanceVerdict first = checker.check(start, mass, 0);
  if (!first.valid) {
    out.reason = "the start stance is not valid: " + first.reason;
    return out;
  }
  std::vector<Node> nodes;
  std::unordered_map<std::vector<std::uint32_t>, long, StanceHash> index;
  using Entry = std::pair<double, long>;  // (f, node), smallest f first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  nodes.push_back(Node{start, 0.0, -1, -1, {}, first.equilibrium_margin});
  index.emplace(start, 0);
  open.emplace(o.heuristic_weight * heuristic(start), 0);
  std::vector<char> closed;

  long goal = -1;
  std::vector<std::uint32_t> near;
  struct Candidate {
    double key;
    std::uint32_t site;
    HopCost cost;
  };
  std::vector<Candidate> cands;
  while (!open.empty()) {
    if (stop && stop()) {
      out.reason = "stopped by the termination condition";
      break;
    }
    const auto [f, id] = open.top();
    open.pop();
    if (static_cast<std::size_t>(id) < closed.size() && closed[static_cast<std::size_t>(id)])
      continue;
    if (closed.size() <= static_cast<std::size_t>(id))
      closed.resize(static_cast<std::size_t>(id) + 1, 0);
    closed[static_cast<std::size_t>(id)] = 1;
    const std::vector<std::uint32_t> stance = nodes[static_cast<std::size_t>(id)].stance;
    const double g = nodes[static_cast<std::size_t>(id)].g;
    out.best_height = std::max(out.best_height, lowest(stance) - z0);
    if (lowest(stance) >= goal_z - 1e-9) {
      goal = id;
      break;
    }
    if (++out.expansions > o.max_expansions) {
      out.reason = "gave up after " + std::to_string(o.max_expansions) + " expansions";
      break;
    }
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) order[static_cast<std::size_t>(r)] = r;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return sites.site(stance[static_cast<std::size_t>(a)]).position.z() <
             sites.site(stance[static_cast<std::size_t>(b)]).position.z();
    });
    order.resize(static_cast<std::size_t>(std::clamp(o.lowest_robots, 1, n)));
    for (int r : order) {
      const auto rs = static_cast<std::size_t>(r);
      const Eigen::Vector3d from = sites.site(stance[rs]).position;
      if (from.z() >= goal_z) continue;  // this robot is there already
      // Candidates: usable sites within reach that gain height, ranked by their cost plus the
      // weighted change of the heuristic.
      sites.near(from, o.reach, near);
      cands.clear();
      for (std::uint32_t t : near) {
        const PlannerSite& site = sites.site(t);
        if (!site.usable) continue;
        const Eigen::Vector3d d = site.position - from;
        if (d.z() < o.min_rise) continue;
        bool overlaps =
            false;  // cheap, so before the ranking: robot centres as the checker has them
        const Eigen::Vector3d centre = sites.robotCentre(t, s.robot.radius());
        for (int q = 0; q < n && !overlaps; ++q) {
          overlaps =
              q != r &&
              (sites.robotCentre(stance[static_cast<std::size_t>(q)], s.robot.radius()) - centre)
                      .norm() < s.robot.diameter;
        }
        if (overlaps) continue;
        const auto c = costs.cost(d.z(), std::hypot(d.x(), d.y()), mass);
        if (!c) continue;
        const double gain = std::min(site.position.z(), goal_z) - std::min(from.z(), goal_z);
        cands.push_back(
            {o.objective.of(*c, site.p_grip) - o.heuristic_weight * per_metre * gain, t, *c});
      }
      if (cands.empty()) {
        ++rejected["robot has no usable site within reach that gains height"];
        continue;
      }
      const auto k =
          std::min<std::size_t>(cands.size(), static_cast<std::size_t>(o.candidates_per_robot));
      std::partial_sort(cands.begin(), cands.begin() + static_cast<long>(k), cands.end(),
                        [](const Candidate& a, const Candidate& b) {
                          return a.key < b.key || (a.key == b.key && a.site < b.site);
                        });
      const StanceVerdict before = checker.check(stance, mass, dynamics::RobotMask{1} << r);
      if (!before.valid) {
        ++rejected[before.reason.substr(0, before.reason.find(','))];
        continue;
      }
      for (std::size_t c = 0; c < k; ++c) {
        std::vector<std::uint32_t> next = stance;
        next[rs] = cands[c].site;
        ++out.generated;
        if (index.count(next) != 0) continue;
        const StanceVerdict after = checker.check(next, mass, 0);
        if (!after.valid) {
          ++rejected[after.reason];
          continue;
        }
        const double g2 = g + o.objective.of(cands[c].cost, sites.site(cands[c].site).p_grip);
        const long nid = static_cast<long>(nodes.size());
        nodes.push_back(Node{next, g2, id, r, cands[c].cost, before.contingency_margin});
        index.emplace(next, nid);
        open.emplace(g2 + o.heuristic_weight * heuristic(next), nid);
      }
    }
  }
  for (const auto& [why, count] : rejected) out.rejections.emplace_back(why, count);
  std::sort(out.rejections.begin(), out.rejections.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  if (goal < 0) {
    if (out.reason.empty()) out.reason = "no stance left to expand";
    out.reason = "stuck at height " + formatNumber(out.best_height, 4) + " m of " +
                 formatNumber(goal_height, 4) + " (" + out.reason + ")";
    if (!out.rejections.empty()) {
      out.reason += "; most rejected: " + out.rejections.front().first + " (" +
                    std::to_string(out.rejections.front().second) + " times)";
    }
    return out;
  }
  for (long id = goal; id >= 0; id = nodes[static_cast<std::size_t>(id)].parent) {
    const Node& nd = nodes[static_cast<std::size_t>(id)];
    out.path.push_back(SearchStep{nd.stance, nd.robot, nd.cost, nd.margin});
  }
  std::reverse(out.path.begin(), out.path.end());
  out.solved = true;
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
    const auto r = static_cast<std::size_t>(step.robot);
    std::string why;
    std::optional<PlannedHop> hop =
        solveExactHop(s, sites, step.robot, prev.stance[r], step.stance[r], mass[r], clock, why);
    if (!hop) {
      out.reason = "hop " + std::to_string(k) + " of the search's path: " + why;
      plan.computeTotals();
      return out;
    }
    hop->contingency_margin = step.contingency_margin;
    mass[r] -= hop->propellant;
    clock += hop->duration;
    plan.hops.push_back(std::move(*hop));
  }
  plan.computeTotals();
  out.solved = search.solved;
  if (!out.solved) out.reason = search.reason;
  return out;
}

}  // namespace cliffhop::planner
