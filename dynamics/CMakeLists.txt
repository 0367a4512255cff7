# cliffhop::dynamics: bodies, robot and tether parameters, the inline integrator, hop models
# and optimisers, tether statics. Depends on core only: what it needs of the terrain is a signed
# distance (core/signed_distance.hpp).
cliffhop_add_module(NAME dynamics
  SOURCES src/body.cpp src/tether_params.cpp src/formation_params.cpp src/gravity.cpp
    src/robot_model.cpp src/burn_coast.cpp src/ipopt_solver.cpp src/hop_collocation.cpp
    src/hop_optimizer.cpp src/hop_replay.cpp src/thrust_follower.cpp src/landing_guidance.cpp src/hop_shooting.cpp
    src/vertical_reach.cpp
    src/tether_network.cpp src/tether_statics.cpp src/tether_catch.cpp
    src/formation_tethers.cpp
  PUBLIC_DEPS cliffhop::core Eigen3::Eigen
  PRIVATE_DEPS cliffhop_ext::ipopt NLopt::nlopt)
