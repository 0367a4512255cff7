#pragma once
/// \file flat_wall_sites.hpp
/// The paper's idealised cliff: a flat vertical wall with grip sites on a square grid, all of
/// one grip; the terrain when none is given.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/formation/tether_statics.hpp"
#include "cliffhop/planner/lazy_site_source.hpp"
#include "cliffhop/planner/scenario.hpp"

namespace cliffhop::planner {

/// A flat vertical wall (the plane y = 0) with sites on a square grid, all of one grip: the
/// paper's idealised cliff, and the terrain when none is given. Its sites are made as they are
/// looked at (lazy_site_source.hpp): the paper's gait climbs 254 m on a grid of 1 cm, 8.9
/// million sites, of which it lands on a few thousand.
class FlatWallSites final : public LazySiteSource {
 public:
  /// Sites at x in [x_min, x_max], z in [z_min, z_max] every \p spacing [m], each holding
  /// \p grip, gripped with probability \p p_grip.
  FlatWallSites(double x_min, double x_max, double z_min, double z_max, double spacing,
                const formation::GripCapacity& grip, double p_grip = 1.0);
  FlatWallSites(FlatWallSites&&) noexcept = default;

  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override;
  /// From the grid: no site is looked at.
  [[nodiscard]] std::optional<std::uint32_t> nearestUsable(const Eigen::Vector3d& p,
                                                           double radius) const override;
  /// Every site lies in the plane y = 0.
  void nearAlongWall(double x, double z, double radius,
                     std::vector<std::uint32_t>& out) const override {
    near(Eigen::Vector3d(x, 0.0, z), radius, out);
  }
  void inBand(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const override;
  [[nodiscard]] std::optional<SignedDistance> clearance() const override { return std::nullopt; }

 private:
  [[nodiscard]] PlannerSite make(std::size_t i) const override;
  [[nodiscard]] Eigen::Vector3d positionOf(int i, int k) const {
    return {x0_ + i * spacing_, 0.0, z0_ + k * spacing_};
  }

  double x0_, z0_, spacing_;
  int nx_{0}, nz_{0};
  formation::GripCapacity grip_;
  double p_grip_;
};

/// The flat wall of a climb of \p scenario's formation: sites every \p spacing [m] from 1 m
/// either side of the formation and 0.5 m below its lowest robot up to \p z_top [m], each
/// holding \p spines engaged spines of the scenario's microspines (isotropic shear, the skin's
/// pull-off fraction). The one place the paper's idealised wall is built.
[[nodiscard]] FlatWallSites flatWallFor(const Scenario& scenario, double spines, double z_top,
                                        double spacing);

}  // namespace cliffhop::planner
