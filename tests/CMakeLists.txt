# GoogleTest suites (run by ctest), the SDK checks, and the benchmarks.
find_package(GTest 1.12 CONFIG REQUIRED)
find_package(benchmark CONFIG REQUIRED)
include(GoogleTest)

# Plugins built only for the tests (broken on purpose, or otherwise) go here, off the default
# plugin path, so `live` never finds them by itself.
set(LIVE_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins)

# What tests need to find: the program, the real plugins, the test plugins, the sources.
add_library(live_test_paths STATIC)
target_include_directories(live_test_paths INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
live_path_definitions(live_test_paths INTERFACE
  LIVE_BINARY "$<TARGET_FILE:live>"
  LIVE_PLUGIN_DIR "${LIVE_PLUGIN_OUTPUT_DIRECTORY}"
  LIVE_TEST_PLUGIN_DIR "${LIVE_TEST_PLUGIN_DIR}"
  LIVE_SOURCE_DIR "${PROJECT_SOURCE_DIR}"
  LIVE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
target_link_libraries(live_test_paths PUBLIC live_host)
add_library(live_test_support INTERFACE)
target_link_libraries(live_test_support INTERFACE live_test_paths GTest::gtest GTest::gtest_main)

# live_add_test(<name> <sources>...): a GoogleTest executable whose tests ctest lists one by one.
function(live_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE live_test_support)
  add_dependencies(${name} live live_plugin_pose)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(unit)
add_subdirectory(io)
add_subdirectory(capture)
add_subdirectory(ik)
add_subdirectory(plant)
add_subdirectory(dynamics)
add_subdirectory(livescript)
add_subdirectory(lua)
add_subdirectory(playback)
add_subdirectory(locomotion)
add_subdirectory(plugins)
add_subdirectory(decision)
add_subdirectory(cli)
add_subdirectory(sdk)
add_subdirectory(bench)
