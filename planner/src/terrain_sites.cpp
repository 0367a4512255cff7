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

TerrainSites::TerrainSites(std::shared_ptr<const terrain::Terrain> terrain, double robot_mass,
                           double robot_radius, double gravity)
    : terrain_(std::move(terrain)) {
  const double weight = robot_mass * gravity;
  const SignedDistance distance = terrain_->clearance();
  const terrain::HeightField& field = terrain_->heightField();
  const double x_lo = field.x0();
  const double x_hi = field.x0() + (field.nx() - 1) * field.spacing();
  sites_.reserve(terrain_->sites().size());
  for (const terrain::GripSite& g : terrain_->sites()) {
    PlannerSite p;
    p.position = g.position;
    p.normal = g.normal;
    p.usable = g.usable;
    p.grip = formation::GripCapacity{g.shear_capacity, g.pull_off_capacity,
                                     formation::GripCapacity::kInf};
    if (g.force_std > 0.0) {
      p.p_grip = 0.5 * std::erfc(-(g.force_mean - weight) / (g.force_std * std::sqrt(2.0)));
    } else {
      p.p_grip = g.force_mean >= weight ? 1.0 : 0.0;
    }
    p.standoff =
        robot_radius > 0.0 ? standoffOf(distance, p.position, p.normal, robot_radius) : 0.0;
    // Held off by more than half its radius (a crack, a hollow narrower than the sphere), the
    // sphere's spines do not reach the site's rock.
    if (p.standoff > kReachableStandoff * robot_radius) p.usable = false;
    // A robot gripping beyond the ends of the cliff's height field (a site on the side of the
    // scanned or generated block) would hang off the terrain the planner and the hops see.
    const double centre_x = p.position.x() + (robot_radius + p.standoff) * p.normal.x();
    if (!field.empty() && (centre_x < x_lo || centre_x > x_hi)) p.usable = false;
    sites_.push_back(p);
  }
}

void TerrainSites::near(const Eigen::Vector3d& p, double radius,
                        std::vector<std::uint32_t>& out) const {
  terrain_->siteIndex().radius(p, radius, out);
}

std::optional<SignedDistance> TerrainSites::clearance() const { return terrain_->clearance(); }

}  // namespace cliffhop::planner
