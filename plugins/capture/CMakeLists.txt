# The capture MCM. What does not need a device (report parsing, replay files, the motion of rate
# control and trackers) is a static library of its own, so that the tests drive it directly; the
# plugin adds the live device layer (hidapi, its hidraw back end) and the MCM.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)

add_library(live_capture_core STATIC spacemouse.cpp replay.cpp motion.cpp)
target_include_directories(live_capture_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_capture_core PUBLIC glm::glm)
target_compile_features(live_capture_core PUBLIC cxx_std_20)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_capture_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

find_package(Threads REQUIRED)
live_add_plugin(live_plugin_capture
  SOURCES capture_mcm.cpp hid_devices.cpp
  OUTPUT_NAME capture
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_capture PRIVATE live_capture_core PkgConfig::HIDAPI
                      Threads::Threads)
install(TARGETS live_plugin_capture LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
