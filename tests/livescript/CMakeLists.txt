# Tests of the livescript decision unit: the parser and the interpreter through their library
# (no host), and the plugin through the host's DecisionUnit on the default scene.
live_add_test(live_livescript_tests test_livescript_parse.cpp test_livescript_run.cpp)
target_link_libraries(live_livescript_tests PRIVATE live_livescript)

# Through the host: DecisionUnit on the default scene, with the real playback and ik MCMs.
live_add_test(live_livescript_host_tests test_livescript_host.cpp)
add_dependencies(live_livescript_host_tests live_plugin_livescript live_plugin_playback
                 live_plugin_ik)

# `live` itself: the validator, and `live run` with the scripts of data/.
live_add_test(live_livescript_cli_tests test_livescript_cli.cpp)
target_include_directories(live_livescript_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(live_livescript_cli_tests PRIVATE util)
add_dependencies(live_livescript_cli_tests live_plugin_livescript live_plugin_playback
                 live_plugin_ik)
