# Host unit tests: one file per job or module.
live_add_test(live_unit_tests
  test_blend.cpp
  test_body_mesh.cpp
  test_character.cpp
  test_character_extension.cpp
  test_clip.cpp
  test_recorder.cpp
  test_euler.cpp
  test_forward_kinematics.cpp
  test_idle.cpp
  test_math.cpp
  test_motion_metrics.cpp
  test_motion_report.cpp
  test_pose_csv.cpp
  test_scheduler.cpp
  test_skeleton.cpp
  test_task_file.cpp
  test_task_extensions.cpp
  test_weight.cpp)
# test_scheduler.cpp checks what the real playback plugin declares (live.mcm.full-pose/1), and
# what a tracking task sees through the test plugin follow_underlying.
add_dependencies(live_unit_tests live_plugin_playback live_test_plugin_follow_underlying)

# A separate executable: it replaces the global operator new to count allocations, and exports
# it so that the plugins it loads allocate through it too.
live_add_test(live_no_allocation_test test_no_allocation.cpp)
set_target_properties(live_no_allocation_test PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(live_no_allocation_test live_test_plugin_follow_underlying)
