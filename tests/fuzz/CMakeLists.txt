# libFuzzer targets for the importers (clang only; the `fuzz` preset builds them). ctest runs
# each for a bounded time from the real fixtures as seed corpus; any crash, leak, sanitizer
# report or timeout fails the test.
set(_data ${PROJECT_SOURCE_DIR}/tests/data)
set(LIVE_FUZZ_SECONDS 60 CACHE STRING "How long ctest runs each fuzzer")

function(live_add_fuzzer name library)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${library})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}.corpus)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:${name}> -max_total_time=${LIVE_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -print_final_stats=1 ${corpus} ${ARGN})
  file(MAKE_DIRECTORY ${corpus})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction()

live_add_fuzzer(fuzz_bvh live_io_bvh ${_data}/bvh)
# Big seeds (CesiumMan is 0.5 MB) slow it fourfold; mutations past 64 KiB find little more.
live_add_fuzzer(fuzz_gltf live_io_gltf_import -max_len=65536 ${_data}/gltf-made ${_data}/gltf
                ${_data}/bad-gltf)
