#include "cliffhop/planner/site_source.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {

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

FlatWallSites::FlatWallSites(double x_min, double x_max, double z_min, double z_max, double spacing,
                             const formation::GripCapacity& grip, double p_grip)
    : x0_(x_min), z0_(z_min), spacing_(spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw InputError("must be > 0 m, got " + formatNumber(spacing), "spacing_m");
  }
  if (!(x_max >= x_min) || !(z_max >= z_min)) {
    throw InputError("the wall's extent is empty", "extent");
  }
  nx_ = static_cast<int>(std::floor((x_max - x_min) / spacing + 1e-9)) + 1;
  nz_ = static_cast<int>(std::floor((z_max - z_min) / spacing + 1e-9)) + 1;
  sites_.reserve(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(nz_));
  for (int k = 0; k < nz_; ++k) {
    for (int i = 0; i < nx_; ++i) {
      PlannerSite s;
      s.position = Eigen::Vector3d(x0_ + i * spacing, 0.0, z0_ + k * spacing);
      s.grip = grip;
      s.p_grip = p_grip;
      sites_.push_back(s);
    }
  }
}

void FlatWallSites::near(const Eigen::Vector3d& p, double radius,
                         std::vector<std::uint32_t>& out) const {
  out.clear();
  const int i0 = std::max(0, static_cast<int>(std::floor((p.x() - radius - x0_) / spacing_)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((p.x() + radius - x0_) / spacing_)));
  const int k0 = std::max(0, static_cast<int>(std::floor((p.z() - radius - z0_) / spacing_)));
  const int k1 = std::min(nz_ - 1, static_cast<int>(std::ceil((p.z() + radius - z0_) / spacing_)));
  const double r2 = radius * radius;
  for (int k = k0; k <= k1; ++k) {
    for (int i = i0; i <= i1; ++i) {
      const auto idx = static_cast<std::uint32_t>(k * nx_ + i);
      if ((sites_[idx].position - p).squaredNorm() <= r2) out.push_back(idx);
    }
  }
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

FlatWallSites flatWallFor(const Scenario& s, double spines, double z_top, double spacing) {
  double x_min = 0.0, x_max = 0.0, z_min = 0.0;
  for (const auto& p : s.formation.positions) {
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    z_min = std::min(z_min, p.z());
  }
  return {x_min - 1.0,
          x_max + 1.0,
          z_min - 0.5,
          z_top,
          spacing,
          formation::GripCapacity::isotropic(spines * s.microspines.capacity_mean,
                                             s.microspines.pull_off_fraction)};
}

}  // namespace cliffhop::planner
