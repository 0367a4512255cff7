# Third-party libraries, all from Debian 12 packages (see scripts/install-deps).
# This file is included by the build and installed with the package: cliffhopConfig.cmake
# includes it too, so consumers get the same imported targets. Every imported target is
# included as SYSTEM so that its headers do not warn.
if(CLIFFHOP_FIND_FROM_CONFIG)
  include(CMakeFindDependencyMacro)
  macro(_cliffhop_find)
    find_dependency(${ARGV})
  endmacro()
else()
  macro(_cliffhop_find)
    find_package(${ARGV} REQUIRED)
  endmacro()
endif()

_cliffhop_find(Eigen3 3.3 NO_MODULE)
_cliffhop_find(yaml-cpp)
_cliffhop_find(nlohmann_json 3.10)
_cliffhop_find(octomap)
_cliffhop_find(fcl)
_cliffhop_find(NLopt)
_cliffhop_find(ompl)
_cliffhop_find(Threads)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)

# OctoMap exports plain library names and an include variable: wrap them in one target.
if(NOT TARGET cliffhop_ext::octomap)
  add_library(cliffhop_ext::octomap INTERFACE IMPORTED GLOBAL)
  set_target_properties(cliffhop_ext::octomap PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_INCLUDE_DIRECTORIES "${OCTOMAP_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OCTOMAP_LIBRARIES}")
endif()

# OMPL gives variables only (its .pc injects -std=c++14: do not use it).
if(NOT TARGET cliffhop_ext::ompl)
  add_library(cliffhop_ext::ompl INTERFACE IMPORTED GLOBAL)
  set_target_properties(cliffhop_ext::ompl PROPERTIES
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()

# Ipopt through pkg-config (it supplies -DHAVE_CSTDDEF, which Ipopt 3.11's headers need).
if(NOT TARGET cliffhop_ext::ipopt)
  add_library(cliffhop_ext::ipopt INTERFACE IMPORTED GLOBAL)
  set_target_properties(cliffhop_ext::ipopt PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::IPOPT)
  get_target_property(_cliffhop_ipopt_inc PkgConfig::IPOPT INTERFACE_INCLUDE_DIRECTORIES)
  if(_cliffhop_ipopt_inc)
    set_target_properties(cliffhop_ext::ipopt PROPERTIES
      INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${_cliffhop_ipopt_inc}")
  endif()
endif()
