# Tests of the capture plugin: report parsing, replay files and motion on their own (through the
# core library), the plugin in a session with the replay files of data/ (written by hand from the
# documented report layouts: there is no device here), recording, and `live devices`.
set(LIVE_CAPTURE_TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/capture/plugins)

# A plugin offering only live.device-factory/1, with devices that exist only in it. In a folder of
# its own, so that no other suite's listing of the test plugins meets it.
live_add_plugin(live_test_plugin_fake_devices
  SOURCES fake_devices.c
  OUTPUT_NAME fake_devices
  OUTPUT_DIRECTORY ${LIVE_CAPTURE_TEST_PLUGIN_DIR})
target_compile_options(live_test_plugin_fake_devices PRIVATE -Wpedantic -Wstrict-prototypes)

set(_capture_paths
  LIVE_CAPTURE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data"
  LIVE_CAPTURE_TEST_PLUGIN_DIR "${LIVE_CAPTURE_TEST_PLUGIN_DIR}")

live_add_test(live_capture_core_tests
  test_capture_spacemouse.cpp
  test_capture_replay.cpp
  test_capture_motion.cpp)
target_link_libraries(live_capture_core_tests PRIVATE live_capture_core)
live_path_definitions(live_capture_core_tests PRIVATE ${_capture_paths})

live_add_test(live_capture_mcm_tests
  test_capture_mcm.cpp
  test_capture_recording.cpp)
target_link_libraries(live_capture_mcm_tests PRIVATE live_capture_core live_io)
live_path_definitions(live_capture_mcm_tests PRIVATE ${_capture_paths})
add_dependencies(live_capture_mcm_tests live_plugin_capture live_plugin_playback
                 live_test_plugin_fake_devices)

# Counts every allocation (it replaces the global operator new, exported so that the plugin loaded
# at run time allocates through it too).
live_add_test(live_capture_no_allocation_test test_capture_no_allocation.cpp)
set_target_properties(live_capture_no_allocation_test PROPERTIES ENABLE_EXPORTS ON)
live_path_definitions(live_capture_no_allocation_test PRIVATE ${_capture_paths})
add_dependencies(live_capture_no_allocation_test live_plugin_capture)

live_add_test(live_capture_cli_tests test_capture_cli.cpp)
target_include_directories(live_capture_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(live_capture_cli_tests PRIVATE util live_io)
live_path_definitions(live_capture_cli_tests PRIVATE ${_capture_paths})
add_dependencies(live_capture_cli_tests live_plugin_capture live_test_plugin_fake_devices)
