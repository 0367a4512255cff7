# cliffhop::cliffhop: the toolkit's entry point for a user's program, `#include
# <cliffhop/cliffhop.hpp>`: Scenario, Terrain, ClimbPlanner, simulate. The command, the report
# and the benchmarks are built on it too. Depends on every library below.
cliffhop_add_module(NAME cliffhop
  SOURCES src/terrain.cpp src/climb_planner.cpp src/simulate.cpp
  PUBLIC_DEPS cliffhop::simulation cliffhop::analysis)
set_target_properties(cliffhop_cliffhop PROPERTIES OUTPUT_NAME cliffhop)
