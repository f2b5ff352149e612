# The playback MCM. Its runtime (sampling, cycles, closest entry, root motion and its modes) is a
# small static library of its own, so that the tests and the benchmark drive it directly; the
# plugin links it like any other library and, like every plugin, sees only the SDK.
add_library(live_playback_player STATIC playback_player.cpp playback_root.cpp)
target_include_directories(live_playback_player PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_playback_player PUBLIC LiveSDK::sdk glm::glm)
target_compile_features(live_playback_player PUBLIC cxx_std_20)
# The batched sampler's loops vectorise only when the square root need not set errno (it never
# takes a negative argument) and the selects need not keep floating-point exception flags (nothing
# reads them); neither changes a result.
target_compile_options(live_playback_player PRIVATE -fno-math-errno -fno-trapping-math)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_playback_player PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_playback
  SOURCES playback_mcm.cpp
  OUTPUT_NAME playback
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_playback PRIVATE live_playback_player)
install(TARGETS live_plugin_playback LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
