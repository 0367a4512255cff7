#include "cliffhop/planner/start_stance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/formation/tether_params.hpp"

namespace cliffhop::planner {
namespace {

// The moves of the layout to try, best first.
std::vector<Eigen::Vector3d> shiftsToTry(const Scenario& s, const SiteSource& sites,
                                         const StartSearch& o) {
  std::vector<Eigen::Vector3d> out;
  const double step = o.shift_step_m;
  if (o.shift_max_m > 0.0) {
    // Within a disc round the layout, nearest first.
    const int k = static_cast<int>(std::floor(o.shift_max_m / step));
    for (int i = -k; i <= k; ++i) {
      for (int j = -k; j <= k; ++j) {
        const Eigen::Vector3d d(i * step, 0.0, j * step);
        if (d.norm() <= o.shift_max_m + 1e-12 && (i != 0 || j != 0)) out.push_back(d);
      }
    }
    std::stable_sort(
        out.begin(), out.end(),
        [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.norm() < b.norm(); });
    return out;
  }
  // Along the foot: the layout's lowest robot from the lowest usable site up through the band,
  // lowest first, then nearest the layout's x; its robots anywhere within the sites' width.
  const SiteExtent rock = usableExtent(sites);
  if (rock.empty()) return out;
  const double x_lo = rock.x_lo, x_hi = rock.x_hi, z_lo = rock.z_lo;
  double px_lo = std::numeric_limits<double>::infinity(), px_hi = -px_lo, pz_lo = px_lo;
  for (const Eigen::Vector3d& p : s.formation.positions) {
    px_lo = std::min(px_lo, p.x());
    px_hi = std::max(px_hi, p.x());
    pz_lo = std::min(pz_lo, p.z());
  }
  const double dx_lo = x_lo - px_lo, dx_hi = x_hi - px_hi;
  const double dz0 = z_lo - pz_lo;
  const int rows = static_cast<int>(std::floor(o.shift_band_m / step));
  std::vector<double> dxs;
  for (double dx = std::ceil(dx_lo / step) * step; dx <= dx_hi + 1e-12; dx += step) {
    dxs.push_back(dx);
  }
  std::stable_sort(dxs.begin(), dxs.end(),
                   [](double a, double b) { return std::abs(a) < std::abs(b); });
  for (int j = 0; j <= rows; ++j) {
    for (double dx : dxs) out.emplace_back(dx, 0.0, dz0 + j * step);
  }
  return out;
}

// The usable site nearest (x, z) along the wall, within \p radius [m] in x and z: a rough wall's
// surface lies in front of or behind y = 0 by its relief, which the layout knows nothing of.
std::optional<std::uint32_t> nearestAlongWall(const SiteSource& sites, double x, double z,
                                              double radius, std::vector<std::uint32_t>& near) {
  sites.nearAlongWall(x, z, radius, near);
  std::optional<std::uint32_t> best;
  double best_d = radius;
  for (std::uint32_t i : near) {
    const PlannerSite& s = sites.site(i);
    const double d = std::hypot(s.position.x() - x, s.position.z() - z);
    if (s.usable && (d < best_d || (d == best_d && best && i < *best))) {
      best = i;
      best_d = d;
    }
  }
  return best;
}

// Where the layout lies outside the usable rock, when it does: "below the foot of the terrain
// (its lowest usable grip site is at z = 0.05 m)"; empty when it overlaps the rock.
std::string outsideTheRock(const Scenario& s, const SiteSource& sites, double radius) {
  const SiteExtent rock = usableExtent(sites);
  if (rock.empty()) return "the terrain has no usable grip site";
  const double x_lo = rock.x_lo, x_hi = rock.x_hi, z_lo = rock.z_lo, z_hi = rock.z_hi;
  const auto all = [&](auto outside) {
    return std::all_of(s.formation.positions.begin(), s.formation.positions.end(), outside);
  };
  if (all([&](const Eigen::Vector3d& p) { return p.z() < z_lo - radius; })) {
    return "the layout lies below the foot of the terrain (its lowest usable grip site is at z = " +
           formatNumber(z_lo, 4) + " m)";
  }
  if (all([&](const Eigen::Vector3d& p) { return p.z() > z_hi + radius; })) {
    return "the layout lies above the terrain's highest usable grip site (z = " +
           formatNumber(z_hi, 4) + " m)";
  }
  if (all([&](const Eigen::Vector3d& p) {
        return p.x() < x_lo - radius || p.x() > x_hi + radius;
      })) {
    return "the layout lies beside the terrain (its usable grip sites span x = " +
           formatNumber(x_lo, 4) + " to " + formatNumber(x_hi, 4) + " m)";
  }
  return {};
}

}  // namespace

std::string wallPointText(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x(), 4) + ", " + formatNumber(p.z(), 4) + ")";
}

