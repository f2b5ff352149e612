# The locomotion MCM. Its database and walker are a small static library of their own, so that
# the tests and the benchmark drive them directly; it samples clips with playback's player.
add_library(live_locomotion_core STATIC locomotion_database.cpp locomotion_walker.cpp)
target_include_directories(live_locomotion_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_locomotion_core PUBLIC LiveSDK::sdk glm::glm live_playback_player)
target_compile_features(live_locomotion_core PUBLIC cxx_std_20)
set_target_properties(live_locomotion_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_locomotion
  SOURCES locomotion_mcm.cpp
  OUTPUT_NAME locomotion
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_locomotion PRIVATE live_locomotion_core)
install(TARGETS live_plugin_locomotion LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
