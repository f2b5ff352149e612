# Tests of live_io_gltf_export: the GLB read back with tinygltf and with LIVE's importer, and
# checked by the Khronos glTF Validator (Node.js and tests/tools/gltf-validator, which
# scripts/install-deps sets up; the test fails, never skips, when they are missing).
find_package(TinyGLTF CONFIG REQUIRED)
find_program(LIVE_NODE NAMES node nodejs DOC "Node.js, to run the Khronos glTF Validator")

live_add_test(test_gltf_export test_gltf_export.cpp)
target_link_libraries(test_gltf_export PRIVATE
  live_io_gltf_export live_io_gltf_import TinyGLTF::TinyGLTF)
live_path_definitions(test_gltf_export PRIVATE
  LIVE_NODE "${LIVE_NODE}"
  LIVE_GLTF_VALIDATOR_SCRIPT "${PROJECT_SOURCE_DIR}/tests/tools/gltf-validator/validate.mjs")
