// A user's first program, built against the installed package only: the README's example of
// the entry point, as written there. It plans a climb up a generated cliff (terrain, OMPL's
// stance search, Ipopt's hops) and proves it by simulation.
// clang-format off
#include <cliffhop/cliffhop.hpp>
#include <iostream>
int main() {
  using namespace cliffhop;
  Scenario scenario;                       // the built-in default; Scenario::fromFile(path) reads YAML
  TerrainSpec spec;
  spec.width_m = 10; spec.height_m = 30; spec.seed = 1;
  Terrain terrain = Terrain::generate(spec); // or Terrain::load("cliff.bt"), Terrain::flatWall(...)
  ClimbPlanner planner(scenario, terrain);
  PlanRequest request;
  request.goal_height_m = 5;
  PlanResult result = planner.plan(request);
  if (result.status != PlanStatus::solved) { std::cerr << result.reason << '\n'; return 3; }
  SimulationResult sim = simulate(scenario, terrain, result.plan);
  std::cout << result.plan.hops.size() << " hops, simulated: " << sim.succeeded << '\n';
  return sim.succeeded ? 0 : 1;
}
// clang-format on
