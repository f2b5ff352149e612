# The inverse-kinematics MCM. The solvers are a small static library of their own, so that the
# tests and the benchmark drive them directly; the plugin links it like any other library.
add_library(live_ik_solver STATIC ik_limits.cpp ik_solver.cpp ik_ccd.cpp ik_two_bone.cpp ik_dls.cpp
  ik_surface.cpp)
target_include_directories(live_ik_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_ik_solver PUBLIC LiveSDK::sdk glm::glm)
target_compile_features(live_ik_solver PUBLIC cxx_std_20)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_ik_solver PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

# Foot planting (the plant MCM's runtime and its reading of the motion under a task), a library of
# its own for the same reason.
add_library(live_plant STATIC plant_leg.cpp plant_underlying.cpp)
target_link_libraries(live_plant PUBLIC live_ik_solver)
set_target_properties(live_plant PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_ik
  SOURCES ik_mcm.cpp ik_task.cpp plant_mcm.cpp
  OUTPUT_NAME ik
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_ik PRIVATE live_ik_solver live_plant)
install(TARGETS live_plugin_ik LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
