#include "cliffhop/planner/terrain_sites.hpp"

#include <cmath>

namespace cliffhop::planner {

TerrainSites::TerrainSites(std::shared_ptr<const terrain::Terrain> terrain, double robot_mass,
                           double gravity)
    : terrain_(std::move(terrain)) {
  const double weight = robot_mass * gravity;
  sites_.reserve(terrain_->sites().size());
  for (const terrain::GripSite& g : terrain_->sites()) {
    PlannerSite p;
    p.position = g.position;
    p.normal = g.normal;
    p.usable = g.usable;
    p.grip =
        dynamics::GripCapacity{g.shear_capacity, g.pull_off_capacity, dynamics::GripCapacity::kInf};
    if (g.force_std > 0.0) {
      p.p_grip = 0.5 * std::erfc(-(g.force_mean - weight) / (g.force_std * std::sqrt(2.0)));
    } else {
      p.p_grip = g.force_mean >= weight ? 1.0 : 0.0;
    }
    sites_.push_back(p);
  }
}

void TerrainSites::near(const Eigen::Vector3d& p, double radius,
                        std::vector<std::uint32_t>& out) const {
  terrain_->siteIndex().radius(p, radius, out);
}

std::optional<dynamics::ClearanceQuery> TerrainSites::clearance() const {
  return dynamics::ClearanceQuery{terrain_->clearance()};
}

}  // namespace cliffhop::planner
