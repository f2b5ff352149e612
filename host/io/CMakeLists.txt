# Offline import and export, apart from the runtime (as ozz-animation keeps its offline
# libraries): one library per format, and live_io that loads a character from what a scene names.
add_subdirectory(bvh)
add_subdirectory(gltf_import)
add_subdirectory(gltf_export)

add_library(live_io STATIC src/load.cpp)
add_library(Live::io ALIAS live_io)
target_include_directories(live_io PUBLIC include)
target_link_libraries(live_io PUBLIC live_io_bvh live_io_gltf_import live_io_gltf_export live_host)
