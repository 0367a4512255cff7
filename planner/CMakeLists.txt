# cliffhop::planner: scenarios (YAML in, YAML/JSON out), climb planning and budgets.
# Depends on dynamics (and below).
cliffhop_add_module(NAME planner
  SOURCES
    src/scenario.cpp
    src/scenario_io.cpp
    src/montecarlo.cpp
    src/tether_load_model.cpp
    src/budget.cpp src/gait_optimizer.cpp
    src/hop_cost_model.cpp
    src/plan.cpp
    src/site_source.cpp
    src/stance_checker.cpp
    src/fixed_gait.cpp src/exact_hop.cpp
    src/climb_simulation.cpp
    src/stance_search.cpp
    src/climb_problem.cpp
    src/ompl/stance_state_space.cpp
    src/ompl/hop_control.cpp
    src/ompl/climb_validity.cpp
    src/ompl/climb_objectives.cpp
    src/ompl/stance_goal.cpp
    src/ompl/stance_search_planner.cpp
    src/ompl/climb_setup.cpp
    src/terrain_sites.cpp
    src/trade_study.cpp
  PUBLIC_DEPS cliffhop::dynamics nlohmann_json::nlohmann_json cliffhop_ext::ompl
  PRIVATE_DEPS yaml-cpp Threads::Threads NLopt::nlopt)
