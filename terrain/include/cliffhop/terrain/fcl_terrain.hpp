#pragma once
/// \file fcl_terrain.hpp
/// Sphere-versus-terrain collision and distance with FCL 0.7 on the terrain's octree
/// (`fcl::OcTree<double>` sharing the `octomap::OcTree`): the general path, for any terrain,
/// and the reference the height field (height_field.hpp) is tested against. It is slow for
/// distance on a large tree (docs/terrain.md); the hop optimiser uses the height field.
///
/// FCL measures to the occupied voxels (boxes of the resolution), so it agrees with the
/// height field's triangulated surface within about a resolution. The octree holds the
/// surface shell only, so FCL's distance is not signed: a point deep in the rock is at a
/// positive distance from the shell, and FCL returns -1 for a sphere that overlaps a voxel.
/// FCL appears only in the .cpp.

#include <memory>

#include <Eigen/Core>

#include "cliffhop/terrain/height_field.hpp"

namespace octomap {
class OcTree;
}

namespace cliffhop::terrain {

class FclTerrain {
 public:
  /// Wraps \p tree (shared, not copied).
  explicit FclTerrain(std::shared_ptr<const octomap::OcTree> tree);
  ~FclTerrain();
  FclTerrain(FclTerrain&&) noexcept;
  FclTerrain& operator=(FclTerrain&&) noexcept;
  FclTerrain(const FclTerrain&) = delete;
  FclTerrain& operator=(const FclTerrain&) = delete;

  /// Whether a sphere of \p radius at \p c overlaps an occupied voxel (fcl::collide).
  [[nodiscard]] bool sphereCollides(const Eigen::Vector3d& c, double radius) const;
  /// Distance from the sphere's surface to the nearest occupied voxel [m] (fcl::distance);
  /// -1 when they overlap. \p nearest (if not null): the nearest point of the terrain.
  [[nodiscard]] double sphereDistance(const Eigen::Vector3d& c, double radius,
                                      Eigen::Vector3d* nearest = nullptr) const;
  /// Distance of a point to the nearest occupied voxel with its gradient (away from the
  /// voxel), as a SignedDistance; -1 inside a voxel (unsigned otherwise, see above).
  [[nodiscard]] SignedDistance clearance() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace cliffhop::terrain
