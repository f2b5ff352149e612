# Tests of live_io_gltf_import against tests/data/gltf, gltf-made and bad-gltf.
live_add_test(test_gltf_import test_gltf_import.cpp)
target_link_libraries(test_gltf_import PRIVATE live_io_gltf_import)
