# cliffhop::terrain: cliffs (Weierstrass-Mandelbrot relief in an OctoMap), grip sites rated by
# the microspine model, collision and distance (FCL). Depends on core only.
cliffhop_add_module(NAME terrain
  SOURCES
    src/wm_surface.cpp
    src/microspine_model.cpp
  PUBLIC_DEPS cliffhop::core Eigen3::Eigen)
