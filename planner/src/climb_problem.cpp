#include "cliffhop/planner/climb_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <queue>

#include "cliffhop/core/enclosing_ball.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {
namespace {

constexpr double kCutOff = 1e6;  // distance to go of a site the route cannot reach [m]

}  // namespace

std::pair<std::int8_t*, bool> ArcScreenCache::findOrInsert(std::uint64_t key, std::int8_t fresh) {
  if (2 * (used_ + 1) > keys_.size()) grow();
  const std::size_t mask = keys_.size() - 1;
  for (std::size_t i = (key * 0x9E3779B97F4A7C15ULL) >> 20U;; ++i) {
    i &= mask;
    if (keys_[i] == key) return {&levels_[i], false};
    if (keys_[i] == 0) {
      keys_[i] = key;
      levels_[i] = fresh;
      ++used_;
      return {&levels_[i], true};
    }
  }
}

void ArcScreenCache::grow() {
  std::vector<std::uint64_t> keys(std::max<std::size_t>(1024, 2 * keys_.size()), 0);
  std::vector<std::int8_t> levels(keys.size(), 0);
  const std::size_t mask = keys.size() - 1;
  for (std::size_t j = 0; j < keys_.size(); ++j) {
    if (keys_[j] == 0) continue;
    std::size_t i = (keys_[j] * 0x9E3779B97F4A7C15ULL) >> 20U;
    while (keys[i & mask] != 0) ++i;
    keys[i & mask] = keys_[j];
    levels[i & mask] = levels_[j];
  }
  keys_ = std::move(keys);
  levels_ = std::move(levels);
}

double SearchObjective::of(const HopCost& c, double p_grip) const {
  const double risk_term = p_grip > 0.0 ? -std::log(std::min(p_grip, 1.0)) : 1e9;
  return propellant * c.propellant + time * c.flight_time + risk * risk_term;
}

std::string SearchObjective::name() const {
  const int terms = (propellant > 0.0) + (time > 0.0) + (risk > 0.0);
  if (terms != 1) return "weighted";
  return propellant > 0.0 ? "propellant" : time > 0.0 ? "time" : "risk";
}

ClimbProblem::ClimbProblem(const Scenario& scenario, const SiteSource& sites,
                           const HopCostModel& costs, std::vector<std::uint32_t> start,
                           const ClimbGoal& goal, ClimbRules rules, SearchObjective objective)
    : scenario_(scenario),
      sites_(sites),
      costs_(costs),
      start_(std::move(start)),
      goal_(goal),
      goal_height_(goal.height_m),
      rules_(rules),
      objective_(objective),
      checker_(scenario, sites, rules.stance),
      clearance_(sites.clearance()) {
  if (start_.empty() || start_.size() > static_cast<std::size_t>(kMaxStanceRobots)) {
    throw InputError("a climb needs 1 to " + std::to_string(kMaxStanceRobots) + " robots, got " +
                         std::to_string(start_.size()),
                     "formation.robots");
  }
  for (std::uint32_t s : start_) {
    if (s >= sites.size()) {
      throw InputError("start site " + std::to_string(s) + " does not exist (" +
                           std::to_string(sites.size()) + " sites)",
                       "start");
    }
  }
  goal_.validate();
  if (!(rules_.reach > 0.0)) throw InputError("must be > 0", "reach");
  if (!(rules_.route_cell > 0.0)) throw InputError("must be > 0", "route_cell");
  std::sort(rules_.banned_hops.begin(), rules_.banned_hops.end());
  banned_ = rules_.banned_hops;
  if (rules_.hop_at_once < 1 || rules_.hop_at_once >= robots()) {
    throw InputError("must be 1 to " + std::to_string(robots() - 1) + ", got " +
                         std::to_string(rules_.hop_at_once),
                     "plan.hop_at_once");
  }
  if (objective_.propellant < 0.0 || objective_.time < 0.0 || objective_.risk < 0.0 ||
      objective_.propellant + objective_.time + objective_.risk <= 0.0) {
    throw InputError("weights must be >= 0 and not all 0", "objective");
  }
  z0_ = std::numeric_limits<double>::infinity();
  for (std::uint32_t s : start_) z0_ = std::min(z0_, sites.site(s).position.z());
  if (goal_.place_xz_m) {
    goal_z_ = goal_.place_xz_m->y();
    goal_height_ = goal_z_ - z0_;
  } else {
    goal_z_ = z0_ + goal_height_;
  }
  per_metre_ = objective_.propellant * costs_.leastPropellantPerMetre(scenario_.robot.dryMass()) +
               objective_.time * costs_.leastTimePerMetre();
  const formation::TetherNetwork net(scenario_.tethers, checker_.centres(start_));
  for (const std::array<int, 2>& e : net.edges()) {
    if (e[0] == 0 || e[1] == 0) {
      hub_robots_.push_back(std::max(e[0], e[1]) - 1);
    } else {
      robot_pairs_.push_back({e[0] - 1, e[1] - 1});
    }
  }
  buildRoute();
}

