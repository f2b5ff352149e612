live_add_plugin(live_plugin_pose
  SOURCES pose_mcm.cpp
  OUTPUT_NAME pose
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_pose PRIVATE glm::glm)
install(TARGETS live_plugin_pose LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
