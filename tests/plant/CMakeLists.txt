# Tests of foot planting (the plant MCM of the ik plugin): the leg planter on constructed motions
# (through the live_plant library), `live` running the keyed walk under a plant task
# (tests/data/plant/), and no allocation per frame in a session.
live_add_test(live_plant_tests test_plant_leg.cpp)
target_link_libraries(live_plant_tests PRIVATE live_plant)

live_add_test(live_plant_cli_tests test_plant_cli.cpp)
target_include_directories(live_plant_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
add_dependencies(live_plant_cli_tests live_plugin_ik live_plugin_playback)

# Counts every allocation (it replaces the global operator new, exported so that the plugins
# loaded at run time allocate through it too).
live_add_test(live_plant_no_allocation_test test_plant_no_allocation.cpp)
set_target_properties(live_plant_no_allocation_test PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(live_plant_no_allocation_test live_plugin_ik live_plugin_playback)