bool ClimbProblem::slackInFlight(std::span<const std::uint32_t> from,
                                 std::span<const std::uint32_t> to) const {
  if (rules_.flight_slack < 0.0) return true;
  const double reach = scenario_.tethers.rest_length + rules_.flight_slack;
  const double r = scenario_.robot.radius();
  const std::size_t n = from.size();
  // Only a tether with a flying robot at one end can pull a hop off its course: one between
  // two gripping robots may be taut (the stance's statics hold it) without touching the flight.
  std::array<bool, kMaxStanceRobots> flies{};
  for (std::size_t k = 0; k < n; ++k) flies[k] = from[k] != to[k];
  auto flying = [&](int robot) { return flies[static_cast<std::size_t>(robot)]; };
  std::vector<std::array<int, 2>> pairs;
  for (const std::array<int, 2>& e : robot_pairs_) {
    if (flying(e[0]) || flying(e[1])) pairs.push_back(e);
  }
  const bool hub = std::any_of(hub_robots_.begin(), hub_robots_.end(), flying);
  if (pairs.empty() && !hub) return true;
  std::array<Eigen::Vector3d, kMaxStanceRobots> a, b, p;
  for (std::size_t k = 0; k < n; ++k) {
    a[k] = sites_.robotCentre(from[k], r);
    b[k] = sites_.robotCentre(to[k], r);
  }
  std::array<Eigen::Vector3d, kMaxStanceRobots> tied;
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (std::size_t k = 0; k < n; ++k) p[k] = a[k] + s * (b[k] - a[k]);
    for (const std::array<int, 2>& e : pairs) {
      if ((p[static_cast<std::size_t>(e[0])] - p[static_cast<std::size_t>(e[1])]).norm() > reach)
        return false;
    }
    if (!hub) continue;
    // The massless hub pulls nobody while a point within the rest length of every robot tied
    // to it exists. Quick accept: the centroid reaches them all; else the smallest ball decides.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < hub_robots_.size(); ++k) {
      tied[k] = p[static_cast<std::size_t>(hub_robots_[k])];
      centroid += tied[k];
    }
    centroid /= static_cast<double>(hub_robots_.size());
    double farthest = 0.0;
    for (std::size_t k = 0; k < hub_robots_.size(); ++k) {
      farthest = std::max(farthest, (tied[k] - centroid).norm());
    }
    if (farthest <= reach) continue;
    const std::span<const Eigen::Vector3d> pts(tied.data(), hub_robots_.size());
    if (enclosingBall(pts).radius > reach) return false;
  }
  return true;
}

