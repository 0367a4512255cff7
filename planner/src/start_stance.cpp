#include "cliffhop/planner/start_stance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {
namespace {

std::string where(const Eigen::Vector3d& p) {
  return "(" + formatNumber(p.x(), 4) + ", " + formatNumber(p.z(), 4) + ")";
}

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
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, z_lo = x_lo;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const PlannerSite& site = sites.site(i);
    if (!site.usable) continue;
    x_lo = std::min(x_lo, site.position.x());
    x_hi = std::max(x_hi, site.position.x());
    z_lo = std::min(z_lo, site.position.z());
  }
  if (!std::isfinite(z_lo)) return out;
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

}  // namespace

std::vector<std::uint32_t> layoutStance(const Scenario& s, const SiteSource& sites, double radius,
                                        std::string& why, const Eigen::Vector3d& shift_W) {
  std::vector<std::uint32_t> stance;
  for (std::size_t r = 0; r < s.formation.positions.size(); ++r) {
    const Eigen::Vector3d p = s.formation.positions[r] + shift_W;
    const auto site = sites.nearestUsable(Eigen::Vector3d(p.x(), 0.0, p.z()), radius);
    if (!site) {
      why = "robot " + std::to_string(r + 1) + " has no usable grip site within " +
            formatNumber(radius, 3) + " m of its start " + where(p);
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
  StartStance out;
  std::map<std::string, std::size_t> failures;
  // Returns whether the layout moved by d stands; counts why not.
  auto attempt = [&](const Eigen::Vector3d& d, std::string& why) {
    ++out.tried;
    std::vector<std::uint32_t> stance = layoutStance(s, sites, o.site_radius_m, why, d);
    if (stance.empty()) {
      ++failures["a robot has no usable grip site within " + formatNumber(o.site_radius_m, 3) +
                 " m of its place"];
      return false;
    }
    const StanceVerdict v = checker.check(stance, s.robot.mass, 0);
    if (!v.valid()) {
      why = v.reason;
      ++failures[toString(v.code)];
      return false;
    }
    out.sites = std::move(stance);
    out.shift_W = d;
    out.verdict = v;
    return true;
  };
  std::string as_placed;
  if (attempt(Eigen::Vector3d::Zero(), as_placed)) return out;
  std::string why;
  for (const Eigen::Vector3d& d : shiftsToTry(s, sites, o)) {
    if (attempt(d, why)) return out;
  }
  out.reason = "no valid start stance: where the layout stands, " + as_placed;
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
