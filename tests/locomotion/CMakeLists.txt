# Tests of the locomotion MCM, through the host's session (the plugin loaded as `live` loads it).
add_library(live_locomotion_test_support STATIC locomotion_test.cpp)
target_link_libraries(live_locomotion_test_support PUBLIC live_test_paths live_io GTest::gtest)

live_add_test(live_locomotion_walk_test test_locomotion_walk.cpp)
target_link_libraries(live_locomotion_walk_test PRIVATE live_locomotion_test_support)
add_dependencies(live_locomotion_walk_test live_plugin_locomotion live_plugin_playback)
