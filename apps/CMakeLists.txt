# The `cliffhop` command: one subcommand per job, each in its own file.
find_package(CLI11 REQUIRED)
add_executable(cliffhop
  cliffhop/main.cpp
  cliffhop/cli.cpp
  cliffhop/cmd_params.cpp
  cliffhop/cmd_montecarlo.cpp
  cliffhop/cmd_hop.cpp
  cliffhop/cmd_reach.cpp
  cliffhop/cmd_budget.cpp
  cliffhop/cmd_plan.cpp
  cliffhop/cmd_simulate.cpp
  cliffhop/cmd_terrain.cpp)
target_link_libraries(cliffhop PRIVATE cliffhop::planner CLI11::CLI11 cliffhop::build_flags)
install(TARGETS cliffhop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
