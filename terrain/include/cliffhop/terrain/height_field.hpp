#pragma once
/// \file height_field.hpp
/// A wall as a height field y = h(x, z) in the wall frame W (x along the wall, z up, y out of
/// the wall; rock where y < h): the fast local structure for sphere collision and signed
/// distance (clearance) that the hop optimiser queries millions of times. Heights are stored
/// at the vertices of a regular (x, z) grid, the surface is the triangulation of that grid
/// (each cell split along its (i, k)-(i+1, k+1) diagonal), so heights are exact for the
/// triangles and distances are exact distances to them. Ledges, overhangs and cracks are
/// steep triangles; a true undercut (two surfaces over one (x, z)) cannot be represented, and
/// FCL on the octree (fcl_terrain.hpp) is the general path for such terrain.
///
/// Beyond its edges the wall is continued by its edge heights (conservative for clearance).
/// An empty (default) height field is no terrain: distances +inf, no collisions.

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/core/signed_distance.hpp"

namespace cliffhop::terrain {

/// Height field y = h(x, z) on a regular grid; immutable after construction, safe to read
/// from threads.
class HeightField {
 public:
  /// Cells per side of a tile of the min/max pyramid used to prune distance searches.
  static constexpr int kTile = 8;

  HeightField() = default;
  /// Heights \p h (row-major, nx per row, rows of increasing z) at x_i = x0 + i spacing,
  /// z_k = z0 + k spacing. Needs nx, nz >= 2, spacing > 0 and finite heights (asserted).
  HeightField(double x0, double z0, double spacing, int nx, int nz, std::vector<float> h);

  [[nodiscard]] int nx() const noexcept { return nx_; }
  [[nodiscard]] int nz() const noexcept { return nz_; }
  [[nodiscard]] double x0() const noexcept { return x0_; }
  [[nodiscard]] double z0() const noexcept { return z0_; }
  [[nodiscard]] double spacing() const noexcept { return spacing_; }
  [[nodiscard]] bool empty() const noexcept { return h_.empty(); }
  [[nodiscard]] const std::vector<float>& heights() const noexcept { return h_; }
  /// Height at vertex (i, k) [m].
  [[nodiscard]] double at(int i, int k) const noexcept {
    return static_cast<double>(h_[static_cast<std::size_t>(k) * static_cast<std::size_t>(nx_) +
                                  static_cast<std::size_t>(i)]);
  }
  /// Lowest and highest height [m].
  [[nodiscard]] double minHeight() const noexcept { return min_h_; }
  [[nodiscard]] double maxHeight() const noexcept { return max_h_; }

  /// Height of the triangulated surface over (x, z) [m] (clamped to the grid).
  [[nodiscard]] double height(double x, double z) const noexcept;
  /// Height and its gradient (dh/dx, dh/dz) over (x, z); the gradient of the triangle there.
  [[nodiscard]] double heightAndGradient(double x, double z, Eigen::Vector2d& grad) const noexcept;
  /// Outward unit normal of the plane fitted over a square of side \p footprint centred on
  /// (x, z) (central differences of h at +-footprint/2; one cell at least).
  [[nodiscard]] Eigen::Vector3d normal(double x, double z, double footprint) const noexcept;

  /// Signed distance of \p p to the surface [m], negative inside the rock (y < h), exact for
  /// the triangulation within \p max_search of \p p; farther surface is not searched, so a
  /// point more than \p max_search from the wall gets an upper bound, the vertical gap
  /// |p_y - h| at most. \p gradient (if not null): unit vector pointing away from the rock.
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient,
                                      double max_search = 2.0) const noexcept;

  /// Whether a sphere of \p radius centred at \p c touches or enters the rock.
  [[nodiscard]] bool sphereCollides(const Eigen::Vector3d& c, double radius) const noexcept;

  /// \ref signedDistance as a SignedDistance sharing \p field.
  [[nodiscard]] static SignedDistance clearance(std::shared_ptr<const HeightField> field,
                                                double max_search = 2.0);

  /// Bytes held.
  [[nodiscard]] std::size_t memoryBytes() const noexcept;

 private:
  void buildTiles();
  /// Squared distance and nearest point over the triangles of cells [i0, i1) x [k0, k1).
  void searchCells(const Eigen::Vector3d& p, int i0, int i1, int k0, int k1, double& best2,
                   Eigen::Vector3d& best_q) const noexcept;

  double x0_{0.0};
  double z0_{0.0};
  double spacing_{1.0};
  double inv_spacing_{1.0};
  int nx_{0};
  int nz_{0};
  double min_h_{0.0};
  double max_h_{0.0};
  std::vector<float> h_;
  // Per tile of kTile x kTile cells (vertices [t kTile, (t + 1) kTile] inclusive): min, max h.
  int tx_{0};
  int tz_{0};
  std::vector<float> tile_min_;
  std::vector<float> tile_max_;
};

}  // namespace cliffhop::terrain
