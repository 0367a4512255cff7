#include "cliffhop/api/simulate.hpp"

#include <string>

#include "cliffhop/core/error.hpp"

namespace cliffhop {

SimulationResult simulate(const planner::Scenario& scenario, const Terrain& terrain,
                          const planner::Plan& plan, SimulationOptions options) {
  if (scenario.formation.robots != plan.scenario.formation.robots) {
    throw InputError("has " + std::to_string(scenario.formation.robots) +
                         " robots; the plan was made for " +
                         std::to_string(plan.scenario.formation.robots),
                     "scenario.formation.robots");
  }
  planner::Plan flown = plan;
  flown.scenario = scenario;
  flown.scenario.resolve();
  // The plan's goal and extent decide the flat wall; a terrain's sites are its own.
  const auto sites = terrain.sites(flown.scenario, plan.goal_height, 0.01);
  if (terrain.isFlatWall()) {
    if (!flown.wall_spines) flown.wall_spines = terrain.wallSpines();
    options.sites = nullptr;
  } else {
    options.sites = sites.get();
  }
  return simulation::simulateClimb(flown, options);
}

}  // namespace cliffhop
