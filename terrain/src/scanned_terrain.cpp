#include "cliffhop/terrain/scanned_terrain.hpp"

#include <octomap/OcTree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/terrain/point_cloud.hpp"

namespace cliffhop::terrain {

namespace {

constexpr double kMaxColumns = 5e7;

std::uint64_t pack(const octomap::OcTreeKey& k) {
  return (static_cast<std::uint64_t>(k[2]) << 32) | (static_cast<std::uint64_t>(k[1]) << 16) |
         static_cast<std::uint64_t>(k[0]);
}
octomap::OcTreeKey unpack(std::uint64_t v) {
  return {static_cast<octomap::key_type>(v & 0xffffU),
          static_cast<octomap::key_type>((v >> 16) & 0xffffU),
          static_cast<octomap::key_type>((v >> 32) & 0xffffU)};
}

/// Points sorted into cubes of one size, for neighbourhood queries.
class CubeGrid {
 public:
  CubeGrid(const std::vector<Eigen::Vector3d>& pts, double cell) : pts_(pts), inv_(1.0 / cell) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kv;
    kv.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      kv.emplace_back(key(cube(pts[i])), static_cast<std::uint32_t>(i));
    }
    std::sort(kv.begin(), kv.end());
    keys_.reserve(kv.size());
    order_.reserve(kv.size());
    for (const auto& [k, i] : kv) {
      keys_.push_back(k);
      order_.push_back(i);
    }
  }
  template <class F>
  void neighbours(const Eigen::Vector3d& p, double r, F&& f) const {
    const Eigen::Vector3i c = cube(p);
    const double r2 = r * r;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const std::uint64_t k = key(c + Eigen::Vector3i(dx, dy, dz));
          auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
          for (; it != keys_.end() && *it == k; ++it) {
            const std::uint32_t i = order_[static_cast<std::size_t>(it - keys_.begin())];
            if ((pts_[i] - p).squaredNorm() <= r2) f(i);
          }
        }
      }
    }
  }

 private:
  [[nodiscard]] Eigen::Vector3i cube(const Eigen::Vector3d& p) const {
    return (p * inv_).array().floor().cast<int>();
  }
  static std::uint64_t key(const Eigen::Vector3i& c) {
    const auto k = [](int v) { return static_cast<std::uint64_t>(v + (1 << 20)) & 0x1fffffU; };
    return (k(c.z()) << 42) | (k(c.y()) << 21) | k(c.x());
  }
  const std::vector<Eigen::Vector3d>& pts_;
  double inv_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> order_;
};

