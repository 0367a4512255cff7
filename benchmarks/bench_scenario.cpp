// Reading scenarios: what a batch of runs (a sweep over parameter files) pays per file.
#include <benchmark/benchmark.h>

#include <string>

#include "cliffhop/planner/scenario_io.hpp"

namespace {

void BM_ParseDefaultScenarioJson(benchmark::State& state) {
  const std::string text = cliffhop::planner::toJson(cliffhop::planner::defaultScenario()).dump();
  for (auto _ : state) {
    auto s = cliffhop::planner::parseScenario(text, "bench");
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_ParseDefaultScenarioJson);

void BM_ScenarioToJson(benchmark::State& state) {
  const auto s = cliffhop::planner::defaultScenario();
  for (auto _ : state) {
    auto j = cliffhop::planner::toJson(s);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_ScenarioToJson);

}  // namespace

BENCHMARK_MAIN();
