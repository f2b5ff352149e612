# The decision unit on the host side (orders, the scene extension, the built-in clips, the root
# that stays put), both script languages compared order by order, and `live run --order`.
live_add_test(live_decision_host_test test_orders_host.cpp)
add_dependencies(live_decision_host_test live_plugin_playback live_test_plugins)

live_add_test(live_decision_languages_test test_decision_languages.cpp)
add_dependencies(live_decision_languages_test live_plugin_playback live_plugin_ik
                 live_plugin_livescript live_plugin_lua)

live_add_test(live_decision_cli_test test_orders_cli.cpp)
target_include_directories(live_decision_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(live_decision_cli_test live_plugin_playback live_plugin_ik
                 live_plugin_livescript live_plugin_lua live_test_plugins)
