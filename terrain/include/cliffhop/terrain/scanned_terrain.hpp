#pragma once
/// \file scanned_terrain.hpp
/// Terrain from measured points (a lidar scan of a cliff, or the occupied voxels of an octree
/// written elsewhere): the points' voxels make the octree; the highest voxel of each (x, z)
/// column makes the height field (holes filled from their neighbours); grip sites are spread
/// one per cube of the site spacing, each with the normal of a PCA plane fitted to the voxels
/// within normal_radius_m, oriented out of the wall (+y). A scan does not resolve
/// micro-roughness: every site takes the one region class `micro`.

#include <memory>
#include <span>

#include <Eigen/Core>

#include "cliffhop/core/fields.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/grip_site.hpp"
#include "cliffhop/terrain/terrain.hpp"

namespace cliffhop::terrain {

/// How a scan becomes a terrain.
struct ImportParams {
  double resolution{0.1};  ///< voxel size [m]
  WmParams micro{};        ///< micro-roughness assumed for the whole scan
  SiteParams sites{};      ///< grip-site placement and rating

  template <class S, class V>
  static void describe(S& s, V& v) {
    v.number("resolution_m", s.resolution, Bounds::openClosed(0.0, 10.0), "m",
             "voxel size of the octree and spacing of the height field");
    v.section("micro", s.micro, "micro-roughness assumed for the whole scan");
    v.section("sites", s.sites, "placement and rating of grip sites");
  }

  /// Throws InputError naming the key.
  void validate() const;
};

/// Terrain of \p points (frame W, finite; InputError for none or a non-finite one).
[[nodiscard]] Terrain terrainFromPoints(std::span<const Eigen::Vector3d> points,
                                        const ImportParams& params,
                                        const MicrospineParams& spines = {},
                                        const ProgressFn& progress = {});
/// Terrain of the occupied leaves of \p tree (kept as the terrain's octree; its resolution
/// replaces params.resolution). A pruned leaf counts as one point at its centre.
[[nodiscard]] Terrain terrainFromOctree(std::shared_ptr<octomap::OcTree> tree,
                                        const ImportParams& params,
                                        const MicrospineParams& spines = {});
/// readPointCloud then terrainFromPoints.
[[nodiscard]] Terrain importPointCloud(const std::filesystem::path& cloud,
                                       const ImportParams& params,
                                       const MicrospineParams& spines = {},
                                       const ProgressFn& progress = {});

}  // namespace cliffhop::terrain