void ClimbProblem::buildRoute() {
  const double cell = rules_.route_cell;
  // The band of the wall the search keeps to.
  double start_lo = std::numeric_limits<double>::infinity(), start_hi = -start_lo;
  for (std::uint32_t s : start_) {
    start_lo = std::min(start_lo, sites_.site(s).position.z());
    start_hi = std::max(start_hi, sites_.site(s).position.z());
  }
  const double goal_lo = goal_.place_xz_m ? goal_z_ - goal_.radius_m : goal_z_;
  const double goal_hi = goal_.place_xz_m ? goal_z_ + goal_.radius_m : goal_z_;
  const double margin =
      std::max(rules_.band_margin, robots() * scenario_.tethers.max_length + rules_.reach);
  const double band_lo = std::min(start_lo, goal_lo) - margin;
  const double band_hi = std::max(start_hi, goal_hi) + margin;
  std::vector<std::uint32_t> band;
  sites_.inBand(band_lo, band_hi, band);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::uint32_t i : band) {
    lo = lo.cwiseMin(sites_.site(i).position);
    hi = hi.cwiseMax(sites_.site(i).position);
  }
  band_box_ = {lo, hi};
  const double x_max = hi.x();
  const double z_max = hi.z();
  // Cells on the wall's own lattice (multiples of the cell in frame W), not the band's nor the
  // site source's: the searches of one climb, each from where the last was planned round a
  // hop, see the same cells (a band cut off below the start would shift them), and so does a
  // window of the terrain (Terrain::window) where it holds the same rock.
  x_min_ = std::floor(lo.x() / cell + 1e-9) * cell;
  z_min_ = std::floor(lo.z() / cell + 1e-9) * cell;
  nx_ = static_cast<int>(std::floor((x_max - x_min_) / cell)) + 1;
  nz_ = static_cast<int>(std::floor((z_max - z_min_) / cell)) + 1;
  const auto cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_);
  std::vector<int> total(cells, 0), usable(cells, 0);
  cell_top_z_.assign(cells, -std::numeric_limits<double>::infinity());
  for (std::uint32_t i : band) {
    const std::size_t c = cellOf(sites_.site(i).position);
    ++total[c];
    if (sites_.site(i).usable) {
      ++usable[c];
      cell_top_z_[c] = std::max(cell_top_z_[c], sites_.site(i).position.z());
    }
  }
  // Dijkstra from the goal's rows over 8-neighbours; a cell's step costs its size times
  // 1 + 3 (share of its sites that do not hold).
  const double inf = std::numeric_limits<double>::infinity();
  route_.assign(cells, inf);
  auto factor = [&](std::size_t c) {
    return usable[c] == 0 ? inf : 1.0 + 3.0 * (1.0 - static_cast<double>(usable[c]) / total[c]);
  };
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  if (goal_.place_xz_m) {
    // The cells of usable rock that overlap the place's disc (every robot grips within it).
    const double half_diagonal = cell * std::sqrt(0.5);
    for (std::size_t c = 0; c < cells; ++c) {
      if (usable[c] == 0) continue;
      const double d = goal_.fromPlace(cellCentre(c));
      if (d > half_diagonal) continue;
      route_[c] = d;
      open.emplace(route_[c], c);
    }
  } else {
    // The goal's rows: those reaching above the goal, or the top row when the sites end below.
    const double seed_above = std::min(goal_z_, z_min_ + (nz_ - 1) * cell);
    for (int k = 0; k < nz_; ++k) {
      const double top = z_min_ + (k + 1) * cell;
      if (top <= seed_above) continue;
      const double centre = z_min_ + (k + 0.5) * cell;
      for (int i = 0; i < nx_; ++i) {
        const std::size_t c = static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_) +
                              static_cast<std::size_t>(i);
        if (usable[c] == 0) continue;
        route_[c] = goal_z_ - centre;  // may be < 0: exact for a flat wall below
        open.emplace(route_[c], c);
      }
    }
  }
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > route_[c]) continue;
    const int k = static_cast<int>(c / static_cast<std::size_t>(nx_));
    const int i = static_cast<int>(c % static_cast<std::size_t>(nx_));
    for (int dk = -1; dk <= 1; ++dk) {
      for (int di = -1; di <= 1; ++di) {
        if ((dk == 0 && di == 0) || k + dk < 0 || k + dk >= nz_ || i + di < 0 || i + di >= nx_)
          continue;
        const std::size_t n = static_cast<std::size_t>(k + dk) * static_cast<std::size_t>(nx_) +
                              static_cast<std::size_t>(i + di);
        const double step = cell * std::hypot(dk, di) * 0.5 * (factor(c) + factor(n));
        if (d + step < route_[n]) {
          route_[n] = d + step;
          open.emplace(route_[n], n);
        }
      }
    }
  }
  // Outside the band a site is never a way to the goal.
  site_to_go_.assign(sites_.size(), kCutOff);
  for (std::uint32_t i : band) {
    const Eigen::Vector3d& p = sites_.site(i).position;
    const std::size_t c = cellOf(p);
    if (goal_.place_xz_m) {
      // Never less than the straight way to the place's disc; the route's way round otherwise,
      // from the cell's centre, less how much nearer the place the site is than the centre (as
      // the height below the centre is added for a height goal): else every site of a cell is as
      // far to go as any other, and a hop within a cell, or to the next along a contour of the
      // route, makes no progress at all.
      const double straight = goal_.fromPlace(p);
      const double along = route_[c] + (straight - goal_.fromPlace(cellCentre(c)));
      site_to_go_[i] = straight <= 0.0            ? 0.0
                       : std::isfinite(route_[c]) ? std::max(straight, along)
                                                  : kCutOff;
      continue;
    }
    const double below = goal_z_ - p.z();
    if (below <= 0.0) {
      site_to_go_[i] = 0.0;
      continue;
    }
    const int k = static_cast<int>(c / static_cast<std::size_t>(nx_));
    const double centre = z_min_ + (k + 0.5) * cell;
    const double along = route_[c] + (centre - p.z());
    site_to_go_[i] = std::isfinite(route_[c]) ? std::max(below, along) : kCutOff;
  }
}

