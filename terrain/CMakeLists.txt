# cliffhop::terrain: cliffs (Weierstrass-Mandelbrot relief in an OctoMap), grip sites rated by
# the microspine model, collision and distance (FCL). Depends on core only. OctoMap is PUBLIC
# (terrain.hpp forward-declares octomap::OcTree and hands it out); FCL stays in
# src/fcl_terrain.cpp and is linked PRIVATE.
cliffhop_add_module(NAME terrain
  SOURCES
    src/wm_surface.cpp
    src/microspine_model.cpp
    src/height_field.cpp
    src/grip_site.cpp
    src/site_index.cpp
    src/octree_file.cpp
    src/site_file.cpp
    src/point_cloud.cpp
    src/terrain.cpp
    src/scanned_terrain.cpp
    src/cliff.cpp
    src/fcl_terrain.cpp
  PUBLIC_DEPS cliffhop::core Eigen3::Eigen cliffhop_ext::octomap
  PRIVATE_DEPS fcl)
