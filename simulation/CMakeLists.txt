# cliffhop::simulation: proof of a plan by simulation, the whole climb in the inline
# integrator (every robot, the tethers, the thrust profiles, grips, slips and recoveries).
# Depends on planner (plans, sites) and below.
cliffhop_add_module(NAME simulation
  SOURCES src/climb_simulation.cpp
  PUBLIC_DEPS cliffhop::planner)
