# Tests of live_io_bvh: the real files in tests/data/bvh and assets/mocap, the malformed ones in
# tests/data/bad-bvh,
# and the writer's round trip.
live_add_test(test_bvh test_bvh_read.cpp test_bvh_bad.cpp test_bvh_write.cpp test_bvh_ground.cpp)
target_link_libraries(test_bvh PRIVATE live_io_bvh)
