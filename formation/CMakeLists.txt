# cliffhop::formation: the tethered team. Tether and formation parameters, the network of
# springs between robots (and the hub), its equilibrium with anchored robots (eq. 9), the cascade
# of grips that let go, and the dynamic catch of a robot that falls.
cliffhop_add_module(NAME formation
  SOURCES src/tether_params.cpp src/formation_params.cpp src/tether_network.cpp
    src/tether_statics.cpp src/tether_catch.cpp src/formation_tethers.cpp
  PUBLIC_DEPS cliffhop::dynamics)
