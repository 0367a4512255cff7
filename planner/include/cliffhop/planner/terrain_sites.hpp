#pragma once
/// \file terrain_sites.hpp
/// A terrain of the terrain module (a generated cliff or a scan) as the planner's site source:
/// its rated grip sites, its site index and its height-field clearance.

#include <memory>
#include <vector>

#include "cliffhop/planner/lazy_site_source.hpp"
#include "cliffhop/terrain/terrain.hpp"

namespace cliffhop::planner {

/// Grip sites of a terrain::Terrain.
///
/// A site's grip is its design capacities in the wall frame: shear_capacity along the wall in
/// any direction and pull_off_capacity out of it (GripCapacity::isotropic's form; a site's own
/// slope is in its rating, not rotated into the statics). The probability that a robot of
/// mass \p robot_mass grips a site is that of its holding force exceeding the robot's weight,
/// from the site's mean and spread of holding force (normal approximation).
///
/// A sphere of radius \p robot_radius gripping a site in a hollow cannot sit with its centre
/// one radius out along the site's normal: the rock beside the site would be inside it. Each
/// site's standoff moves the centre out along the normal until the sphere clears the height
/// field (by 1 mm less than its radius at most), so that the robot's centre at a grip is
/// where the sphere rests and the hop arcs that leave it start clear. A site it would sit off by
/// more than half its radius (a crack, a hollow narrower than the sphere) is unusable: the
/// spines do not reach its rock (on the default cliff 4.8 % of the usable sites).
///
/// Sites are made planner sites when they are first looked at (lazy_site_source.hpp), so a
/// climb of 20 m up a kilometre of cliff pays for the sites it looks at, not for the 1.4
/// million it never reaches.
class TerrainSites final : public LazySiteSource {
 public:
  TerrainSites(std::shared_ptr<const terrain::Terrain> terrain, double robot_mass,
               double robot_radius, double gravity);

  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override;
  void inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const override;
  [[nodiscard]] std::optional<SignedDistance> clearance() const override;

  [[nodiscard]] const terrain::Terrain& terrain() const { return *terrain_; }

 private:
  [[nodiscard]] PlannerSite make(std::size_t i) const override;

  std::shared_ptr<const terrain::Terrain> terrain_;
  double weight_{0.0};  // of the robot [N]
  double radius_{0.0};  // of the robot [m]
  SignedDistance distance_;
};

}  // namespace cliffhop::planner