/// Height field (highest voxel of each column, holes filled from the nearest filled column)
/// and grip sites from the occupied voxels \p keys (sorted, unique) of \p tree.
Terrain fromVoxels(std::shared_ptr<octomap::OcTree> tree, const std::vector<std::uint64_t>& keys,
                   const ImportParams& params, const MicrospineParams& spines,
                   const ProgressFn& progress) {
  if (keys.empty()) throw InputError("contains no occupied voxels, so no terrain");
  const double res = tree->getResolution();
  int kx0 = 1 << 16, kx1 = -1, kz0 = 1 << 16, kz1 = -1;
  std::vector<Eigen::Vector3d> centres(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const octomap::OcTreeKey k = unpack(keys[i]);
    kx0 = std::min(kx0, static_cast<int>(k[0]));
    kx1 = std::max(kx1, static_cast<int>(k[0]));
    kz0 = std::min(kz0, static_cast<int>(k[2]));
    kz1 = std::max(kz1, static_cast<int>(k[2]));
    const octomap::point3d c = tree->keyToCoord(k);
    centres[i] = {c.x(), c.y(), c.z()};
  }
  const int nx = std::max(2, kx1 - kx0 + 1);
  const int nz = std::max(2, kz1 - kz0 + 1);
  if (static_cast<double>(nx) * static_cast<double>(nz) > kMaxColumns) {
    throw InputError("spans " + std::to_string(nx) + " x " + std::to_string(nz) +
                         " columns at this resolution, more than " + formatNumber(kMaxColumns) +
                         ": use a coarser resolution",
                     "resolution_m");
  }
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz);
  std::vector<float> h(n, -std::numeric_limits<float>::infinity());
  std::vector<char> filled(n, 0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const octomap::OcTreeKey k = unpack(keys[i]);
    const std::size_t idx = static_cast<std::size_t>(k[2] - kz0) * static_cast<std::size_t>(nx) +
                            static_cast<std::size_t>(k[0] - kx0);
    h[idx] = std::max(h[idx], static_cast<float>(centres[i].y()));
    filled[idx] = 1;
  }
  // Holes take the height of the nearest filled column (breadth-first from all of them).
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < n; ++i) {
    if (filled[i] != 0) queue.push_back(i);
  }
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const int ix = static_cast<int>(i % static_cast<std::size_t>(nx));
    const int iz = static_cast<int>(i / static_cast<std::size_t>(nx));
    const int nb[4][2] = {{ix - 1, iz}, {ix + 1, iz}, {ix, iz - 1}, {ix, iz + 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[0] >= nx || q[1] < 0 || q[1] >= nz) continue;
      const std::size_t j = static_cast<std::size_t>(q[1]) * static_cast<std::size_t>(nx) +
                            static_cast<std::size_t>(q[0]);
      if (filled[j] != 0) continue;
      filled[j] = 1;
      h[j] = h[i];
      queue.push_back(j);
    }
  }
  const octomap::point3d origin = tree->keyToCoord(octomap::OcTreeKey(
      static_cast<octomap::key_type>(kx0), 0, static_cast<octomap::key_type>(kz0)));
  auto field =
      std::make_shared<const HeightField>(origin.x(), origin.z(), res, nx, nz, std::move(h));
  if (progress) progress(0.4, {});

  std::vector<RegionClass> classes{{"scan", params.micro, {}}};
  rateRegionClasses(classes, spines, params.sites);
  if (progress) progress(0.7, {});

  const std::vector<std::size_t> chosen = spreadSites(centres, params.sites.spacing);
  const CubeGrid grid(centres, params.sites.normal_radius);
  std::vector<GripSite> sites;
  sites.reserve(chosen.size());
  std::vector<std::uint32_t> nb;
  for (std::size_t c : chosen) {
    const Eigen::Vector3d& p = centres[c];
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int count = 0;
    grid.neighbours(p, params.sites.normal_radius, [&](std::uint32_t i) {
      mean += centres[i];
      ++count;
    });
    if (count < 3) continue;  // isolated: no plane to fit
    mean /= count;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    grid.neighbours(p, params.sites.normal_radius, [&](std::uint32_t i) {
      const Eigen::Vector3d d = centres[i] - mean;
      cov += d * d.transpose();
    });
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Vector3d normal = eig.eigenvectors().col(0);
    if (normal.y() < 0.0 || (std::abs(normal.y()) < 1e-9 && normal.z() < 0.0)) normal = -normal;
    const Eigen::Vector3d on_plane = p - (p - mean).dot(normal) * normal;
    sites.push_back(makeSite(on_plane, normal, 0, classes, params.sites));
  }
  if (progress) progress(1.0, {});
  return Terrain(std::move(tree), std::move(field), std::move(classes), std::move(sites),
                 params.sites);
}

}  // namespace

void ImportParams::validate() const {
  checkFields(*this);
  try {
    micro.validate();
  } catch (const InputError& e) {
    throw e.underKey("micro");
  }
}

Terrain terrainFromPoints(std::span<const Eigen::Vector3d> points, const ImportParams& params,
                          const MicrospineParams& spines, const ProgressFn& progress) {
  params.validate();
  if (points.empty()) throw InputError("contains no points");
  auto tree = std::make_shared<octomap::OcTree>(params.resolution);
  const float occupied = tree->getClampingThresMaxLog();
  std::vector<std::uint64_t> keys;
  keys.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite()) {
      throw InputError("point " + std::to_string(i) + " has a coordinate that is not finite");
    }
    octomap::OcTreeKey key;
    if (!tree->coordToKeyChecked(p.x(), p.y(), p.z(), key)) {
      throw InputError("point " + std::to_string(i) + " (" + formatNumber(p.x()) + ", " +
                       formatNumber(p.y()) + ", " + formatNumber(p.z()) +
                       ") lies outside the octree's reach of 32768 voxels from the origin at "
                       "this resolution");
    }
    keys.push_back(pack(key));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  for (std::uint64_t k : keys) tree->setNodeValue(unpack(k), occupied, true);
  tree->updateInnerOccupancy();
  tree->prune();
  if (progress) progress(0.2, {});
  return fromVoxels(std::move(tree), keys, params, spines, progress);
}

Terrain terrainFromOctree(std::shared_ptr<octomap::OcTree> tree, const ImportParams& params,
                          const MicrospineParams& spines) {
  ImportParams p = params;
  p.resolution = tree->getResolution();
  p.validate();
  std::vector<std::uint64_t> keys;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    keys.push_back(pack(tree->coordToKey(it.getCoordinate())));
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return fromVoxels(std::move(tree), keys, p, spines, {});
}

Terrain importPointCloud(const std::filesystem::path& cloud, const ImportParams& params,
                         const MicrospineParams& spines, const ProgressFn& progress) {
  params.validate();
  const std::vector<Eigen::Vector3d> pts = readPointCloud(cloud);
  try {
    return terrainFromPoints(pts, params, spines, progress);
  } catch (const InputError& e) {
    throw e.locatedIn(cloud.string(), 0);
  }
}

}  // namespace cliffhop::terrain
