#pragma once
/// \file simulate.hpp
/// Proof of a plan from a user's program: the whole climb flown in the inline integrator on
/// the terrain it was planned on (simulation/climb_simulation.hpp), as `cliffhop simulate`
/// does.

#include "cliffhop/api/terrain.hpp"
#include "cliffhop/planner/plan.hpp"
#include "cliffhop/planner/scenario.hpp"
#include "cliffhop/simulation/climb_simulation.hpp"

namespace cliffhop {

using simulation::SimulationOptions;
using simulation::SimulationResult;

/// Fly \p plan with \p scenario's robots on \p terrain: each anchor holds what its site holds
/// (a terrain's rated sites; the flat wall's grip of the plan's wall_spines, or the terrain's
/// when the plan carries none). \p scenario replaces the plan's own, so a plan can be flown by
/// other robots (stronger wheels, another thruster); it must have as many robots.
/// \p options.sites is set from \p terrain. InputError for bad options, a formation of another
/// size, or a terrain the plan was not made on (the flat wall for a terrain's plan, or sites the
/// terrain does not have).
[[nodiscard]] SimulationResult simulate(const planner::Scenario& scenario, const Terrain& terrain,
                                        const planner::Plan& plan, SimulationOptions options = {});

}  // namespace cliffhop
