// Uses every exported module through the installed headers and libraries.
#include <cmath>
#include <cstdio>

#include <cliffhop/core/version.hpp>
#include <cliffhop/dynamics/body.hpp>
#include <cliffhop/planner/scenario_io.hpp>
#include <cliffhop/terrain/microspine_params.hpp>

int main() {
  const auto s = cliffhop::planner::parseScenario("body: moon\nformation: {robots: 6}\n", "inline");
  const auto mars = cliffhop::dynamics::findBody("mars");
  const cliffhop::terrain::MicrospineParams spines;
  const bool ok = s.body.name == "moon" && s.formation.positions.size() == 6 && mars &&
                  std::abs(mars->surface_gravity - 3.71) < 1e-12 && spines.capacity_mean == 1.5;
  std::printf("consumer of cliffhop %s: %s\n", cliffhop::kVersion, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
