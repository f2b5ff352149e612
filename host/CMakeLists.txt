# The host: a Qt-free library (skeleton, tasks, scheduler, blending, plugin loading, scene and
# task files, outputs) and the `live` program.
configure_file(include/live/host/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/live/host/version.hpp @ONLY)

set(_demo ${PROJECT_SOURCE_DIR}/assets/demo/tasks.json)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_demo.cpp
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_demo}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_demo.cpp
          -DFUNCTION=live::embedded_demo_tasks -DHEADER=live/host/demo.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_embed.cmake
  DEPENDS ${_demo} ${CMAKE_CURRENT_SOURCE_DIR}/cmake_embed.cmake
  COMMENT "Embedding the demo task file")

add_library(live_host STATIC
  src/blend.cpp
  src/body_mesh.cpp
  src/character.cpp
  src/character_description.cpp
  src/clip.cpp
  src/euler.cpp
  src/files.cpp
  src/forward_kinematics.cpp
  src/humanoid.cpp
  src/humanoid_body.cpp
  src/humanoid_clips.cpp
  src/idle.cpp
  src/math.cpp
  src/motion_metrics.cpp
  src/motion_report.cpp
  src/params.cpp
  src/plugin_calls.cpp
  src/child_process.cpp
  src/plugin_scan.cpp
  src/plugins.cpp
  src/pose_csv.cpp
  src/orders.cpp
  src/recorder.cpp
  src/recording_extension.cpp
  src/scene.cpp
  src/scene_extension.cpp
  src/scheduler.cpp
  src/session.cpp
  src/skeleton.cpp
  src/task.cpp
  src/task_file.cpp
  src/timeline.cpp
  src/validator.cpp
  src/validator_units.cpp
  src/weight.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/embedded_demo.cpp)
add_library(Live::host ALIAS live_host)
target_include_directories(live_host PUBLIC include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(live_host
  PUBLIC LiveSDK::sdk glm::glm nlohmann_json::nlohmann_json
  PRIVATE Boost::headers ${CMAKE_DL_LIBS})
target_compile_definitions(live_host PRIVATE
  LIVE_INSTALL_PLUGIN_RELDIR="${LIVE_INSTALL_PLUGIN_DIR}")
set_target_properties(live_host PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_subdirectory(io)

add_executable(live
  cli/clip_command.cpp
  cli/common.cpp
  cli/devices_command.cpp
  cli/main.cpp
  cli/metrics_command.cpp
  cli/orders_command.cpp
  cli/plugins_command.cpp
  cli/run_command.cpp
  cli/validate_command.cpp)
target_link_libraries(live PRIVATE live_io Boost::program_options)
install(TARGETS live RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
