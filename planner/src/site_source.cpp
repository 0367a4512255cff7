#include "cliffhop/planner/site_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {

void SiteSource::inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const {
  out.clear();
  for (std::size_t i = 0; i < size(); ++i) {
    const double z = site(i).position.z();
    if (z >= z_lo && z <= z_hi) out.push_back(static_cast<std::uint32_t>(i));
  }
}

std::optional<std::uint32_t> SiteSource::nearestUsable(const Eigen::Vector3d& p,
                                                       double radius) const {
  std::vector<std::uint32_t> idx;
  near(p, radius, idx);
  std::optional<std::uint32_t> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::uint32_t i : idx) {
    if (!site(i).usable) continue;
    const double d = (site(i).position - p).squaredNorm();
    if (d < best_d || (d == best_d && best && i < *best)) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

SiteExtent usableExtent(const SiteSource& sites) {
  SiteExtent e;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const PlannerSite& site = sites.site(i);
    if (!site.usable) continue;
    e.x_lo = std::min(e.x_lo, site.position.x());
    e.x_hi = std::max(e.x_hi, site.position.x());
    e.z_lo = std::min(e.z_lo, site.position.z());
    e.z_hi = std::max(e.z_hi, site.position.z());
  }
  return e;
}

std::optional<std::array<double, 2>> bareBandAbove(const SiteSource& sites, double from_z,
                                                   double goal_z, double reach) {
  std::vector<std::uint32_t> band;
  sites.inBand(from_z, goal_z + reach, band);
  std::vector<double> z;
  for (std::uint32_t i : band) {
    if (sites.site(i).usable) z.push_back(sites.site(i).position.z());
  }
  std::sort(z.begin(), z.end());
  for (std::size_t k = 1; k < z.size(); ++k) {
    if (z[k - 1] >= goal_z) break;
    if (z[k] - z[k - 1] > reach) return std::array<double, 2>{z[k - 1], z[k]};
  }
  return std::nullopt;
}

}  // namespace cliffhop::planner