Eigen::Vector3d ClimbProblem::cellCentre(std::size_t c) const {
  const double cell = rules_.route_cell;
  const std::size_t row = c / static_cast<std::size_t>(nx_);  // the cell's index in z
  const std::size_t col = c % static_cast<std::size_t>(nx_);  // and in x
  return {x_min_ + (static_cast<double>(col) + 0.5) * cell, 0.0,
          z_min_ + (static_cast<double>(row) + 0.5) * cell};
}

std::size_t ClimbProblem::cellOf(const Eigen::Vector3d& p) const {
  const double cell = rules_.route_cell;
  const int i = std::clamp(static_cast<int>(std::floor((p.x() - x_min_) / cell)), 0, nx_ - 1);
  const int k = std::clamp(static_cast<int>(std::floor((p.z() - z_min_) / cell)), 0, nz_ - 1);
  return static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i);
}

bool ClimbProblem::cutOff(std::span<const std::uint32_t> stance) const {
  return std::any_of(stance.begin(), stance.end(),
                     [this](std::uint32_t s) { return site_to_go_[s] >= kCutOff; });
}

double ClimbProblem::reachableTopZ(std::span<const std::uint32_t> stance) const {
  // Flood the cells with usable sites from those of the stance (8-neighbours, as the route).
  std::vector<char> seen(cell_top_z_.size(), 0);
  std::vector<std::size_t> todo;
  double top = -std::numeric_limits<double>::infinity();
  for (std::uint32_t s : stance) {
    const std::size_t c = cellOf(sites_.site(s).position);
    top = std::max(top, sites_.site(s).position.z());
    if (!seen[c]) {
      seen[c] = 1;
      todo.push_back(c);
    }
  }
  while (!todo.empty()) {
    const std::size_t c = todo.back();
    todo.pop_back();
    top = std::max(top, cell_top_z_[c]);
    const int k = static_cast<int>(c / static_cast<std::size_t>(nx_));
    const int i = static_cast<int>(c % static_cast<std::size_t>(nx_));
    for (int dk = -1; dk <= 1; ++dk) {
      for (int di = -1; di <= 1; ++di) {
        if (k + dk < 0 || k + dk >= nz_ || i + di < 0 || i + di >= nx_) continue;
        const std::size_t n = static_cast<std::size_t>(k + dk) * static_cast<std::size_t>(nx_) +
                              static_cast<std::size_t>(i + di);
        if (seen[n] || !std::isfinite(cell_top_z_[n])) continue;
        seen[n] = 1;
        todo.push_back(n);
      }
    }
  }
  return top;
}

double ClimbProblem::toGo(std::uint32_t i) const { return site_to_go_[i]; }

double ClimbProblem::stanceToGo(std::span<const std::uint32_t> stance) const {
  double worst = 0.0;
  for (std::uint32_t s : stance) worst = std::max(worst, toGo(s));
  return worst;
}

