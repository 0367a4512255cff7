#include "cliffhop/terrain/cliff.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "cliffhop/core/check_fields.hpp"
#include "cliffhop/core/constants.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/format.hpp"
#include "cliffhop/core/random.hpp"

namespace cliffhop::terrain {

namespace {

constexpr double kMaxColumns = 1e7;
constexpr double kMaxKeys = 32000.0;  // of OctoMap's 32768 voxels each side of the origin

// Streams of the feature generators under the cliff's seed (core/random.hpp blockGenerator).
enum Stream : std::uint64_t {
  kStreamRegions = 1,
  kStreamLedges,
  kStreamOverhangs,
  kStreamSlabs,
  kStreamCracks
};

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

/// 1 inside [a, b], falling smoothly to 0 over \p taper outside it.
double window(double a, double b, double taper, double x) {
  return smoothstep(a - taper, a, x) * (1.0 - smoothstep(b, b + taper, x));
}

class Uniform {
 public:
  explicit Uniform(Xoshiro256StarStar g) : g_(g) {}
  double operator()(double lo, double hi) { return lo + (hi - lo) * uniform01Fine(g_()); }

 private:
  Xoshiro256StarStar g_;
};

/// Number of features of density \p per_1000m2 on \p area: the expectation, rounded at random.
int featureCount(double per_1000m2, double area, Uniform& u) {
  const double mean = per_1000m2 * area / 1000.0;
  return static_cast<int>(std::floor(mean + u(0.0, 1.0)));
}

/// The grid of the wall: vertex (i, k) at x = (i + 1/2) r, z = (k + 1/2) r (voxel centres).
struct Grid {
  int nx{0};
  int nz{0};
  double r{0.1};
  [[nodiscard]] double x(int i) const { return (i + 0.5) * r; }
  [[nodiscard]] double z(int k) const { return (k + 0.5) * r; }
  [[nodiscard]] std::size_t at(int i, int k) const {
    return static_cast<std::size_t>(k) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  }
  [[nodiscard]] int colOf(double xv) const {
    return std::clamp(static_cast<int>(std::floor(xv / r - 0.5)), 0, nx - 1);
  }
  [[nodiscard]] int rowOf(double zv) const {
    return std::clamp(static_cast<int>(std::floor(zv / r - 0.5)), 0, nz - 1);
  }
};

/// RMS of a W-M surface over the plane: sqrt(sum of A^2 / 2) over its M (n_max + 1) terms.
double wmRms(const WmParams& p) {
  const double c = p.amplitudeConstant();
  double s = 0.0;
  for (int n = 0; n <= p.maxLevel(); ++n) {
    const double a = c * std::pow(p.gamma, (p.fractal_dimension - 3.0) * n);
    s += a * a;
  }
  return std::sqrt(0.5 * p.ridges * s);
}

/// What every step of the generation shares: the parameters, the grid, the seed.
struct Wall {
  const CliffParams& p;
  Grid g;
  std::uint64_t seed{0};
  double width{0.0};   // [m]
  double height{0.0};  // [m]
  double area{0.0};    // [m^2]
  [[nodiscard]] std::size_t cells() const {
    return static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.nz);
  }
};

/// Micro-roughness regions: Voronoi cells of jittered seeds, one class each.
void paintRegions(const Wall& wall, std::vector<std::uint8_t>& cls) {
  const CliffParams& p = wall.p;
  const Grid& g = wall.g;
  const double width = wall.width, height = wall.height;
  const std::uint64_t seed = wall.seed;
  const double s = p.region_size_m;
  const int cx = static_cast<int>(std::ceil(width / s)) + 1;
  const int cz = static_cast<int>(std::ceil(height / s)) + 1;
  struct Seed {
    double x, z;
    std::uint8_t c;
  };
  std::vector<Seed> seeds(static_cast<std::size_t>(cx) * static_cast<std::size_t>(cz));
  for (int b = 0; b < cz; ++b) {
    for (int a = 0; a < cx; ++a) {
      Uniform u(blockGenerator(
          seed, kStreamRegions,
          static_cast<std::uint64_t>(b) * 1000003ULL + static_cast<std::uint64_t>(a)));
      const double x = (a + u(0.0, 1.0)) * s;
      const double z = (b + u(0.0, 1.0)) * s;
      const double pick = u(0.0, 1.0);
      const std::uint8_t c = pick < p.fine_fraction                      ? kClassFine
                             : pick < p.fine_fraction + p.rough_fraction ? kClassRough
                                                                         : kClassRock;
      seeds[static_cast<std::size_t>(b) * static_cast<std::size_t>(cx) +
            static_cast<std::size_t>(a)] = {x, z, c};
    }
  }
  for (int k = 0; k < g.nz; ++k) {
    const double z = g.z(k);
    const int b0 = static_cast<int>(z / s);
    for (int i = 0; i < g.nx; ++i) {
      const double x = g.x(i);
      const int a0 = static_cast<int>(x / s);
      double best = 1e300;
      std::uint8_t c = kClassRock;
      for (int b = std::max(0, b0 - 1); b <= std::min(cz - 1, b0 + 1); ++b) {
        for (int a = std::max(0, a0 - 1); a <= std::min(cx - 1, a0 + 1); ++a) {
          const Seed& sd = seeds[static_cast<std::size_t>(b) * static_cast<std::size_t>(cx) +
                                 static_cast<std::size_t>(a)];
          const double d = (sd.x - x) * (sd.x - x) + (sd.z - z) * (sd.z - z);
          if (d < best) {
            best = d;
            c = sd.c;
          }
        }
      }
      cls[g.at(i, k)] = c;
    }
  }
}

/// Smooth slabs: polished class, relief damped to 15 % (\p damp per cell).
void paintSlabs(const Wall& wall, std::vector<float>& damp, std::vector<std::uint8_t>& cls) {
  const CliffParams& p = wall.p;
  const Grid& g = wall.g;
  const double width = wall.width, height = wall.height, area = wall.area;
  const std::uint64_t seed = wall.seed;
  Uniform u(blockGenerator(seed, kStreamSlabs, 0));
  const int count = featureCount(p.slabs_per_1000m2, area, u);
  for (int f = 0; f < count; ++f) {
    const double w = std::min(u(4.0, 10.0), width);
    const double hgt = std::min(u(8.0, 30.0), height);
    const double xa = u(0.0, width - w);
    const double za = u(0.0, height - hgt);
    for (int k = g.rowOf(za - 1.0); k <= g.rowOf(za + hgt + 1.0); ++k) {
      for (int i = g.colOf(xa - 1.0); i <= g.colOf(xa + w + 1.0); ++i) {
        const double m = window(xa, xa + w, 1.0, g.x(i)) * window(za, za + hgt, 1.0, g.z(k));
        float& d = damp[g.at(i, k)];
        d = std::min(d, static_cast<float>(1.0 - 0.85 * m));
        if (m > 0.5) cls[g.at(i, k)] = kClassSlab;
      }
    }
  }
}

/// Base slope and macro relief, row by row through the W-M profile tables; \p report is told
/// the share of the rows done.
std::vector<float> macroRelief(const Wall& wall, const std::vector<float>& damp,
                               const std::function<void(double)>& report) {
  const CliffParams& p = wall.p;
  const Grid& g = wall.g;
  std::vector<float> h(wall.cells());
  WmParams relief;
  relief.fractal_dimension = 2.3;
  relief.roughness = 1e-2;
  relief.sample_length = p.relief_wavelength_m;
  relief.gamma = 1.5;
  relief.ridges = 8;
  relief.smallest_wavelength =
      std::min(std::max(4.0 * g.r, p.relief_wavelength_m / 1000.0), 0.5 * p.relief_wavelength_m);
  relief.seed = p.seed;
  const WmSurface surface(relief);
  const double scale = p.relief_m > 0.0 ? p.relief_m / wmRms(relief) : 0.0;
  const WmProfileBasis basis(surface, 0.0, g.r);
  const double cot = std::cos(p.slope_deg * kDegToRad) / std::sin(p.slope_deg * kDegToRad);
  std::vector<double> z(static_cast<std::size_t>(g.nx)), dz(z.size()), d2z(z.size());
  for (int k = 0; k < g.nz; ++k) {
    const double zk = g.z(k);
    if (scale > 0.0) {
      surface.sampleProfile(basis, {g.x(0), zk}, 0, z.size(), z.data(), dz.data(), d2z.data());
    }
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t a = g.at(i, k);
      const double rel = scale > 0.0 ? scale * z[static_cast<std::size_t>(i)] : 0.0;
      h[a] = static_cast<float>(-zk * cot + rel * damp[a]);
    }
    if ((k & 255) == 0) report(static_cast<double>(k) / g.nz);
  }
  return h;
}

