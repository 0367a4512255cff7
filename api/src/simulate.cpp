#include "cliffhop/api/simulate.hpp"

#include <memory>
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
  // The plan's sites must be this terrain's: a simulation on another would hold each anchor by
  // a grip the plan never chose.
  if (plan.wall_spines && !terrain.isFlatWall()) {
    throw InputError("was made on the flat wall; simulate it on Terrain::flatWall()", "plan");
  }
  if (!plan.terrain_file.empty() && terrain.isFlatWall()) {
    throw InputError("was made on the terrain '" + plan.terrain_file +
                         "'; simulate it on that terrain, not the flat wall",
                     "plan");
  }
  planner::Plan flown = plan;
  flown.scenario = scenario;
  flown.scenario.resolve();
  // On the flat wall every anchor holds the wall's grip, so the simulation needs no sites; a
  // terrain's anchors hold what their own sites hold.
  std::unique_ptr<planner::SiteSource> sites;
  if (terrain.isFlatWall()) {
    if (!flown.wall_spines) flown.wall_spines = terrain.wallSpines();
    options.sites = nullptr;
  } else {
    sites = terrain.sites(flown.scenario, plan.goal_height);
    auto check = [&](long site, const std::string& where) {
      if (site >= static_cast<long>(sites->size())) {
        throw InputError("names site " + std::to_string(site) + " of a terrain of " +
                             std::to_string(sites->size()) +
                             " sites: not the terrain it was made on",
                         where);
      }
    };
    for (std::size_t r = 0; r < plan.start_sites.size(); ++r) {
      check(plan.start_sites[r], "plan.start_sites[" + std::to_string(r) + "]");
    }
    for (std::size_t k = 0; k < plan.hops.size(); ++k) {
      check(plan.hops[k].to_site, "plan.hops[" + std::to_string(k) + "].to_site");
    }
    options.sites = sites.get();
  }
  return simulation::simulateClimb(flown, options);
}

}  // namespace cliffhop
