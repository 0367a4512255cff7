#include "cliffhop/terrain/terrain.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/terrain/octree_file.hpp"
#include "cliffhop/terrain/scanned_terrain.hpp"
#include "cliffhop/terrain/site_file.hpp"

namespace cliffhop::terrain {

namespace {
std::vector<Eigen::Vector3d> positionsOf(const std::vector<GripSite>& sites) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(sites.size());
  for (const auto& s : sites) p.push_back(s.position);
  return p;
}
}  // namespace

Terrain::Terrain()
    : tree_(std::make_shared<octomap::OcTree>(0.1)), field_(std::make_shared<HeightField>()) {}

Terrain::Terrain(std::shared_ptr<octomap::OcTree> tree, std::shared_ptr<const HeightField> field,
                 std::vector<RegionClass> classes, std::vector<GripSite> sites, SiteParams params)
    : tree_(std::move(tree)),
      field_(std::move(field)),
      classes_(std::move(classes)),
      sites_(std::move(sites)),
      params_(params) {
  const auto pos = positionsOf(sites_);
  index_ = SiteIndex(pos, 0.0);
}

Terrain::~Terrain() = default;
Terrain::Terrain(Terrain&&) noexcept = default;
Terrain& Terrain::operator=(Terrain&&) noexcept = default;

double Terrain::resolution() const { return tree_->getResolution(); }

SignedDistance Terrain::clearance(double max_search) const {
  return HeightField::clearance(field_, max_search);
}

Terrain Terrain::load(const std::filesystem::path& path, const MicrospineParams& spines,
                      const SiteParams& params) {
  std::shared_ptr<octomap::OcTree> tree = readOctree(path);
  const std::filesystem::path sites_path = siteFilePath(path);
  std::error_code ec;
  if (!std::filesystem::exists(sites_path, ec)) {
    ImportParams ip;
    ip.resolution = tree->getResolution();
    ip.sites = params;
    return terrainFromOctree(std::move(tree), ip, spines);
  }
  SiteFileContents c = readSiteFile(sites_path);
  if (std::abs(c.resolution - tree->getResolution()) > 1e-9 * c.resolution) {
    throw InputError("belongs to an octree of resolution " + formatNumber(c.resolution) +
                         " m, but " + path.string() + " has " +
                         formatNumber(tree->getResolution()) + " m",
                     "", sites_path.string());
  }
  auto field = std::make_shared<const HeightField>(std::move(c.height_field));
  return Terrain(std::move(tree), std::move(field), std::move(c.classes), std::move(c.sites),
                 c.params);
}

void Terrain::save(const std::filesystem::path& path) const {
  const std::string ext = path.extension().string();
  if (ext != ".bt" && ext != ".ot") {
    throw InputError(
        "must end in .bt (binary) or .ot (full) to be an OctoMap file, got '" + ext + "'", "",
        path.string());
  }
  SiteFileContents c;
  c.resolution = resolution();
  c.params = params_;
  c.classes = classes_;
  c.height_field = *field_;
  c.sites = sites_;
  const std::filesystem::path sites_path = siteFilePath(path);
  writeSiteFile(c, sites_path);
  try {
    writeOctree(*tree_, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(sites_path, ec);
    throw;
  }
}

TerrainStats Terrain::stats() const {
  TerrainStats s;
  s.resolution = resolution();
  s.octree_nodes = tree_->size();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    ++s.occupied_voxels;
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(half));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(half));
  }
  if (s.occupied_voxels > 0) {
    s.bounds_min = lo;
    s.bounds_max = hi;
  }
  s.grip_sites = sites_.size();
  s.memory_bytes = tree_->memoryUsage() + field_->memoryBytes() + index_.memoryBytes() +
                   sites_.capacity() * sizeof(GripSite);
  s.sites_per_class.assign(classes_.size(), {0, 0});
  double sum = 0.0, sum_p05 = 0.0, sum_usable = 0.0;
  s.force_mean_min = sites_.empty() ? 0.0 : inf;
  s.force_mean_max = 0.0;
  for (const auto& g : sites_) {
    sum += g.force_mean;
    sum_p05 += g.force_p05;
    s.force_mean_min = std::min(s.force_mean_min, g.force_mean);
    s.force_mean_max = std::max(s.force_mean_max, g.force_mean);
    if (g.region < s.sites_per_class.size()) ++s.sites_per_class[g.region][0];
    if (g.usable) {
      ++s.usable_grip_sites;
      sum_usable += g.force_mean;
      if (g.region < s.sites_per_class.size()) ++s.sites_per_class[g.region][1];
    }
  }
  if (!sites_.empty()) {
    s.force_mean = sum / static_cast<double>(sites_.size());
    s.force_p05_mean = sum_p05 / static_cast<double>(sites_.size());
  }
  if (s.usable_grip_sites > 0)
    s.usable_force_mean = sum_usable / static_cast<double>(s.usable_grip_sites);
  return s;
}

}  // namespace cliffhop::terrain
