# cliffhop::core: header-only vocabulary shared by every module (errors, parameter fields,
# intervals, version). Depends on Eigen only.
cliffhop_add_module(NAME core PUBLIC_DEPS Eigen3::Eigen)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/cliffhop/core/version.hpp @ONLY)
target_include_directories(cliffhop_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/cliffhop/core/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cliffhop/core)
