// Terrain physics: W-M height evaluations per second and microspine grip ratings per second.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "cliffhop/terrain/microspine_model.hpp"
#include "cliffhop/terrain/wm_surface.hpp"

namespace {

using cliffhop::terrain::WmParams;
using cliffhop::terrain::WmSurface;

// One height z(x, y) at a time: 220 terms for the default rock (D_s 2.5, L 10 mm, L_s 2 um).
void BM_WmHeight(benchmark::State& state) {
  const WmSurface s{WmParams{}};
  double x = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.height(x, 0.37 * x));
    x += 1.3e-6;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WmHeight);

// Height and analytic gradient in one pass.
void BM_WmHeightAndGradient(benchmark::State& state) {
  const WmSurface s{WmParams{}};
  double x = 0.0;
  Eigen::Vector2d g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.heightAndGradient(x, 0.37 * x, g));
    benchmark::DoNotOptimize(g);
    x += 1.3e-6;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WmHeightAndGradient);

// Profile samples (z, dz/ds, d2z/ds2) along a drag line through the angle-addition tables.
void BM_WmProfileSamples(benchmark::State& state) {
  const WmSurface s{WmParams{}};
  const cliffhop::terrain::WmProfileBasis basis(s, -1.5707963267948966, 0.5e-6);
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> z(n), dz(n), d2z(n);
  for (auto _ : state) {
    s.sampleProfile(basis, {1e-3, 2e-3}, 0, n, z.data(), dz.data(), d2z.data());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_WmProfileSamples)->Arg(6144);

// A whole grip rating: state.range(0) spines dragged up to 3 mm, 1000 resampled grips.
void BM_RateGrip(benchmark::State& state) {
  const WmSurface s{WmParams{}};
  const cliffhop::terrain::MicrospineParams mp;
  cliffhop::terrain::RatingOptions o;
  o.simulated_spines = static_cast<int>(state.range(0));
  std::uint64_t seed = 1;
  for (auto _ : state) {
    o.seed = seed++;
    benchmark::DoNotOptimize(cliffhop::terrain::rateGrip(s, mp, {0.0, 0.0}, o));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RateGrip)->Arg(120)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