/// A shelf: h rises out of the wall by \p out over [z0, z1] (the underside, or the leaning
/// band) between xa and xb (tapered over \p taper) and drops back over one cell at the top.
void bulge(const Grid& g, std::vector<float>& h, double xa, double xb, double taper, double z0,
           double z1, double out) {
  for (int k = g.rowOf(z0); k <= g.rowOf(z1 + g.r) + 1 && k < g.nz; ++k) {
    const double zk = g.z(k);
    double s = 0.0;
    if (zk >= z0 && zk <= z1) {
      s = (zk - z0) / (z1 - z0);
    } else if (zk > z1 && zk <= z1 + g.r) {
      s = 1.0 - (zk - z1) / g.r;
    }
    if (s <= 0.0) continue;
    for (int i = g.colOf(xa - taper); i <= g.colOf(xb + taper); ++i) {
      h[g.at(i, k)] += static_cast<float>(out * s * window(xa, xb, taper, g.x(i)));
    }
  }
}

/// Ledges: a shelf over an overhanging underside.
void addLedges(const Wall& wall, std::vector<float>& h) {
  const CliffParams& p = wall.p;
  const double width = wall.width, height = wall.height, area = wall.area;
  Uniform u(blockGenerator(wall.seed, kStreamLedges, 0));
  const int count = featureCount(p.ledges_per_1000m2, area, u);
  for (int f = 0; f < count; ++f) {
    const double len = std::min(u(2.0, 12.0), width);
    const double xa = u(0.0, width - len);
    const double top = u(std::min(3.0, 0.5 * height), height - std::min(2.0, 0.25 * height));
    const double under = u(0.4, 1.2);
    const double depth = u(0.4, 1.5);
    bulge(wall.g, h, xa, xa + len, 0.5, top - under, top, depth);
  }
}

