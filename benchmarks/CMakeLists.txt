# Benchmarks (Google Benchmark): speed and memory targets live here, never in unit tests.
# benchmarks/run builds them and prints one table.
find_package(benchmark REQUIRED)

# cliffhop_add_benchmark(NAME <exe> SOURCES ... LIBS ...)
function(cliffhop_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark cliffhop::build_flags)
endfunction()

cliffhop_add_benchmark(NAME bench_scenario SOURCES bench_scenario.cpp LIBS cliffhop::planner)
cliffhop_add_benchmark(NAME bench_montecarlo SOURCES bench_montecarlo.cpp LIBS cliffhop::analysis)
cliffhop_add_benchmark(NAME bench_integrator
  SOURCES bench_integrator.cpp bench_integrator_cliffhop.cpp bench_integrator_odeint.cpp
  LIBS cliffhop::dynamics)
cliffhop_add_benchmark(NAME bench_terrain_physics SOURCES bench_terrain_physics.cpp LIBS cliffhop::terrain)
cliffhop_add_benchmark(NAME bench_terrain SOURCES bench_terrain.cpp LIBS cliffhop::terrain)
cliffhop_add_benchmark(NAME bench_hop SOURCES bench_hop.cpp LIBS cliffhop::hop)
cliffhop_add_benchmark(NAME bench_simulate SOURCES bench_simulate.cpp LIBS cliffhop::simulation)
cliffhop_add_benchmark(NAME bench_planners SOURCES bench_planners.cpp LIBS cliffhop::planner)

# The planners' ompl::tools::Benchmark logs load in Planner Arena (ompl_benchmark_statistics,
# Debian's ompl-demos, which scripts/install-deps installs).
find_program(OMPL_BENCHMARK_STATISTICS ompl_benchmark_statistics)
if(OMPL_BENCHMARK_STATISTICS)
  add_test(NAME planner_arena
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_planner_arena.sh $<TARGET_FILE:bench_planners>
            ${CMAKE_CURRENT_BINARY_DIR}/planner-arena-test)
  set_tests_properties(planner_arena PROPERTIES TIMEOUT 300)
endif()

# The main job's 60 s target (plan, optimise and validate 254 m on the default cliff): one run
# of 30-60 s, not a Google Benchmark (benchmarks/run runs it once).
add_executable(climb_cliff climb_cliff.cpp)
target_link_libraries(climb_cliff PRIVATE cliffhop::cliffhop nlohmann_json::nlohmann_json
  cliffhop::build_flags)

# Cliffs at the scale of real ones (100 m x 1000 m): load time and memory, and a climb's plan
# time against the default cliff's; one run of about a minute (benchmarks/run runs it once).
add_executable(big_cliff big_cliff.cpp)
target_link_libraries(big_cliff PRIVATE cliffhop::cliffhop nlohmann_json::nlohmann_json
  cliffhop::build_flags)

# How general the planner is: a grid of climbs (bodies, formations, cliffs, scans, an
# overhang) planned by the entry point and simulated, one table (benchmarks/suite runs it;
# docs/planner.md, "How general the planner is"). The walls from point clouds are imported by
# cliffhop::terrain, which the entry point does not cover.
add_executable(suite suite.cpp)
target_link_libraries(suite PRIVATE cliffhop::cliffhop cliffhop::terrain
  nlohmann_json::nlohmann_json cliffhop::build_flags)
target_compile_definitions(suite PRIVATE CLIFFHOP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# suite --quick on its eight small cases (benchmarks/test_suite.sh): the table's columns and
# rows against its JSON, every case ended in one of the outcomes, the arguments it refuses;
# never the outcomes themselves. The timeout is a guard, not a target.
add_test(NAME benchmarks_suite
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_suite.sh $<TARGET_FILE:suite>
          ${CMAKE_CURRENT_BINARY_DIR}/suite-test)
set_tests_properties(benchmarks_suite PROPERTIES TIMEOUT 600)

# benchmarks/run's table on a few tiny real runs (benchmarks/test_table.sh): its sections, rows
# and ratio columns, never its values. Uses the planner_arena test's logs when that has run.
add_test(NAME benchmarks_table
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_table.sh ${CMAKE_CURRENT_BINARY_DIR}
          ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/table-test)
set_tests_properties(benchmarks_table PROPERTIES TIMEOUT 120)
if(OMPL_BENCHMARK_STATISTICS)
  set_tests_properties(benchmarks_table PROPERTIES DEPENDS planner_arena)
endif()
