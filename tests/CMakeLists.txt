# Unit tests: one executable per module, one test file per header (tests/<module>/test_*.cpp).
find_package(GTest REQUIRED)
include(GoogleTest)

# cliffhop_add_tests(NAME <exe> SOURCES ... LIBS ...)
function(cliffhop_add_tests)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock
    cliffhop::build_flags)
  target_compile_definitions(${T_NAME} PRIVATE
    CLIFFHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CLIFFHOP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

file(GLOB CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
cliffhop_add_tests(NAME test_core SOURCES ${CORE_TESTS} LIBS cliffhop::core)

file(GLOB TERRAIN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/terrain/test_*.cpp)
if(TERRAIN_TESTS)
  cliffhop_add_tests(NAME test_terrain SOURCES ${TERRAIN_TESTS} LIBS cliffhop::terrain)
endif()

file(GLOB DYNAMICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dynamics/test_*.cpp)
cliffhop_add_tests(NAME test_dynamics SOURCES ${DYNAMICS_TESTS} LIBS cliffhop::dynamics)

file(GLOB PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planner/test_*.cpp)
cliffhop_add_tests(NAME test_planner SOURCES ${PLANNER_TESTS} LIBS cliffhop::planner)

# The command as a user runs it: exit codes, messages, JSON round trip.
if(CLIFFHOP_BUILD_APPS)
  add_test(NAME cli.tests
    COMMAND ${CMAKE_COMMAND} -E env CLIFFHOP=$<TARGET_FILE:cliffhop>
      bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_tests.sh ${PROJECT_SOURCE_DIR})
  # A guard against a hang, not a speed target: 30 s in Release, 161 s alone under ASan, and
  # past 300 s under ASan beside clang-tidy on this 2-core machine.
  set_tests_properties(cli.tests PROPERTIES TIMEOUT 900)
endif()

# Browser tests: the pages the command writes, opened in Debian's headless Chromium through
# playwright-core from the build's web/node_modules (tests/web; label "browser").
if(CLIFFHOP_BUILD_APPS)
  add_test(NAME browser.replay
    COMMAND ${CMAKE_COMMAND} -E env CLIFFHOP=$<TARGET_FILE:cliffhop>
      CLIFFHOP_NODE_MODULES=${CLIFFHOP_WEB_NODE_MODULES}
      ${CLIFFHOP_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/replay_test.mjs
      ${CMAKE_CURRENT_BINARY_DIR}/web/replay)
  set_tests_properties(browser.replay PROPERTIES LABELS browser TIMEOUT 300)
  # The report of `cliffhop reproduce --quick`: every figure's charts render.
  add_test(NAME browser.report
    COMMAND ${CMAKE_COMMAND} -E env CLIFFHOP=$<TARGET_FILE:cliffhop>
      CLIFFHOP_NODE_MODULES=${CLIFFHOP_WEB_NODE_MODULES}
      ${CLIFFHOP_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/report_test.mjs
      ${CMAKE_CURRENT_BINARY_DIR}/web/report)
  set_tests_properties(browser.report PROPERTIES LABELS browser TIMEOUT 300)
endif()

# The installed package: install into a scratch prefix, then configure, build and run a small
# consumer against it with find_package(cliffhop).
option(CLIFFHOP_TEST_INSTALL "Test the installed CMake package with a consumer build" ON)
if(CLIFFHOP_TEST_INSTALL)
  set(_prefix ${CMAKE_BINARY_DIR}/install-test/prefix)
  set(_build ${CMAKE_BINARY_DIR}/install-test/build)
  add_test(NAME package.install
    COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${_prefix})
  add_test(NAME package.consumer
    COMMAND bash -c "rm -rf '${_build}' && '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/cmake_export' -B '${_build}' -G '${CMAKE_GENERATOR}' -DCMAKE_PREFIX_PATH='${_prefix}' -DCMAKE_BUILD_TYPE=Release && '${CMAKE_COMMAND}' --build '${_build}' && '${_build}/consumer'")
  set_tests_properties(package.install PROPERTIES FIXTURES_SETUP installed TIMEOUT 300)
  set_tests_properties(package.consumer PROPERTIES FIXTURES_REQUIRED installed TIMEOUT 600)
endif()