/// Overhanging bands leaning 10-40 deg beyond vertical.
void addOverhangs(const Wall& wall, std::vector<float>& h) {
  const CliffParams& p = wall.p;
  const double width = wall.width, height = wall.height, area = wall.area;
  Uniform u(blockGenerator(wall.seed, kStreamOverhangs, 0));
  const int count = featureCount(p.overhangs_per_1000m2, area, u);
  for (int f = 0; f < count; ++f) {
    const double len = std::min(u(4.0, 12.0), width);
    const double xa = u(0.0, width - len);
    const double band = std::min(u(3.0, 12.0), 0.5 * height);
    const double z0 = u(0.0, height - band - std::min(2.0, 0.25 * height));
    const double lean = u(10.0, 40.0) * kDegToRad;  // beyond vertical
    bulge(wall.g, h, xa, xa + len, 1.0, z0, z0 + band, band * std::tan(lean));
  }
}

/// Cracks: narrow grooves wandering up the wall, walls of rough rock.
void carveCracks(const Wall& wall, std::vector<float>& h, std::vector<std::uint8_t>& cls) {
  const CliffParams& p = wall.p;
  const Grid& g = wall.g;
  const double width = wall.width, height = wall.height, area = wall.area;
  Uniform u(blockGenerator(wall.seed, kStreamCracks, 0));
  const int count = featureCount(p.cracks_per_1000m2, area, u);
  for (int f = 0; f < count; ++f) {
    const double x0 = u(0.0, width);
    const double len = std::min(u(10.0, 60.0), height);
    const double za = u(0.0, height - len);
    const double amp = u(0.0, 1.0);
    const double wave = u(10.0, 30.0);
    const double phase = u(0.0, 2.0 * kPi);
    const double half = u(0.08, 0.2);
    const double depth = u(0.2, 0.5);
    for (int k = g.rowOf(za); k <= g.rowOf(za + len); ++k) {
      const double zk = g.z(k);
      const double xc = x0 + amp * std::sin(2.0 * kPi * zk / wave + phase);
      const double along = window(za + 1.0, za + len - 1.0, 1.0, zk);
      for (int i = g.colOf(xc - half - 0.2); i <= g.colOf(xc + half + 0.2); ++i) {
        const double d = std::abs(g.x(i) - xc);
        if (d < half) {
          const double q = d / half;
          h[g.at(i, k)] -= static_cast<float>(depth * along * (1.0 - q * q));
        }
        if (d < half + 0.15 && along > 0.0) cls[g.at(i, k)] = kClassRough;
      }
    }
  }
}

