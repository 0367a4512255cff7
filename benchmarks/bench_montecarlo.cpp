// The Monte Carlo probability of formation failure (Figs. 12–13): trials per second on one core
// (target >= 30 M/s for trials of 30 engaged spines; a numpy version does 6 M/s) and the whole
// sweep of the figures on 2 threads (target under a minute).
#include <benchmark/benchmark.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "cliffhop/analysis/montecarlo.hpp"
#include "cliffhop/analysis/tether_load_model.hpp"
#include "cliffhop/core/random.hpp"

namespace {

using namespace cliffhop;
using namespace cliffhop::planner;
using namespace cliffhop::analysis;

const SharedLoadModel& marsShared() {
  static const SharedLoadModel m(3.0, 3.71);
  return m;
}

// One row of trials with 30 engaged spines in all, on one thread. Arg: robots (N, k = 1,
// S = 30 / (N - 1)): 2 -> 1 anchor of 30 spines, 3 -> 2 of 15, 4 -> 3 of 10, 6 -> 5 of 6.
void BM_Trials30Spines(benchmark::State& state) {
  const int robots = static_cast<int>(state.range(0));
  MonteCarloOptions o;
  o.robots = {robots};
  o.failing = {1};
  o.spines = {30 / (robots - 1)};
  o.trials = 2'000'000;
  o.threads = 1;
  std::int64_t trials = 0;
  for (auto _ : state) {
    auto r = runMonteCarlo(o, marsShared());
    benchmark::DoNotOptimize(r);
    trials += o.trials;
  }
  state.counters["trials/s/core"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  state.counters["spines/s/core"] =
      benchmark::Counter(static_cast<double>(trials) * 30.0, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Trials30Spines)->Arg(2)->Arg(3)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

// The per-anchor path with a cascade (what the tethered model will use), equal loads N m g /
// (N - k) on each anchor: 3 robots, 1 failing, 15 spines each (30 in all), one thread.
void BM_Trials30SpinesPerAnchor(benchmark::State& state) {
  const FunctionLoadModel model("equal-split", false, [](int robots, formation::RobotMask failing) {
    const int anchors = robots - std::popcount(failing);
    return std::vector<double>(static_cast<std::size_t>(anchors), robots * 3.0 * 3.71 / anchors);
  });
  MonteCarloOptions o;
  o.robots = {3};
  o.failing = {1};
  o.spines = {15};
  o.trials = 2'000'000;
  o.threads = 1;
  std::int64_t trials = 0;
  for (auto _ : state) {
    auto r = runMonteCarlo(o, model);
    benchmark::DoNotOptimize(r);
    trials += o.trials;
  }
  state.counters["trials/s/core"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Trials30SpinesPerAnchor)->Unit(benchmark::kMillisecond);

// Truncated normal capacities (the slow path: a log and a sqrt a draw), 30 spines, one thread.
void BM_Trials30SpinesNormal(benchmark::State& state) {
  MonteCarloOptions o;
  o.robots = {2};
  o.failing = {1};
  o.spines = {30};
  o.trials = 200'000;
  o.threads = 1;
  o.capacity = CapacityDistribution::normal(1.5, 0.25, 1.0, 2.0);
  std::int64_t trials = 0;
  for (auto _ : state) {
    auto r = runMonteCarlo(o, marsShared());
    benchmark::DoNotOptimize(r);
    trials += o.trials;
  }
  state.counters["trials/s/core"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Trials30SpinesNormal)->Unit(benchmark::kMillisecond);

// The full sweep of Figs. 12–13: N = 2..6, k = 1 and 2 (k < N), S = 1..40, 100,000 trials a
// row (360 rows, 36 M trials, 1.85 G spine draws). Arg: threads.
void BM_Figs12And13Sweep(benchmark::State& state) {
  MonteCarloOptions o;
  o.robots = {2, 3, 4, 5, 6};
  o.failing = {1, 2};
  o.spines = {};  // 1..40
  o.trials = 100'000;
  o.threads = static_cast<int>(state.range(0));
  std::int64_t trials = 0;
  for (auto _ : state) {
    auto r = runMonteCarlo(o, marsShared());
    benchmark::DoNotOptimize(r);
    for (const auto& row : r.rows) trials += row.trials;
  }
  state.counters["trials/s"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_Figs12And13Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The tether models on the paper's Mars scenario, one row of trials of 30 engaged spines in all,
// one thread (target >= 1 M trials/s/core). Arg: robots N (k = 1, S = 30 / (N - 1)). The loads
// (one statics solve or one catch per failing set, done before the trials) are included.
void tetherModelTrials(benchmark::State& state, const char* name) {
  const int robots = static_cast<int>(state.range(0));
  const auto model = makeLoadModel(name, defaultScenario());
  MonteCarloOptions o;
  o.robots = {robots};
  o.failing = {1};
  o.spines = {30 / (robots - 1)};
  o.trials = 4'000'000;
  o.threads = 1;
  std::int64_t trials = 0;
  for (auto _ : state) {
    auto r = runMonteCarlo(o, *model);
    benchmark::DoNotOptimize(r);
    trials += o.trials;
  }
  state.counters["trials/s/core"] =
      benchmark::Counter(static_cast<double>(trials), benchmark::Counter::kIsRate);
}
void BM_TetheredTrials30Spines(benchmark::State& state) { tetherModelTrials(state, "tethered"); }
void BM_DynamicTrials30Spines(benchmark::State& state) { tetherModelTrials(state, "dynamic"); }
BENCHMARK(BM_TetheredTrials30Spines)->Arg(2)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DynamicTrials30Spines)->Arg(2)->Arg(4)->Arg(6)->Unit(benchmark::kMillisecond);

// The generators alone: 64-bit draws per second.
void BM_Xoshiro256StarStar(benchmark::State& state) {
  Xoshiro256StarStar g(42);
  for (auto _ : state) {
    std::uint64_t x = 0;
    for (int i = 0; i < 1024; ++i) x ^= g();
    benchmark::DoNotOptimize(x);
  }
  state.counters["draws/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1024.0,
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Xoshiro256StarStar);

void BM_Xoshiro256StarStarLanesUniform12(benchmark::State& state) {
  Xoshiro256StarStarLanes<16> g(42);
  alignas(64) double acc[16] = {};
  for (auto _ : state) {
    g.addUniform12(acc, 64);
    benchmark::DoNotOptimize(acc);
  }
  state.counters["draws/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1024.0,
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Xoshiro256StarStarLanesUniform12);

}  // namespace

BENCHMARK_MAIN();
