# Tests of the `live` program as a user runs it: the real binary as a child process, with the
# real plugins, each case in a fresh temporary folder. Fixtures are in tests/data/.
live_add_test(live_cli_tests
  test_cli_bad_input.cpp
  test_cli_clips.cpp
  test_cli_metrics.cpp
  test_cli_poses.cpp
  test_cli_progress.cpp
  test_cli_run.cpp
  test_cli_timeline.cpp
  test_cli_usage.cpp)
# forkpty() for the progress-bar test, which needs standard error on a terminal.
target_link_libraries(live_cli_tests PRIVATE util)
