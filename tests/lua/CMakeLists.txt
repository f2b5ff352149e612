# Tests of the Lua decision unit: the binding through its library with a real Session as the
# host (sandbox, bounds, errors, value conversions, the order library), and the plugin through
# the host's DecisionUnit and the validator.
live_add_test(live_lua_tests test_lua_sandbox.cpp test_lua_errors.cpp
  test_lua_values.cpp)
target_link_libraries(live_lua_tests PRIVATE live_lua PkgConfig::LUA)
add_dependencies(live_lua_tests live_plugin_lua)

live_add_test(live_lua_host_tests test_lua_host.cpp)
target_include_directories(live_lua_host_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(live_lua_host_tests PRIVATE util)
add_dependencies(live_lua_host_tests live_plugin_lua live_plugin_playback live_plugin_ik)
