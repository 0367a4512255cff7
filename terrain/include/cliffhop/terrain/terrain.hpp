#pragma once
/// \file terrain.hpp
/// A terrain: the OctoMap octree of its surface, the wall's height field (fast clearance and
/// collision), its region classes and rated grip sites with their spatial index. Saved as an
/// octree file (`F.bt` or `F.ot`, OctoMap's formats) and a site file beside it (`F.sites`,
/// site_file.hpp). Built by generateCliff (cliff.hpp) or importPointCloud
/// (scanned_terrain.hpp), or loaded.
///
/// OctoMap appears here only as a forward declaration; include <octomap/OcTree.h> to use
/// \ref Terrain::octree. A terrain loaded with its site file builds its octree only when it is
/// first asked for: planning and simulation work on the height field and the sites, and the
/// octree of a kilometre of cliff is most of its memory and load time.

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "cliffhop/terrain/grip_site.hpp"
#include "cliffhop/terrain/height_field.hpp"
#include "cliffhop/terrain/microspine_params.hpp"
#include "cliffhop/terrain/site_index.hpp"

namespace octomap {
class OcTree;
}

namespace cliffhop::terrain {

/// Summary of a terrain (what `cliffhop terrain info` prints).
struct TerrainStats {
  Eigen::Vector3d bounds_min{Eigen::Vector3d::Zero()};  ///< of the occupied voxels [m]
  Eigen::Vector3d bounds_max{Eigen::Vector3d::Zero()};  ///< [m]
  double resolution{0.0};                               ///< voxel size [m]
  std::size_t occupied_voxels{0};  ///< occupied leaves (a pruned leaf counts once)
  std::size_t octree_nodes{0};     ///< all nodes of the octree
  std::size_t grip_sites{0};
  std::size_t usable_grip_sites{0};
  std::size_t memory_bytes{0};  ///< octree + height field + sites + index
  /// Over all sites: mean, smallest, largest of the mean holding force, and the mean of the
  /// 5th percentiles [N].
  double force_mean{0.0};
  double force_mean_min{0.0};
  double force_mean_max{0.0};
  double force_p05_mean{0.0};
  /// Over usable sites: mean of the mean holding force [N].
  double usable_force_mean{0.0};
  /// Sites and usable sites per region class.
  std::vector<std::array<std::size_t, 2>> sites_per_class;
};

class Terrain {
 public:
  Terrain();
  /// Takes ownership of everything; builds the site index.
  Terrain(std::shared_ptr<octomap::OcTree> tree, std::shared_ptr<const HeightField> field,
          std::vector<RegionClass> classes, std::vector<GripSite> sites, SiteParams params);
  ~Terrain();
  Terrain(Terrain&&) noexcept;
  Terrain& operator=(Terrain&&) noexcept;
  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;

  /// Loads \p path (`.bt` or `.ot`) and its site file if there is one. With a site file the
  /// octree file is checked whole at once (octree_file.hpp's checkOctree) but built on first use.
  /// Without a site file (an octree from elsewhere, such as a scan) the height field and the sites
  /// are derived from the occupied voxels as for a scanned cloud, with \p spines and \p params.
  /// InputError for a missing, truncated or corrupt file.
  [[nodiscard]] static Terrain load(const std::filesystem::path& path,
                                    const MicrospineParams& spines = {},
                                    const SiteParams& params = {});
  /// Writes the octree to \p path (format by extension, .bt or .ot) and the site file beside
  /// it, each atomically; the site file is written first, so a failure leaves no octree
  /// without its sites.
  void save(const std::filesystem::path& path) const;

  /// The part of the terrain with x in [x_min_m, x_max_m] and z in [z_min_m, z_max_m] (wall
  /// frame, metres): the octree's voxels whose centres lie there (all of y), the height field's
  /// nodes, the sites with their region classes and ratings, all as they are here. A window of a
  /// cliff is the same rock: for a study of one part of a scan or a generated cliff, or to plan
  /// the same climb on the part and on the whole. InputError naming the bound at fault when the
  /// window is inverted, not finite, or holds fewer than two height-field nodes along x or z.
  [[nodiscard]] Terrain window(double x_min_m, double x_max_m, double z_min_m,
                               double z_max_m) const;

  /// The octree, built from the loaded file's bytes on the first call (thread-safe).
  [[nodiscard]] const octomap::OcTree& octree() const { return *sharedOctree(); }
  [[nodiscard]] std::shared_ptr<const octomap::OcTree> sharedOctree() const;
  /// Voxel size of the octree [m].
  [[nodiscard]] double resolution() const { return resolution_; }
  [[nodiscard]] const HeightField& heightField() const { return *field_; }
  [[nodiscard]] const std::vector<RegionClass>& regionClasses() const { return classes_; }
  [[nodiscard]] const std::vector<GripSite>& sites() const { return sites_; }
  [[nodiscard]] const SiteIndex& siteIndex() const { return index_; }
  [[nodiscard]] const SiteParams& siteParams() const { return params_; }
  /// The rating of \p site's region class.
  [[nodiscard]] const GripRating& ratingOf(const GripSite& site) const {
    return classes_.at(site.region).rating;
  }

  /// Signed distance to the surface with gradient, from the height field (the hop
  /// optimiser's HopRequest::terrain). Shares the height field.
  [[nodiscard]] SignedDistance clearance(double max_search = 2.0) const;
  /// Whether a sphere touches the rock (height field).
  [[nodiscard]] bool sphereCollides(const Eigen::Vector3d& c, double radius) const {
    return field_->sphereCollides(c, radius);
  }

  [[nodiscard]] TerrainStats stats() const;

 private:
  struct OctreeStore;  // the tree, or the checked bytes it is built from
  std::shared_ptr<OctreeStore> tree_;
  double resolution_{0.0};
  std::shared_ptr<const HeightField> field_;
  std::vector<RegionClass> classes_;
  std::vector<GripSite> sites_;
  SiteParams params_;
  SiteIndex index_;
};

}  // namespace cliffhop::terrain