std::vector<std::uint32_t> layoutStance(const Scenario& s, const SiteSource& sites, double radius,
                                        std::string& why, const Eigen::Vector3d& shift_W) {
  std::vector<std::uint32_t> stance, near;
  for (std::size_t r = 0; r < s.formation.positions.size(); ++r) {
    const Eigen::Vector3d p = s.formation.positions[r] + shift_W;
    const auto site = nearestAlongWall(sites, p.x(), p.z(), radius, near);
    if (!site) {
      why = "robot " + std::to_string(r + 1) + " has no usable grip site within " +
            formatNumber(radius, 3) + " m of its start " + wallPointText(p);
      return {};
    }
    stance.push_back(*site);
  }
  return stance;
}

StartStance findStartStance(const Scenario& s, const SiteSource& sites, const StartSearch& o) {
  if (!(o.site_radius_m > 0.0) || !std::isfinite(o.site_radius_m)) {
    throw InputError("must be > 0 m, got " + formatNumber(o.site_radius_m), "plan.site_radius_m");
  }
  if (!(o.shift_max_m >= 0.0) || !std::isfinite(o.shift_max_m)) {
    throw InputError("must be >= 0 m, got " + formatNumber(o.shift_max_m),
                     "plan.start_search_radius_m");
  }
  if (!(o.shift_step_m > 0.0) || !(o.shift_band_m >= 0.0)) {
    throw InputError("must be > 0 m", "start search step");
  }
  const StanceChecker checker(s, sites, o.stance);
  const std::vector<std::array<int, 2>> edges =
      formation::resolveTetherEdges(s.tethers, s.formation.robots);
  StartStance out;
  std::map<std::string, std::size_t> failures;
  // Whether the layout moved by d is near a start already tried.
  auto avoided = [&o](const Eigen::Vector3d& d) {
    return std::any_of(o.avoid_W.begin(), o.avoid_W.end(), [&](const Eigen::Vector3d& a) {
      return std::hypot(d.x() - a.x(), d.z() - a.z()) < o.avoid_radius_m;
    });
  };
  // Returns whether the layout moved by d stands (with every tether slack, when asked); counts
  // why not.
  auto attempt = [&](const Eigen::Vector3d& d, bool slack, std::string& why) {
    if (avoided(d)) return false;
    ++out.tried;
    std::vector<std::uint32_t> stance = layoutStance(s, sites, o.site_radius_m, why, d);
    if (stance.empty()) {
      ++failures["a robot has no usable grip site within " + formatNumber(o.site_radius_m, 3) +
                 " m of its place"];
      return false;
    }
    if (slack && formation::slackSpan(checker.centres(stance), edges) > s.tethers.rest_length) {
      return false;
    }
    const StanceVerdict v = checker.check(stance, s.robot.mass, 0);
    if (!v.valid()) {
      why = v.reason;
      ++failures[describe(v.code)];
      return false;
    }
    out.sites = std::move(stance);
    out.shift_W = d;
    out.verdict = v;
    return true;
  };
  std::string as_placed, why;
  // Made only when the layout as placed does not stand: along the foot of a tall wall they
  // look at every site.
  std::optional<std::vector<Eigen::Vector3d>> shifts;
  for (const bool slack : {true, false}) {
    if (attempt(Eigen::Vector3d::Zero(), slack, slack ? why : as_placed)) return out;
    if (!shifts) shifts = shiftsToTry(s, sites, o);
    for (const Eigen::Vector3d& d : *shifts) {
      if (attempt(d, slack, why)) return out;
    }
    if (slack) {
      out.tried = 0;  // count the places of the full search only
      failures.clear();
    }
  }
  out.reason = as_placed.empty() ? "no valid start stance away from the places already tried"
                                 : "no valid start stance: where the layout stands, " + as_placed;
  if (const std::string outside = outsideTheRock(s, sites, o.site_radius_m); !outside.empty()) {
    out.reason += " (" + outside + ")";
  }
  auto most = std::max_element(failures.begin(), failures.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
  if (out.tried > 1 && most != failures.end()) {
    out.reason += "; moved " +
                  (o.shift_max_m > 0.0 ? "up to " + formatNumber(o.shift_max_m, 3) + " m"
                                       : "along the foot of the cliff") +
                  " (" + std::to_string(out.tried - 1) +
                  " places), the commonest failure: " + most->first + " (" +
                  std::to_string(most->second) + " times)";
  }
  return out;
}

}  // namespace cliffhop::planner
