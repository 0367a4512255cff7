# cliffhop::hop: one hop's least-propellant thrust profile. The request (ends, limits, the rock
# as a signed distance), the collocation NLP solved by Ipopt, the shooting fallback solved by
# NLopt, the analytic burn-coast hop, the vertical reach and the 6-DOF replay of a solution.
# Ipopt and NLopt are private: no header of this library includes theirs.
cliffhop_add_module(NAME hop
  SOURCES src/hop_solution.cpp src/burn_coast.cpp src/ipopt_solver.cpp src/hop_collocation.cpp src/hop_optimizer.cpp
    src/hop_shooting.cpp src/hop_replay.cpp src/vertical_reach.cpp
  PUBLIC_DEPS cliffhop::dynamics
  PRIVATE_DEPS cliffhop_ext::ipopt NLopt::nlopt)
