#include "cliffhop/planner/flat_wall_sites.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"

namespace cliffhop::planner {

namespace {
// Sites per block (2^6): the gait looks at a few sites of a row at a time.
constexpr unsigned kBlockBits = 6;

std::size_t gridSize(double x_min, double x_max, double z_min, double z_max, double spacing) {
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    throw InputError("must be > 0 m, got " + formatNumber(spacing), "spacing_m");
  }
  if (!(x_max >= x_min) || !(z_max >= z_min)) {
    throw InputError("the wall's extent is empty", "extent");
  }
  const double nx = std::floor((x_max - x_min) / spacing + 1e-9) + 1;
  const double nz = std::floor((z_max - z_min) / spacing + 1e-9) + 1;
  if (!(nx * nz < 4e9)) {
    throw InputError("the wall's grid would have " + formatNumber(nx * nz, 3) +
                         " sites, more than a site index holds (4e9)",
                     "spacing_m");
  }
  return static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz);
}
}  // namespace

FlatWallSites::FlatWallSites(double x_min, double x_max, double z_min, double z_max, double spacing,
                             const formation::GripCapacity& grip, double p_grip)
    : LazySiteSource(gridSize(x_min, x_max, z_min, z_max, spacing), kBlockBits),
      x0_(x_min),
      z0_(z_min),
      spacing_(spacing),
      grip_(grip),
      p_grip_(p_grip) {
  nx_ = static_cast<int>(std::floor((x_max - x_min) / spacing + 1e-9)) + 1;
  nz_ = static_cast<int>(std::floor((z_max - z_min) / spacing + 1e-9)) + 1;
}

PlannerSite FlatWallSites::make(std::size_t i) const {
  PlannerSite s;
  s.position = positionOf(static_cast<int>(i % static_cast<std::size_t>(nx_)),
                          static_cast<int>(i / static_cast<std::size_t>(nx_)));
  s.grip = grip_;
  s.p_grip = p_grip_;
  return s;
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
      if ((positionOf(i, k) - p).squaredNorm() <= r2) {
        out.push_back(static_cast<std::uint32_t>(k * nx_ + i));
      }
    }
  }
}

std::optional<std::uint32_t> FlatWallSites::nearestUsable(const Eigen::Vector3d& p,
                                                          double radius) const {
  // Every site is usable: the grid points round the nearest, as SiteSource's query ranks them.
  const auto clampTo = [](double v, int n) {
    return static_cast<int>(std::clamp(std::round(v), 0.0, static_cast<double>(n - 1)));
  };
  const int ic = clampTo((p.x() - x0_) / spacing_, nx_);
  const int kc = clampTo((p.z() - z0_) / spacing_, nz_);
  std::optional<std::uint32_t> best;
  double best_d = std::numeric_limits<double>::infinity();
  const double r2 = radius * radius;
  for (int k = std::max(0, kc - 1); k <= std::min(nz_ - 1, kc + 1); ++k) {
    for (int i = std::max(0, ic - 1); i <= std::min(nx_ - 1, ic + 1); ++i) {
      const double d = (positionOf(i, k) - p).squaredNorm();
      const auto idx = static_cast<std::uint32_t>(k * nx_ + i);
      if (d <= r2 && (d < best_d || (d == best_d && best && idx < *best))) {
        best_d = d;
        best = idx;
      }
    }
  }
  return best;
}

void FlatWallSites::inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const {
  out.clear();
  const int k0 = std::max(0, static_cast<int>(std::ceil((z_lo - z0_) / spacing_ - 1e-9)));
  const int k1 = std::min(nz_ - 1, static_cast<int>(std::floor((z_hi - z0_) / spacing_ + 1e-9)));
  for (int k = k0; k <= k1; ++k) {
    const double z = z0_ + k * spacing_;
    if (z < z_lo || z > z_hi) continue;
    for (int i = 0; i < nx_; ++i) out.push_back(static_cast<std::uint32_t>(k * nx_ + i));
  }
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
