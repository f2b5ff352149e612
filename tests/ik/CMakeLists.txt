# Tests of the IK plugin: the solvers and the path on their own (through the solver library), the
# plugin in a session, and `live` itself with IK task files (tests/data/ik/).
live_add_test(live_ik_tests test_ik_solver.cpp test_ik_path.cpp test_ik_surface.cpp)
target_link_libraries(live_ik_tests PRIVATE live_ik_solver)

# Counts every allocation (it replaces the global operator new, exported so that the plugin loaded
# at run time allocates through it too).
live_add_test(live_ik_no_allocation_test test_ik_no_allocation.cpp)
set_target_properties(live_ik_no_allocation_test PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(live_ik_no_allocation_test PRIVATE live_ik_solver)
add_dependencies(live_ik_no_allocation_test live_plugin_ik)

live_add_test(live_ik_cli_tests test_ik_cli.cpp)
target_include_directories(live_ik_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_link_libraries(live_ik_cli_tests PRIVATE util live_ik_solver)
add_dependencies(live_ik_cli_tests live_plugin_ik)

live_add_test(live_ik_reach_tests test_ik_reach.cpp)
target_link_libraries(live_ik_reach_tests PRIVATE live_ik_solver live_io)

# The grasp order on the default scene, through both order libraries.
live_add_test(live_ik_grasp_tests test_ik_grasp.cpp)
add_dependencies(live_ik_grasp_tests live_plugin_ik live_plugin_playback live_plugin_livescript
                 live_plugin_lua)

# The look-at order, aiming the head over the chest and neck, through both order libraries.
live_add_test(live_ik_aim_tests test_ik_aim.cpp)
add_dependencies(live_ik_aim_tests live_plugin_ik live_plugin_livescript live_plugin_lua)

# The MCM in a session: the issue's arm goals, chains by their ends, the pole, a glTF character.
live_add_test(live_ik_session_tests test_ik_session.cpp)
target_link_libraries(live_ik_session_tests PRIVATE live_io)
add_dependencies(live_ik_session_tests live_plugin_ik)