/// The occupied voxels of the surface, with the region class of each.
struct Voxels {
  std::shared_ptr<octomap::OcTree> tree;
  std::vector<Eigen::Vector3d> centres;
  std::vector<std::uint8_t> classes;
};

/// Voxels: each column from the lowest of its 4 neighbours up to its own height, so that steep
/// faces are closed; written with setNodeValue (no ray casting). \p report is told the share of
/// the rows done.
Voxels voxelise(const Grid& g, const std::vector<float>& h, const std::vector<std::uint8_t>& cls,
                const std::function<void(double)>& report) {
  const std::size_t n = h.size();
  auto tree = std::make_shared<octomap::OcTree>(g.r);
  const float occupied = tree->getClampingThresMaxLog();
  std::vector<Eigen::Vector3d> voxels;
  voxels.reserve(n + n / 4);
  std::vector<std::uint8_t> voxel_class;
  voxel_class.reserve(voxels.capacity());
  for (int k = 0; k < g.nz; ++k) {
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t a = g.at(i, k);
      const double top = h[a];
      double lo = top;
      if (i > 0) lo = std::min(lo, static_cast<double>(h[a - 1]));
      if (i + 1 < g.nx) lo = std::min(lo, static_cast<double>(h[a + 1]));
      if (k > 0) lo = std::min(lo, static_cast<double>(h[a - static_cast<std::size_t>(g.nx)]));
      if (k + 1 < g.nz)
        lo = std::min(lo, static_cast<double>(h[a + static_cast<std::size_t>(g.nx)]));
      const octomap::OcTreeKey kt = tree->coordToKey(g.x(i), top, g.z(k));
      const octomap::OcTreeKey kl = tree->coordToKey(g.x(i), lo + 0.5 * g.r, g.z(k));
      for (unsigned ky = std::min(kl[1], kt[1]); ky <= kt[1]; ++ky) {
        octomap::OcTreeKey key = kt;
        key[1] = static_cast<octomap::key_type>(ky);
        tree->setNodeValue(key, occupied, true);
        voxels.emplace_back(g.x(i), tree->keyToCoord(key[1]), g.z(k));
        voxel_class.push_back(cls[a]);
      }
    }
    if ((k & 255) == 0) report(static_cast<double>(k) / g.nz);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return {std::move(tree), std::move(voxels), std::move(voxel_class)};
}

}  // namespace

