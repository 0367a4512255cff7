#pragma once
/// \file site_index.hpp
/// A spatial index of grip sites for nearest and radius queries. A wall is nearly 2-D, so
/// sites are bucketed in a uniform grid over (x, z) (the wall plane of frame W); a query scans
/// the buckets its disc overlaps and filters by the true 3-D distance, so results are exact
/// for any terrain (a non-wall terrain is only slower). Positions are kept bucket by bucket
/// in float structure-of-arrays form, so the filter is a tight loop.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace cliffhop::terrain {

class SiteIndex {
 public:
  SiteIndex() = default;
  /// Index of \p positions (frame W) with buckets of side \p cell [m]; 0 chooses twice the
  /// mean site spacing sqrt(area / count) over the (x, z) extent (about 4 sites a bucket).
  /// Distances are evaluated in float (positions relative to the grid origin).
  explicit SiteIndex(std::span<const Eigen::Vector3d> positions, double cell = 0.0);

  [[nodiscard]] std::size_t size() const noexcept { return ids_.size(); }
  [[nodiscard]] double cellSize() const noexcept { return cell_; }

  /// Appends to \p out the indices of the sites within \p radius of \p p (3-D distance),
  /// after clearing it. Order: bucket by bucket (not by distance).
  void radius(const Eigen::Vector3d& p, double radius, std::vector<std::uint32_t>& out) const;
  /// Appends to \p out the indices of the sites whose z lies in [\p z_lo, \p z_hi] (frame W,
  /// within the float precision of the index), after clearing it: whole rows of buckets, so
  /// the cost is that of the band, not of the terrain.
  void band(double z_lo, double z_hi, std::vector<std::uint32_t>& out) const;
  /// Number of sites within \p radius of \p p.
  [[nodiscard]] std::size_t countInRadius(const Eigen::Vector3d& p, double radius) const;
  /// Index of the site nearest \p p within \p max_radius, or -1 when there is none.
  [[nodiscard]] std::int64_t nearest(
      const Eigen::Vector3d& p, double max_radius = std::numeric_limits<double>::infinity()) const;

  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  template <class F>
  void scan(const Eigen::Vector3d& p, double r, F&& f) const;

  double cell_{1.0};
  double inv_cell_{1.0};
  double x0_{0.0};
  double z0_{0.0};
  int nx_{0};
  int nz_{0};
  std::vector<std::uint32_t> start_;  // bucket b holds entries [start_[b], start_[b + 1])
  std::vector<std::uint32_t> ids_;    // site index of each entry
  std::vector<float> x_, y_, z_;      // position of each entry
};

}  // namespace cliffhop::terrain
