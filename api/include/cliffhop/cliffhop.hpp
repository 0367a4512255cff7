#pragma once
/// \file cliffhop.hpp
/// The toolkit from a user's program: one include, one library (`cliffhop::cliffhop`).
///
///     cliffhop::Scenario scenario;                    // or Scenario::fromFile("run.yaml")
///     cliffhop::Terrain terrain = cliffhop::Terrain::generate(spec);
///     cliffhop::ClimbPlanner planner(scenario, terrain);
///     cliffhop::PlanResult result = planner.plan(request);
///     cliffhop::SimulationResult sim = cliffhop::simulate(scenario, terrain, result.plan);
///
/// The libraries beneath (cliffhop::planner, ::simulation, ::analysis, ...) stay available for
/// what this does not cover; docs/architecture.md maps them.

#include "cliffhop/api/climb_planner.hpp"
#include "cliffhop/api/simulate.hpp"
#include "cliffhop/api/terrain.hpp"
#include "cliffhop/core/error.hpp"
#include "cliffhop/core/version.hpp"
#include "cliffhop/planner/scenario_io.hpp"