void CliffParams::validate() const {
  checkFields(*this);
  if (rough_fraction + fine_fraction > 1.0) {
    throw InputError("plus rough_fraction must be at most 1, got " +
                         formatNumber(rough_fraction + fine_fraction),
                     "fine_fraction");
  }
  const double columns = (width_m / resolution_m) * (height_m / resolution_m);
  if (columns > kMaxColumns) {
    throw InputError("gives " + formatNumber(columns, 3) + " surface columns for a " +
                         formatNumber(width_m) + " m x " + formatNumber(height_m) +
                         " m wall, more than " + formatNumber(kMaxColumns) +
                         ": use a coarser resolution or a smaller wall",
                     "resolution_m");
  }
  if (width_m < 2.0 * resolution_m || height_m < 2.0 * resolution_m) {
    throw InputError(
        "must be at most half of width_m and height_m, got " + formatNumber(resolution_m),
        "resolution_m");
  }
  // The wall recedes (or leans out) by height |cot(slope)|, plus relief and features.
  const double reach =
      std::max(width_m, height_m) +
      height_m * std::abs(std::cos(slope_deg * kDegToRad) / std::sin(slope_deg * kDegToRad)) +
      10.0 * relief_m + 20.0;
  if (reach / resolution_m > kMaxKeys) {
    throw InputError(
        "is too fine for a wall of this size: the octree reaches 32768 voxels "
        "each side of the origin, the wall spans " +
            formatNumber(reach / resolution_m, 3),
        "resolution_m");
  }
  const std::pair<const char*, const WmParams*> micro[] = {
      {"rock", &rock}, {"rough", &rough}, {"fine", &fine}, {"slab", &slab}};
  for (const auto& [key, w] : micro) {
    try {
      w->validate();
    } catch (const InputError& e) {
      throw e.underKey(key);
    }
  }
  sites.validate();
}

Terrain generateCliff(const CliffParams& p, const MicrospineParams& spines,
                      const ProgressFn& progress) {
  p.validate();
  const auto report = [&](double f) {
    if (progress) progress(f, {});
  };
  report(0.0);
  Wall wall{p, {}, static_cast<std::uint64_t>(p.seed)};
  Grid& g = wall.g;
  g.r = p.resolution_m;
  g.nx = std::max(2, static_cast<int>(std::lround(p.width_m / g.r)));
  g.nz = std::max(2, static_cast<int>(std::lround(p.height_m / g.r)));
  wall.width = g.nx * g.r;
  wall.height = g.nz * g.r;
  wall.area = wall.width * wall.height;

  // 1. Rate the region classes once each (docs/terrain.md: a site takes its class's rating).
  std::vector<RegionClass> classes{
      {"rock", p.rock, {}}, {"rough", p.rough, {}}, {"fine", p.fine, {}}, {"slab", p.slab, {}}};
  for (std::size_t c = 0; c < classes.size(); ++c) {
    std::vector<RegionClass> one{classes[c]};
    rateRegionClasses(one, spines, p.sites);
    classes[c] = one[0];
    report(0.35 * static_cast<double>(c + 1) / static_cast<double>(classes.size()));
  }
  // 2-6. Regions, slabs, relief, ledges, overhangs and cracks.
  std::vector<std::uint8_t> cls(wall.cells(), kClassRock);
  paintRegions(wall, cls);
  std::vector<float> h;
  {
    std::vector<float> damp(wall.cells(), 1.0F);
    paintSlabs(wall, damp, cls);
    h = macroRelief(wall, damp, [&](double f) { report(0.35 + 0.15 * f); });
  }
  addLedges(wall, h);
  addOverhangs(wall, h);
  carveCracks(wall, h, cls);
  report(0.5);

  // 7. The octree.
  Voxels voxels = voxelise(g, h, cls, [&](double f) { report(0.5 + 0.3 * f); });
  report(0.8);

  // 8. Height field and grip sites: one per cube of the site spacing, normal fitted over the
  //    robot's footprint, region class where it stands.
  auto field = std::make_shared<const HeightField>(g.x(0), g.z(0), g.r, g.nx, g.nz, std::move(h));
  const std::vector<std::size_t> chosen = spreadSites(voxels.centres, p.sites.spacing);
  std::vector<GripSite> sites;
  sites.reserve(chosen.size());
  for (std::size_t c : chosen) {
    const Eigen::Vector3d& v = voxels.centres[c];
    const Eigen::Vector3d nrm = field->normal(v.x(), v.z(), p.sites.footprint);
    sites.push_back(makeSite(v, nrm, voxels.classes[c], classes, p.sites));
  }
  report(1.0);
  return Terrain(std::move(voxels.tree), std::move(field), std::move(classes), std::move(sites),
                 p.sites);
}

}  // namespace cliffhop::terrain