double ClimbProblem::heuristic(std::span<const std::uint32_t> stance) const {
  double h = 0.0;
  for (std::uint32_t s : stance) h += toGo(s);
  return per_metre_ * h;
}

double ClimbProblem::heightClimbed(std::span<const std::uint32_t> stance) const {
  double z = std::numeric_limits<double>::infinity();
  for (std::uint32_t s : stance) z = std::min(z, sites_.site(s).position.z());
  return z - z0_;
}

std::vector<int> ClimbProblem::movers(std::span<const std::uint32_t> stance, bool every) const {
  std::vector<int> order;
  for (int r = 0; r < static_cast<int>(stance.size()); ++r) {
    if (toGo(stance[static_cast<std::size_t>(r)]) > 0.0) order.push_back(r);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return toGo(stance[static_cast<std::size_t>(a)]) > toGo(stance[static_cast<std::size_t>(b)]);
  });
  if (!every && order.size() > static_cast<std::size_t>(std::max(rules_.lowest_robots, 1))) {
    order.resize(static_cast<std::size_t>(std::max(rules_.lowest_robots, 1)));
  }
  return order;
}

int ClimbProblem::arcBow(std::uint32_t from, std::uint32_t to) const {
  if (!clearance_) return 0;  // the flat wall: the hop optimiser keeps off it
  const bool bows = bowed_arcs_ && rules_.arc_bulge > 0.0;
  if (!rules_.arc_cache || from == to) return screenArc(from, to, bows);
  constexpr std::int8_t kBowsUntried = -2;
  auto [level, fresh] = rules_.arc_cache->findOrInsert(hopKey(from, to), kBowsUntried);
  if (fresh || (bows && *level == kBowsUntried)) {
    const int screened = screenArc(from, to, bows);
    *level = static_cast<std::int8_t>(screened < 0 && !bows ? kBowsUntried : screened);
  }
  if (*level == kBowsUntried) return -1;
  return bows || *level == 0 ? *level : -1;
}

int ClimbProblem::screenArc(std::uint32_t from, std::uint32_t to, bool bowed) const {
  const double r = scenario_.robot.radius();
  const Eigen::Vector3d a = sites_.robotCentre(from, r), b = sites_.robotCentre(to, r);
  const double need = r - rules_.arc_allowance;
  const Eigen::Vector3d d = b - a;
  const int samples = std::max(3, static_cast<int>(std::ceil(d.norm() / 0.1)));
  // Away from the rock: the mean of the ends' outward normals.
  Eigen::Vector3d out = sites_.site(from).normal + sites_.site(to).normal;
  out = out.norm() > 1e-9 ? out.normalized() : Eigen::Vector3d::Zero();
  // The chord between the centres, then arcs bowed away from the rock by up to arc_bulge: a
  // screen, not the flight. (The coast's own shape, a throw topping out at the target, refuses
  // most hops up rough rock that the exact hop then makes by shaping its burn; the exact hop's
  // clearance constraints decide.)
  const double bulge = bowed ? rules_.arc_bulge : 0.0;
  const double bows[] = {0.0, 0.5 * bulge, bulge};
  for (int level = 0; level < 3; ++level) {
    const double bow = bows[level];
    bool clear = true;
    for (int j = 1; j < samples && clear; ++j) {
      const double t = static_cast<double>(j) / samples;
      if (t < 0.15 || t > 0.85) continue;  // the ends touch the wall
      clear = (*clearance_)(a + t * d + 4.0 * t * (1.0 - t) * bow * out, nullptr) >= need;
    }
    if (clear) return level;
    if (!(bulge > 0.0)) break;
  }
  return -1;
}

bool ClimbProblem::banned(std::uint32_t from, std::uint32_t to) const {
  return !banned_.empty() && std::binary_search(banned_.begin(), banned_.end(), hopKey(from, to));
}

void ClimbProblem::ban(std::span<const std::uint64_t> keys) const {
  for (std::uint64_t key : keys) {
    auto at = std::lower_bound(banned_.begin(), banned_.end(), key);
    if (at != banned_.end() && *at == key) continue;
    banned_.insert(at, key);
    // The landings ranked from the hop's site left it out only if it was banned then.
    from_cache_.erase(static_cast<std::uint32_t>(key >> 32U));
  }
}

