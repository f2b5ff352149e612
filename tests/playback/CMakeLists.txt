# Tests of the playback MCM: its runtime driven directly, and the plugin run through `live`.
live_add_test(live_playback_player_test test_playback_player.cpp)
target_link_libraries(live_playback_player_test PRIVATE live_playback_player live_io)

# The root modes: their jobs (linked from the player's library) and the plugin in a session.
live_add_test(live_playback_root_test test_playback_root.cpp)
target_link_libraries(live_playback_root_test PRIVATE live_playback_player)
add_dependencies(live_playback_root_test live_plugin_playback)

live_add_test(live_playback_cli_test test_playback_cli.cpp)
target_include_directories(live_playback_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(live_playback_cli_test live_plugin_playback)
target_link_libraries(live_playback_cli_test PRIVATE util)  # cli_terminal.hpp uses forkpty()

# Replaces the global operator new to count allocations and exports it, so that the plugin it
# loads allocates through it too (as tests/unit/test_no_allocation.cpp).
live_add_test(live_playback_no_allocation_test test_playback_no_allocation.cpp)
target_link_libraries(live_playback_no_allocation_test PRIVATE live_io)
set_target_properties(live_playback_no_allocation_test PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(live_playback_no_allocation_test live_plugin_playback)
