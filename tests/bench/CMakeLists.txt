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