std::optional<HopCost> ClimbProblem::hop(std::uint32_t from, std::uint32_t to,
                                         std::string* why) const {
  if (banned(from, to)) {
    if (why) *why = "the hop cannot be solved exactly";
    return std::nullopt;
  }
  const Eigen::Vector3d d = sites_.site(to).position - sites_.site(from).position;
  if (d.norm() > rules_.reach) {
    if (why) *why = "beyond reach";
    return std::nullopt;
  }
  const auto c = costs_.cost(d.z(), std::hypot(d.x(), d.y()), mass());
  if (!c) {
    if (why) *why = "no hop of the cost table lands there";
    return std::nullopt;
  }
  if (arcBow(from, to) < 0) {
    if (why) *why = "the hop's arc hits the terrain";
    return std::nullopt;
  }
  return c;
}

double ClimbProblem::hopObjective(const HopCost& cost, std::uint32_t to) const {
  return objective_.of(cost, sites_.site(to).p_grip);
}

ClimbProblem::FromSite ClimbProblem::rankFrom(std::uint32_t from, double progress_weight,
                                              std::size_t keep) const {
  FromSite out;
  const Eigen::Vector3d& p_from = sites_.site(from).position;
  std::vector<std::uint32_t> near;
  sites_.near(p_from, rules_.reach, near);
  std::size_t unusable = 0, backwards = 0, uncosted = 0, blocked = 0;
  std::vector<HopCandidate>& all = out.best;
  for (std::uint32_t t : near) {
    const PlannerSite& site = sites_.site(t);
    if (banned(from, t)) continue;
    const double gain = toGo(from) - toGo(t);
    if (gain < std::min(rules_.min_rise, toGo(from))) {  // near the goal, reaching it will do
      ++backwards;
      continue;
    }
    if (!site.usable) {
      ++unusable;
      continue;
    }
    const Eigen::Vector3d d = site.position - p_from;
    const auto c = costs_.cost(d.z(), std::hypot(d.x(), d.y()), mass());
    if (!c) {
      ++uncosted;
      continue;
    }
    all.push_back({t, *c, hopObjective(*c, t) - progress_weight * per_metre_ * gain});
  }
  // Rank, then check the arcs of the best only: the terrain query is the dear part.
  std::sort(all.begin(), all.end(), [](const HopCandidate& a, const HopCandidate& b) {
    return a.key < b.key || (a.key == b.key && a.site < b.site);
  });
  // Hops whose chord clears first, those that need a bowed arc after them, each in rank order
  // (the exact hop follows a straight chord most reliably, and the robot flies it best), the
  // arcs checked until keep of the first kind or twice keep in all are found.
  std::vector<HopCandidate> bowed;
  std::size_t kept = 0;
  std::size_t j = 0;
  for (; j < all.size() && kept < keep && kept + bowed.size() < 2 * keep; ++j) {
    const int bow = arcBow(from, all[j].site);
    if (bow == 0) {
      all[kept++] = all[j];
    } else if (bow > 0) {
      bowed.push_back(all[j]);
    } else {
      ++blocked;
    }
  }
  out.truncated = j < all.size();
  all.resize(kept);
  for (std::size_t b = 0; b < bowed.size() && all.size() < keep; ++b) all.push_back(bowed[b]);
  all.shrink_to_fit();
  if (all.empty()) {
    // Name what stopped the sites ahead (those that would make progress), the commonest first.
    const std::size_t worst = std::max({unusable, uncosted, blocked});
    out.none = near.empty()        ? "no grip site within reach"
               : worst == 0        ? "no site within reach makes progress"
               : worst == blocked  ? "every hop's arc within reach hits the terrain"
               : worst == uncosted ? "no hop of the cost table reaches the sites ahead"
                                   : "the sites ahead within reach do not hold (unusable)";
  }
  return out;
}

