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
cliffhop_add_benchmark(NAME bench_montecarlo SOURCES bench_montecarlo.cpp LIBS cliffhop::planner)
cliffhop_add_benchmark(NAME bench_integrator SOURCES bench_integrator.cpp LIBS cliffhop::dynamics)
cliffhop_add_benchmark(NAME bench_terrain_physics SOURCES bench_terrain_physics.cpp LIBS cliffhop::terrain)
cliffhop_add_benchmark(NAME bench_terrain SOURCES bench_terrain.cpp LIBS cliffhop::terrain)
cliffhop_add_benchmark(NAME bench_hop SOURCES bench_hop.cpp LIBS cliffhop::dynamics)
cliffhop_add_benchmark(NAME bench_simulate SOURCES bench_simulate.cpp LIBS cliffhop::planner)
