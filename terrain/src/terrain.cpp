#include "cliffhop/terrain/terrain.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>

#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/terrain/octree_file.hpp"
#include "cliffhop/terrain/scanned_terrain.hpp"
#include "cliffhop/terrain/site_file.hpp"
#include "read_file.hpp"

namespace cliffhop::terrain {

namespace {
std::vector<Eigen::Vector3d> positionsOf(const std::vector<GripSite>& sites) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(sites.size());
  for (const auto& s : sites) p.push_back(s.position);
  return p;
}
}  // namespace

struct Terrain::OctreeStore {
  std::once_flag built;
  std::shared_ptr<octomap::OcTree> tree;
  std::string bytes;  // checked octree file, until the tree is built from it
  std::string name;

  explicit OctreeStore(std::shared_ptr<octomap::OcTree> t) : tree(std::move(t)) {
    std::call_once(built, [] {});
  }
  OctreeStore(std::string b, std::string n) : bytes(std::move(b)), name(std::move(n)) {}
};

Terrain::Terrain()
    : Terrain(std::make_shared<octomap::OcTree>(0.1), std::make_shared<HeightField>(), {}, {}, {}) {
}

Terrain::Terrain(std::shared_ptr<octomap::OcTree> tree, std::shared_ptr<const HeightField> field,
                 std::vector<RegionClass> classes, std::vector<GripSite> sites, SiteParams params)
    : tree_(std::make_shared<OctreeStore>(std::move(tree))),
      resolution_(tree_->tree->getResolution()),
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

std::shared_ptr<const octomap::OcTree> Terrain::sharedOctree() const {
  OctreeStore& store = *tree_;
  std::call_once(store.built, [&store] {
    store.tree = parseOctree(store.bytes, store.name);
    std::string().swap(store.bytes);
  });
  return store.tree;
}

Terrain Terrain::window(double x_min_m, double x_max_m, double z_min_m, double z_max_m) const {
  const auto check = [](double lo, double hi, const char* lo_name, const char* hi_name) {
    if (!std::isfinite(lo)) throw InputError("must be finite, got " + formatNumber(lo), lo_name);
    if (!std::isfinite(hi)) throw InputError("must be finite, got " + formatNumber(hi), hi_name);
    if (!(hi > lo)) {
      throw InputError("must be greater than the window's lower bound, " + formatNumber(lo) +
                           " m, got " + formatNumber(hi),
                       hi_name);
    }
  };
  check(x_min_m, x_max_m, "x_min_m", "x_max_m");
  check(z_min_m, z_max_m, "z_min_m", "z_max_m");

  // The height field's nodes inside the window.
  const HeightField& f = *field_;
  const double sp = f.spacing();
  const auto first = [&](double lo, double origin, int n) {
    return std::clamp(static_cast<int>(std::ceil((lo - origin) / sp - 1e-9)), 0, n);
  };
  const auto last = [&](double hi, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((hi - origin) / sp + 1e-9)), -1, n - 1);
  };
  const int i0 = first(x_min_m, f.x0(), f.nx()), i1 = last(x_max_m, f.x0(), f.nx());
  const int k0 = first(z_min_m, f.z0(), f.nz()), k1 = last(z_max_m, f.z0(), f.nz());
  const auto tooSmall = [&](const char* axis, double lo, double hi, double origin, int n) {
    return InputError("holds fewer than two of the terrain's height-field nodes along " +
                          std::string(axis) + " (from " + formatNumber(lo) + " to " +
                          formatNumber(hi) + " m; the terrain's run from " + formatNumber(origin) +
                          " to " + formatNumber(origin + (n - 1) * sp) + " m every " +
                          formatNumber(sp) + " m)",
                      std::string(axis) + "_min_m");
  };
  if (i1 - i0 < 1) throw tooSmall("x", x_min_m, x_max_m, f.x0(), f.nx());
  if (k1 - k0 < 1) throw tooSmall("z", z_min_m, z_max_m, f.z0(), f.nz());
  std::vector<float> h;
  h.reserve(static_cast<std::size_t>(i1 - i0 + 1) * static_cast<std::size_t>(k1 - k0 + 1));
  for (int k = k0; k <= k1; ++k) {
    for (int i = i0; i <= i1; ++i) h.push_back(static_cast<float>(f.at(i, k)));
  }
  auto field = std::make_shared<const HeightField>(f.x0() + i0 * sp, f.z0() + k0 * sp, sp,
                                                   i1 - i0 + 1, k1 - k0 + 1, std::move(h));

  // The voxels whose centres lie in the window, a pruned leaf taken voxel by voxel.
  const octomap::OcTree& from = octree();
  auto tree = std::make_shared<octomap::OcTree>(from.getResolution());
  const double res = from.getResolution();
  const auto inside = [&](const octomap::point3d& c) {
    return c.x() >= x_min_m && c.x() <= x_max_m && c.z() >= z_min_m && c.z() <= z_max_m;
  };
  double y_min = 0.0, y_max = 0.0, unused = 0.0;
  from.getMetricMin(unused, y_min, unused);
  from.getMetricMax(unused, y_max, unused);
  const octomap::point3d lo(static_cast<float>(x_min_m), static_cast<float>(y_min - res),
                            static_cast<float>(z_min_m));
  const octomap::point3d hi(static_cast<float>(x_max_m), static_cast<float>(y_max + res),
                            static_cast<float>(z_max_m));
  for (auto it = from.begin_leafs_bbx(lo, hi), end = from.end_leafs_bbx(); it != end; ++it) {
    const float value = it->getLogOdds();
    const double size = it.getSize();
    if (size <= res * 1.5) {
      if (inside(it.getCoordinate())) tree->setNodeValue(it.getKey(), value, true);
      continue;
    }
    const int n = static_cast<int>(std::lround(size / res));
    const octomap::point3d c = it.getCoordinate();
    const double base = -0.5 * size + 0.5 * res;
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        for (int d = 0; d < n; ++d) {
          const octomap::point3d v(static_cast<float>(c.x() + base + a * res),
                                   static_cast<float>(c.y() + base + b * res),
                                   static_cast<float>(c.z() + base + d * res));
          if (inside(v)) tree->setNodeValue(v, value, true);
        }
      }
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();

  std::vector<GripSite> sites;
  for (const GripSite& site : sites_) {
    const Eigen::Vector3d& q = site.position;
    if (q.x() >= x_min_m && q.x() <= x_max_m && q.z() >= z_min_m && q.z() <= z_max_m) {
      sites.push_back(site);
    }
  }
  return Terrain(std::move(tree), std::move(field), classes_, std::move(sites), params_);
}