void ClimbProblem::candidates(std::span<const std::uint32_t> stance, int robot,
                              double progress_weight, std::vector<HopCandidate>& out) const {
  out.clear();
  if (progress_weight != from_cache_weight_) {
    from_cache_.clear();
    from_cache_weight_ = progress_weight;
  }
  const auto rs = static_cast<std::size_t>(robot);
  const std::uint32_t from = stance[rs];
  const auto want = static_cast<std::size_t>(std::max(rules_.candidates_per_robot, 1));
  // References into an unordered_map survive its rehashing (iterators do not).
  auto ranked = [&](std::uint32_t site) -> FromSite& {
    auto it = from_cache_.find(site);
    if (it == from_cache_.end()) {
      it = from_cache_.emplace(site, rankFrom(site, progress_weight, 4 * want)).first;
    }
    return it->second;
  };
  FromSite& here = ranked(from);
  if (here.best.empty()) {
    reject(here.none);
    return;
  }
  const double r = scenario_.robot.radius();
  std::size_t dead_ends = 0, taut = 0;
  std::vector<std::uint32_t> next;
  auto pick = [&]() {
    out.clear();
    dead_ends = taut = 0;
    // Copy: looking ahead may rank (and re-rank) other sites, never this one's list in place.
    const std::vector<HopCandidate> best = here.best;
    for (const HopCandidate& c : best) {
      const Eigen::Vector3d centre = sites_.robotCentre(c.site, r);
      bool overlaps = false;
      for (std::size_t q = 0; q < stance.size() && !overlaps; ++q) {
        overlaps = q != rs &&
                   (sites_.robotCentre(stance[q], r) - centre).norm() < scenario_.robot.diameter;
      }
      if (overlaps) continue;
      // A landing its tethers would not let it fly to is no candidate: offering it would
      // crowd out the shorter hops the formation allows.
      next.assign(stance.begin(), stance.end());
      next[rs] = c.site;
      if (!slackInFlight(stance, next)) {
        ++taut;
        continue;
      }
      // One hop of look-ahead: a site from which this robot could never hop on is a trap
      // that only backtracking over whole segments would get it out of.
      if (rules_.look_ahead && toGo(c.site) > 0.0 && ranked(c.site).best.empty()) {
        ++dead_ends;
        continue;
      }
      out.push_back(c);
      if (out.size() == want) break;
    }
  };
  pick();
  if (out.size() < want && here.truncated) {
    // The other robots or dead ends took too many of the best: rank every site from here, once.
    here = rankFrom(from, progress_weight, std::numeric_limits<std::size_t>::max());
    pick();
  }
  if (out.empty()) {
    reject(dead_ends > 0 ? "every site ahead within reach is a dead end"
           : taut > 0    ? std::string(kTautInFlight)
                         : "the sites within reach are taken by other robots");
  }
}

StanceVerdict ClimbProblem::arrive(std::span<const std::uint32_t> stance) const {
  StanceVerdict v = checker_.check(stance, mass(), 0);
  if (!v.valid()) reject(v.reason);
  return v;
}

StanceVerdict ClimbProblem::leave(std::span<const std::uint32_t> stance,
                                  formation::RobotMask hopping) const {
  if (leave_cached_ && hopping == leave_mask_ &&
      std::equal(stance.begin(), stance.end(), leave_stance_.begin(), leave_stance_.end())) {
    return leave_verdict_;
  }
  leave_verdict_ = checker_.check(stance, mass(), hopping);
  leave_stance_.assign(stance.begin(), stance.end());
  leave_mask_ = hopping;
  leave_cached_ = true;
  if (!leave_verdict_.valid()) {
    switch (leave_verdict_.code) {
      case StanceCode::kContingencyAnchorOverloaded:
      case StanceCode::kContingencyOverStretched:
      case StanceCode::kContingencyNoEquilibrium:
        // Counted together, whichever robot lets go first.
        reject(std::string(kContingencyWords));
        break;
      default:
        reject(leave_verdict_.reason);
    }
  }
  return leave_verdict_;
}

void ClimbProblem::allowBowedArcs(bool allow) const {
  if (allow == bowed_arcs_) return;
  bowed_arcs_ = allow;
  from_cache_.clear();  // the landings ranked from each site depend on the arcs allowed
}

void ClimbProblem::clearRejections() const {
  rejected_.clear();
  leave_cached_ = false;
  from_cache_.clear();
}

}  // namespace cliffhop::planner
