# The exported package: find_package(cliffhop) gives cliffhop::cliffhop (the entry point) and
# cliffhop::core, ::terrain, ::dynamics, ::hop, ::formation, ::planner, ::simulation and ::analysis.
include(CMakePackageConfigHelpers)
set(CLIFFHOP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cliffhop)
install(EXPORT cliffhopTargets NAMESPACE cliffhop:: DESTINATION ${CLIFFHOP_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/cliffhopConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cliffhopConfig.cmake INSTALL_DESTINATION ${CLIFFHOP_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cliffhopConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/cliffhopConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/cliffhopConfigVersion.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/CliffhopDependencies.cmake
  DESTINATION ${CLIFFHOP_CMAKE_DIR})