SignedDistance Terrain::clearance(double max_search) const {
  return HeightField::clearance(field_, max_search);
}

Terrain Terrain::load(const std::filesystem::path& path, const MicrospineParams& spines,
                      const SiteParams& params) {
  std::string bytes = detail::readWholeFile(path, "octree file");
  const std::filesystem::path sites_path = siteFilePath(path);
  std::error_code ec;
  if (!std::filesystem::exists(sites_path, ec)) {
    std::shared_ptr<octomap::OcTree> tree = parseOctree(bytes, path.string());
    ImportParams ip;
    ip.resolution = tree->getResolution();
    ip.sites = params;
    return terrainFromOctree(std::move(tree), ip, spines);
  }
  const OctreeFileInfo info = checkOctree(bytes, path.string());
  SiteFileContents c = readSiteFile(sites_path);
  if (c.octree_bytes != bytes.size() || c.octree_fingerprint != fileFingerprint(bytes)) {
    throw InputError("belongs to another octree file than " + path.string() +
                         " (it was written with one of " + std::to_string(c.octree_bytes) +
                         " bytes, this one has " + std::to_string(bytes.size()) +
                         (c.octree_bytes == bytes.size() ? " but other contents" : "") +
                         "): generate or import the terrain again, or remove the site file to "
                         "derive the sites from the octree",
                     "", sites_path.string());
  }
  if (std::abs(c.resolution - info.resolution) > 1e-9 * c.resolution) {
    throw InputError("belongs to an octree of resolution " + formatNumber(c.resolution) +
                         " m, but " + path.string() + " has " + formatNumber(info.resolution) +
                         " m",
                     "", sites_path.string());
  }
  Terrain t;
  t.tree_ = std::make_shared<OctreeStore>(std::move(bytes), path.string());
  t.resolution_ = info.resolution;
  t.field_ = std::make_shared<const HeightField>(std::move(c.height_field));
  t.classes_ = std::move(c.classes);
  t.sites_ = std::move(c.sites);
  t.params_ = c.params;
  t.index_ = SiteIndex(positionsOf(t.sites_), 0.0);
  return t;
}

void Terrain::save(const std::filesystem::path& path) const {
  const std::string ext = path.extension().string();
  if (ext != ".bt" && ext != ".ot") {
    throw InputError(
        "must end in .bt (binary) or .ot (full) to be an OctoMap file, got '" + ext + "'", "",
        path.string());
  }
  // The octree's bytes first: the site file records their size and fingerprint.
  const std::string octree_bytes = encodeOctree(octree(), ext == ".bt");
  SiteFileContents c;
  c.resolution = resolution();
  c.octree_bytes = octree_bytes.size();
  c.octree_fingerprint = fileFingerprint(octree_bytes);
  c.params = params_;
  c.classes = classes_;
  c.height_field = *field_;
  c.sites = sites_;
  const std::filesystem::path sites_path = siteFilePath(path);
  writeSiteFile(c, sites_path);
  try {
    writeFileAtomically(
        path,
        [&](std::ostream& out) {
          out.write(octree_bytes.data(), static_cast<std::streamsize>(octree_bytes.size()));
        },
        std::ios::out | std::ios::binary);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(sites_path, ec);
    throw;
  }
}

TerrainStats Terrain::stats() const {
  TerrainStats s;
  s.resolution = resolution();
  const octomap::OcTree& tree = octree();
  s.octree_nodes = tree.size();
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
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
  s.memory_bytes = tree.memoryUsage() + field_->memoryBytes() + index_.memoryBytes() +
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
