# cliffhop::planner: scenarios (YAML in; YAML, JSON and tables out), grip-site sources, the
# stance rules, the climb problem, the planners (fixed gait, stance search, OMPL's) and plan
# files. Depends on hop, formation and terrain (and below).
cliffhop_add_module(NAME planner
  SOURCES
    src/scenario.cpp
    src/scenario_io.cpp
    src/hop_cost_model.cpp
    src/plan.cpp src/plan_request.cpp
    src/flat_wall_sites.cpp
    src/lazy_site_source.cpp
    src/site_source.cpp
    src/stance_checker.cpp src/start_stance.cpp
    src/fixed_gait.cpp src/exact_hop.cpp
    src/stance_search.cpp
    src/climb_goal.cpp src/climb_problem.cpp
    src/ompl/stance_state_space.cpp
    src/ompl/hop_control.cpp
    src/ompl/climb_validity.cpp
    src/ompl/climb_objectives.cpp
    src/ompl/stance_goal.cpp
    src/ompl/stance_search_planner.cpp
    src/ompl/climb_setup.cpp
    src/terrain_sites.cpp
  # yaml-cpp is public: field_io.hpp, the visitors that read declared fields, is included by
  # the libraries above that declare options of their own.
  PUBLIC_DEPS cliffhop::hop cliffhop::formation cliffhop::terrain nlohmann_json::nlohmann_json cliffhop_ext::ompl yaml-cpp
  )
