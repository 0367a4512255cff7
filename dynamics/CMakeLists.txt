# cliffhop::dynamics: one robot's flight. Bodies and their gravity, the robot's parameters, its
# 6-DOF model with the reaction-wheel attitude law, the integrators (Dopri5 with events and
# dense output, RK4) and the guidance that follows a thrust profile. Depends on core only.
cliffhop_add_module(NAME dynamics
  SOURCES src/body.cpp src/gravity.cpp src/robot_model.cpp src/landing_guidance.cpp
    src/thrust_follower.cpp
  PUBLIC_DEPS cliffhop::core Eigen3::Eigen)
