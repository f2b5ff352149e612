# Tests of the dynamics MCM: its physics core on its own (live_dynamics_core), the plugin in a
# session, and `live` with dynamics task files (tests/dynamics/data/).
live_add_test(live_dynamics_simulation_tests test_dynamics_simulation.cpp)
target_link_libraries(live_dynamics_simulation_tests PRIVATE live_dynamics_core)

live_add_test(live_dynamics_plugin_tests test_dynamics_plugin.cpp)
target_include_directories(live_dynamics_plugin_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(live_dynamics_plugin_tests PRIVATE util)
add_dependencies(live_dynamics_plugin_tests live_plugin_dynamics live_plugin_playback)
