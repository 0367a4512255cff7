// Terrain at the metre scale: generating the default 300 m x 20 m cliff at 0.1 m with rated
// grip sites (time and peak memory), grip-site radius and nearest queries, sphere collision
// and clearance against the height field and against FCL on the octree, side by side.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "cliffhop/core/random.hpp"
#include "cliffhop/terrain/cliff.hpp"
#include "cliffhop/terrain/fcl_terrain.hpp"
#include "cliffhop/terrain/terrain.hpp"

namespace {

using cliffhop::terrain::CliffParams;
using cliffhop::terrain::Terrain;

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

/// The default cliff, generated once and shared by the query benchmarks.
const Terrain& defaultCliff() {
  static const Terrain t = cliffhop::terrain::generateCliff(CliffParams{});
  return t;
}

/// Query points near the wall: uniform over the wall, \p lo..hi metres out of the surface.
std::vector<Eigen::Vector3d> queryPoints(const Terrain& t, double lo, double hi, int n) {
  cliffhop::Xoshiro256StarStar g(7);
  const auto& f = t.heightField();
  std::vector<Eigen::Vector3d> p;
  const double w = (f.nx() - 1) * f.spacing();
  const double h = (f.nz() - 1) * f.spacing();
  for (int i = 0; i < n; ++i) {
    const double x = f.x0() + w * cliffhop::uniform01Fine(g());
    const double z = f.z0() + h * cliffhop::uniform01Fine(g());
    const double out = lo + (hi - lo) * cliffhop::uniform01Fine(g());
    p.emplace_back(x, f.height(x, z) + out, z);
  }
  return p;
}

// The whole default cliff: relief, features, 600k+ voxels into the octree, four region
// classes rated with the full skin (120 spines, 1000 resamples), grip sites and their index.
void BM_GenerateDefaultCliff(benchmark::State& state) {
  std::size_t sites = 0, voxels = 0, usable = 0, memory = 0;
  for (auto _ : state) {
    const Terrain t = cliffhop::terrain::generateCliff(CliffParams{});
    const auto s = t.stats();
    sites = s.grip_sites;
    usable = s.usable_grip_sites;
    voxels = s.occupied_voxels;
    memory = s.memory_bytes;
    benchmark::DoNotOptimize(sites);
  }
  state.counters["sites"] = static_cast<double>(sites);
  state.counters["usable"] = static_cast<double>(usable);
  state.counters["voxels"] = static_cast<double>(voxels);
  state.counters["terrain_MB"] = static_cast<double>(memory) / 1e6;
  state.counters["peak_rss_MB"] = peakRssMb();
}
BENCHMARK(BM_GenerateDefaultCliff)->Unit(benchmark::kMillisecond)->Iterations(1);

// Radius queries of 1 m around points on the wall surface.
void BM_SiteRadiusQuery(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  const auto pts = queryPoints(t, 0.0, 0.0, 4096);
  std::vector<std::uint32_t> out;
  std::size_t found = 0, i = 0;
  for (auto _ : state) {
    t.siteIndex().radius(pts[i++ & 4095], 1.0, out);
    found += out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["found_mean"] =
      static_cast<double>(found) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SiteRadiusQuery);

void BM_SiteNearest(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  const auto pts = queryPoints(t, 0.0, 0.5, 4096);
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(t.siteIndex().nearest(pts[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SiteNearest);

// A 0.15 m sphere (the robot) 0-0.5 m from the surface: height field, then FCL.
void BM_CollisionHeightField(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  const auto pts = queryPoints(t, 0.0, 0.5, 4096);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) hits += t.sphereCollides(pts[i++ & 4095], 0.15) ? 1 : 0;
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CollisionHeightField);

void BM_CollisionFcl(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  static const cliffhop::terrain::FclTerrain fcl(t.sharedOctree());
  const auto pts = queryPoints(t, 0.0, 0.5, 4096);
  std::size_t i = 0, hits = 0;
  for (auto _ : state) hits += fcl.sphereCollides(pts[i++ & 4095], 0.15) ? 1 : 0;
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CollisionFcl);

// Clearance (signed distance with gradient) of points 0-2 m out of the surface.
void BM_ClearanceHeightField(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  const auto f = t.clearance();
  const auto pts = queryPoints(t, 0.0, 2.0, 4096);
  std::size_t i = 0;
  Eigen::Vector3d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(pts[i++ & 4095], &g));
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClearanceHeightField);

void BM_ClearanceFcl(benchmark::State& state) {
  const Terrain& t = defaultCliff();
  static const cliffhop::terrain::FclTerrain fcl(t.sharedOctree());
  const auto f = fcl.clearance();
  const auto pts = queryPoints(t, 0.0, 2.0, 4096);
  std::size_t i = 0;
  Eigen::Vector3d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f(pts[i++ & 4095], &g));
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClearanceFcl)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
