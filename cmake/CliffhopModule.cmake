# cliffhop_add_module(NAME <name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per folder: <name>/include/cliffhop/<name>/*.hpp and <name>/src/*.cpp,
# exported as cliffhop::<name>. Dependencies point one way: core <- {terrain, dynamics},
# dynamics <- {hop, formation}, {terrain, hop, formation} <- planner <- {simulation, analysis}
# <- cliffhop <- apps; the linker enforces it because a module only links what it names.
function(cliffhop_add_module)
  cmake_parse_arguments(M "" "NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target cliffhop_${M_NAME})
  if(M_SOURCES)
    add_library(${target} ${M_SOURCES})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(cliffhop::${M_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${M_NAME} OUTPUT_NAME cliffhop_${M_NAME}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} ${scope} cxx_std_20)
  if(M_PUBLIC_DEPS)
    target_link_libraries(${target} ${scope} ${M_PUBLIC_DEPS})
  endif()
  if(M_SOURCES)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:cliffhop::build_flags> ${M_PRIVATE_DEPS})
  endif()
  install(TARGETS ${target} EXPORT cliffhopTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
