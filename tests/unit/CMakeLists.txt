# Host unit tests: one file per job or module.
live_add_test(live_unit_tests
  test_euler.cpp
  test_math.cpp)
