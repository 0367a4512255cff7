#include "cliffhop/planner/terrain_sites.hpp"

#include <algorithm>
#include <cmath>

namespace cliffhop::planner {

namespace {

// Out along the normal from radius until the sphere clears the rock: Newton on the distance
// along the normal (its slope there is the distance gradient's normal component, kept from
// falling below kMinSlope where the rock runs along the normal), at most kMaxStandoff.
constexpr double kMaxStandoff = 0.5;   // [m]
constexpr double kStandoffTol = 1e-3;  // [m]
constexpr double kMinSlope = 0.1;      // [-]
// The farthest a gripping sphere sits off its site, in radii: farther, its spines miss the rock.
constexpr double kReachableStandoff = 0.5;

double standoffOf(const SignedDistance& distance, const Eigen::Vector3d& p,
                  const Eigen::Vector3d& n, double radius) {
  double extra = 0.0;
  for (int k = 0; k < 50; ++k) {
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    const double overlap = radius - distance(p + (radius + extra) * n, &grad);
    if (overlap <= kStandoffTol) break;
    extra = std::min(extra + overlap / std::max(grad.dot(n), kMinSlope), kMaxStandoff);
    if (extra >= kMaxStandoff) break;
  }
  return extra;
}

}  // namespace

// Sites per block (2^10): a band of the wall a few site spacings high.
constexpr unsigned kBlockBits = 10;

TerrainSites::TerrainSites(std::shared_ptr<const terrain::Terrain> terrain, double robot_mass,
                           double robot_radius, double gravity)
    : LazySiteSource(terrain->sites().size(), kBlockBits),
      terrain_(std::move(terrain)),
      weight_(robot_mass * gravity),
      radius_(robot_radius),
      distance_(terrain_->clearance()) {}

PlannerSite TerrainSites::make(std::size_t i) const {
  const terrain::GripSite& g = terrain_->sites()[i];
  const terrain::HeightField& field = terrain_->heightField();
  PlannerSite p;
  p.position = g.position;
  p.normal = g.normal;
  p.usable = g.usable;
  p.grip =
      formation::GripCapacity{g.shear_capacity, g.pull_off_capacity, formation::GripCapacity::kInf};
  if (g.force_std > 0.0) {
    p.p_grip = 0.5 * std::erfc(-(g.force_mean - weight_) / (g.force_std * std::sqrt(2.0)));
  } else {
    p.p_grip = g.force_mean >= weight_ ? 1.0 : 0.0;
  }
  p.standoff = radius_ > 0.0 ? standoffOf(distance_, p.position, p.normal, radius_) : 0.0;
  // Held off by more than half its radius (a crack, a hollow narrower than the sphere), the
  // sphere's spines do not reach the site's rock.
  if (p.standoff > kReachableStandoff * radius_) p.usable = false;
  // A robot gripping beyond the ends of the cliff's height field (a site on the side of the
  // scanned or generated block) would hang off the terrain the planner and the hops see.
  const double x_lo = field.x0();
  const double x_hi = field.x0() + (field.nx() - 1) * field.spacing();
  const double centre_x = p.position.x() + (radius_ + p.standoff) * p.normal.x();
  if (!field.empty() && (centre_x < x_lo || centre_x > x_hi)) p.usable = false;
  return p;
}

void TerrainSites::near(const Eigen::Vector3d& p, double radius,
                        std::vector<std::uint32_t>& out) const {
  terrain_->siteIndex().radius(p, radius, out);
}

void TerrainSites::inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const {
  // The index's band is in float; the exact test is on the site's own position.
  const double pad = 1e-3 * (1.0 + std::max(std::abs(z_lo), std::abs(z_hi)));
  terrain_->siteIndex().band(z_lo - pad, z_hi + pad, out);
  const auto& all = terrain_->sites();
  std::erase_if(out, [&](std::uint32_t i) {
    const double z = all[i].position.z();
    return !(z >= z_lo && z <= z_hi);
  });
}

std::optional<SignedDistance> TerrainSites::clearance() const { return terrain_->clearance(); }

}  // namespace cliffhop::planner
