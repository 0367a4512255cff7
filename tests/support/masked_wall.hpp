#pragma once
/// \file masked_wall.hpp
/// A flat wall of grip sites with patches of bare rock: the sites inside any of the patches
/// (open rectangles in x and z) are unusable. For planner tests whose answer is known: a way
/// round a slab through its gap, a band with no way through, a foot without a place to stand.

#include <optional>
#include <vector>

#include "cliffhop/planner/flat_wall_sites.hpp"
#include "cliffhop/planner/site_source.hpp"

namespace cliffhop::test {

/// An open rectangle of the wall, x0 < x < x1 and z0 < z < z1 [m].
struct Patch {
  double x0, x1, z0, z1;
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const {
    return p.x() > x0 && p.x() < x1 && p.z() > z0 && p.z() < z1;
  }
};

class MaskedWall final : public planner::SiteSource {
 public:
  /// Sites every \p spacing [m] over x in [x0, x1], z in [z0, z1], each holding \p shear [N]
  /// along the wall (a tenth of it off the wall), but none inside \p bare.
  MaskedWall(double x0, double x1, double z0, double z1, double spacing, std::vector<Patch> bare,
             double shear = 45.0)
      : wall_(x0, x1, z0, z1, spacing, formation::GripCapacity::isotropic(shear, 0.1)) {
    for (std::size_t i = 0; i < wall_.size(); ++i) {
      planner::PlannerSite s = wall_.site(i);
      for (const Patch& patch : bare) s.usable = s.usable && !patch.contains(s.position);
      sites_.push_back(s);
    }
  }
  [[nodiscard]] std::size_t size() const override { return sites_.size(); }
  [[nodiscard]] const planner::PlannerSite& site(std::size_t i) const override { return sites_[i]; }
  void near(const Eigen::Vector3d& p, double radius,
            std::vector<std::uint32_t>& out) const override {
    wall_.near(p, radius, out);
  }
  [[nodiscard]] std::optional<SignedDistance> clearance() const override { return std::nullopt; }

 private:
  planner::FlatWallSites wall_;
  std::vector<planner::PlannerSite> sites_;
};

}  // namespace cliffhop::test
