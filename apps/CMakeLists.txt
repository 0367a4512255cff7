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
  cliffhop/cmd_terrain.cpp
  cliffhop/cmd_tradestudy.cpp
  cliffhop/cmd_reproduce.cpp
  cliffhop/reproduce.cpp
  cliffhop/replay.cpp
  cliffhop/web_page.cpp)
target_link_libraries(cliffhop PRIVATE cliffhop::cliffhop CLI11::CLI11 cliffhop::build_flags)
# The web pages the command writes (simulate --html): bundles of cliffhop/web, built with npm
# and esbuild and embedded into the binary (cmake/CliffhopWeb.cmake).
include(CliffhopWeb)
cliffhop_web_assets(TARGET cliffhop SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cliffhop/web
  BUNDLES replay report
  FILES replay.html report.html)
target_include_directories(cliffhop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cliffhop)
install(TARGETS cliffhop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
