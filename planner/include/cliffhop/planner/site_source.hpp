#pragma once
/// \file site_source.hpp
/// What the planner needs of a terrain: grip sites (where, facing which way, holding what, and
/// how likely a grip there holds), the sites near a point, and the clearance of a hop's arc.
/// A terrain from the terrain module provides it (terrain_sites.hpp); so does the flat
/// vertical wall used when no terrain is given.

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
  /// The nearest usable site to \p p within \p radius [m], if any.
  [[nodiscard]] std::optional<std::uint32_t> nearestUsable(const Eigen::Vector3d& p,
                                                           double radius) const;
  /// Terrain clearance for hop arcs; empty: the flat wall y = 0 of the hop optimiser.
  [[nodiscard]] virtual std::optional<SignedDistance> clearance() const = 0;
  /// Centre of a robot of radius \p radius [m] gripping site \p i [m]: out along the site's
  /// normal by the radius and the site's standoff (which is for the robot the source was made
  /// for).
  [[nodiscard]] Eigen::Vector3d robotCentre(std::size_t i, double radius) const {
    return site(i).position + (radius + site(i).standoff) * site(i).normal;
  }
};

/// A flat vertical wall (the plane y = 0) with sites on a square grid, all of one grip: the
/// paper's idealised cliff, and the terrain when none is given.
class FlatWallSites final : public SiteSource {
 public:
  /// Sites at x in [x_min, x_max], z in [z_min, z_max] every \p spacing [m], each holding
  /// \p grip, gripped with probability \p p_grip.
  FlatWallSites(double x_min, double x_max, double z_min, double z_max, double spacing,
                const formation::GripCapacity& grip, double p_grip = 1.0);

  [[nodiscard]] std::size_t size() const override { return sites_.size(); }
  [[nodiscard]] const PlannerSite& site(std::size_t i) const override { return sites_[i]; }
  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override;
  [[nodiscard]] std::optional<SignedDistance> clearance() const override { return std::nullopt; }

 private:
  double x0_, z0_, spacing_;
  int nx_{0}, nz_{0};
  std::vector<PlannerSite> sites_;
};

/// The extent of the usable sites along the wall, frame W [m]; infinite bounds when none.
struct SiteExtent {
  double x_lo{std::numeric_limits<double>::infinity()}, x_hi{-x_lo};
  double z_lo{x_lo}, z_hi{-x_lo};
  [[nodiscard]] bool empty() const { return !(z_lo <= z_hi); }
};

/// The extent of \p sites' usable sites.
[[nodiscard]] SiteExtent usableExtent(const SiteSource& sites);

/// The flat wall of a climb of \p scenario's formation: sites every \p spacing [m] from 1 m
/// either side of the formation and 0.5 m below its lowest robot up to \p z_top [m], each
/// holding \p spines engaged spines of the scenario's microspines (isotropic shear, the skin's
/// pull-off fraction). The one place the paper's idealised wall is built.
[[nodiscard]] FlatWallSites flatWallFor(const Scenario& scenario, double spines, double z_top,
                                        double spacing);

}  // namespace cliffhop::planner
