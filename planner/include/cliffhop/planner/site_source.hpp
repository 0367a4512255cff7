#pragma once
/// \file site_source.hpp
/// What the planner needs of a terrain: grip sites (where, facing which way, holding what, and
/// how likely a grip there holds), the sites near a point, and the clearance of a hop's arc.
/// A terrain from the terrain module provides it (terrain_sites.hpp); so does the flat
/// vertical wall used when no terrain is given (flat_wall_sites.hpp).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/hop/hop_request.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::planner {

/// One grip site as the planner sees it.
struct PlannerSite {
  Eigen::Vector3d position{Eigen::Vector3d::Zero()};  ///< point on the surface, frame W [m]
  Eigen::Vector3d normal{Eigen::Vector3d::UnitY()};   ///< outward unit normal [-]
  formation::GripCapacity grip{};                     ///< what a grip there holds
  /// Probability that a robot landing here grips (its holding force exceeds its weight) [-].
  double p_grip{1.0};
  bool usable{true};  ///< false: never land here
  /// How much farther out than its radius along the normal the centre of the source's robot
  /// sits when it grips here, because rock beside the site keeps the sphere off it [m].
  double standoff{0.0};
};

/// A set of grip sites with neighbourhood queries.
class SiteSource {
 public:
  virtual ~SiteSource() = default;
  /// Number of sites.
  [[nodiscard]] virtual std::size_t size() const = 0;
  /// Site \p i.
  [[nodiscard]] virtual const PlannerSite& site(std::size_t i) const = 0;
  /// Indices of the sites within \p radius [m] of \p p, in any order.
  virtual void near(const Eigen::Vector3d& p, double radius,
                    std::vector<std::uint32_t>& out) const = 0;
  /// Indices of the sites whose z lies in [\p z_lo, \p z_hi] [m], in any order, after
  /// clearing \p out: what a search confined to a band of a tall wall scans instead of every
  /// site. The default tests every site.
  virtual void inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const;
  /// The nearest usable site to \p p within \p radius [m], if any (the lowest index of
  /// those equally near).
  [[nodiscard]] virtual std::optional<std::uint32_t> nearestUsable(const Eigen::Vector3d& p,
                                                                   double radius) const;
  /// Farthest a site may lie in front of or behind the plane y = 0 for \ref nearAlongWall [m]:
  /// a rough wall's surface lies off it by its relief.
  static constexpr double kWallDepth = 5.0;
  /// Indices of sites whose (x, z) lie within \p radius [m] of (\p x, \p z) along the wall, at
  /// most kWallDepth off the plane y = 0 (and maybe a few more, which the caller filters), after
  /// clearing \p out.
  virtual void nearAlongWall(double x, double z, double radius,
                             std::vector<std::uint32_t>& out) const {
    near(Eigen::Vector3d(x, 0.0, z), std::hypot(radius, kWallDepth), out);
  }
  /// Terrain clearance for hop arcs; empty: the flat wall y = 0 of the hop optimiser.
  [[nodiscard]] virtual std::optional<SignedDistance> clearance() const = 0;
  /// Centre of a robot of radius \p radius [m] gripping site \p i [m]: out along the site's
  /// normal by the radius and the site's standoff (which is for the robot the source was made
  /// for).
  [[nodiscard]] Eigen::Vector3d robotCentre(std::size_t i, double radius) const {
    return site(i).position + (radius + site(i).standoff) * site(i).normal;
  }
};

/// The extent of the usable sites along the wall, frame W [m]; infinite bounds when none.
struct SiteExtent {
  double x_lo{std::numeric_limits<double>::infinity()}, x_hi{-x_lo};
  double z_lo{x_lo}, z_hi{-x_lo};
  [[nodiscard]] bool empty() const { return !(z_lo <= z_hi); }
};

/// The extent of \p sites' usable sites.
[[nodiscard]] SiteExtent usableExtent(const SiteSource& sites);

/// The lowest band of the wall above \p from_z and below \p goal_z [m] (frame W) without a
/// usable site anywhere across it, deeper than a hop's \p reach [m]: [the last usable site's z
/// below it, the first above it]. No hop crosses it, so it stops every route up. Empty when the
/// usable sites from \p from_z to the goal leave no such gap.
[[nodiscard]] std::optional<std::array<double, 2>> bareBandAbove(const SiteSource& sites,
                                                                 double from_z, double goal_z,
                                                                 double reach);

}  // namespace cliffhop::planner
