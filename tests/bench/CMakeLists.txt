# Benchmarks (Google Benchmark). Speed is measured here, never in timed unit tests; run
#   build/release/bin/bench_host
# for the figures.
add_executable(bench_host bench_host.cpp)
target_link_libraries(bench_host PRIVATE live_test_paths benchmark::benchmark)
add_dependencies(bench_host live_plugin_pose)

# ctest runs each benchmark briefly so that their correctness guards (SkipWithError when the
# blend is not what the tasks ask for) are checked on every build; the figures come from full runs.
add_test(NAME bench_host_guards
         COMMAND bench_host --benchmark_min_time=0.01 --benchmark_filter=/1$|/100$|Resolve|Blend|Forward)
set_tests_properties(bench_host_guards PROPERTIES
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300)

# Import (load time, sampling cost per joint) and the IK solver; each prints its own figures.
add_executable(bench_io_bvh bench_io_bvh.cpp)
target_link_libraries(bench_io_bvh PRIVATE live_test_paths live_io_bvh benchmark::benchmark_main)
add_executable(bench_io_gltf bench_io_gltf.cpp)
target_link_libraries(bench_io_gltf PRIVATE live_test_paths live_io_gltf_import
                      benchmark::benchmark_main)
add_executable(bench_ik bench_ik.cpp bench_plant.cpp)
target_link_libraries(bench_ik PRIVATE live_test_paths live_ik_solver live_plant benchmark::benchmark)
# bench_plant's session benchmarks load the real plugins.
add_dependencies(bench_ik live_plugin_ik live_plugin_playback)
# Its guard stops when a solve that must reach misses (a DLS or CCD regression), or when the
# plant benchmark plants nothing.
add_test(NAME bench_ik_guards COMMAND bench_ik --benchmark_min_time=0.01)
set_tests_properties(bench_ik_guards PROPERTIES
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300)
add_executable(bench_playback bench_playback.cpp)
target_link_libraries(bench_playback PRIVATE live_test_paths benchmark::benchmark_main)
add_dependencies(bench_playback live_plugin_playback)

# The dynamics core's real-time factor; its guard stops on a blow-up or a non-finite rotation.
add_executable(bench_dynamics bench_dynamics.cpp)
target_link_libraries(bench_dynamics PRIVATE live_test_paths live_dynamics_core benchmark::benchmark)
add_test(NAME bench_dynamics_guards COMMAND bench_dynamics --benchmark_min_time=0.01)
set_tests_properties(bench_dynamics_guards PROPERTIES
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300)

# The built-in humanoid's body mesh, made once per process.
add_executable(bench_body bench_body.cpp)
target_link_libraries(bench_body PRIVATE live_host benchmark::benchmark_main)
add_test(NAME bench_body_guards COMMAND bench_body --benchmark_min_time=0.01)
set_tests_properties(bench_body_guards PROPERTIES FAIL_REGULAR_EXPRESSION "ERROR OCCURRED"
                                                  TIMEOUT 300)

# The locomotion MCM per frame, against playback of the same walk (both through a session).
add_executable(bench_locomotion bench_locomotion.cpp)
target_link_libraries(bench_locomotion PRIVATE live_locomotion_test_support benchmark::benchmark_main)
add_dependencies(bench_locomotion live_plugin_locomotion live_plugin_playback)
add_test(NAME bench_locomotion_guards COMMAND bench_locomotion --benchmark_min_time=0.01)
set_tests_properties(bench_locomotion_guards PROPERTIES
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300)

# What the motion report (metrics.json) adds to a run, against a run's frame; its guard stops when
# the report finds no foot contact in a walk-like motion.
add_executable(bench_motion_report bench_motion_report.cpp)
target_link_libraries(bench_motion_report PRIVATE live_test_paths benchmark::benchmark)
add_dependencies(bench_motion_report live_plugin_pose)
add_test(NAME bench_motion_report_guards COMMAND bench_motion_report --benchmark_min_time=0.01)
set_tests_properties(bench_motion_report_guards PROPERTIES
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 300)
