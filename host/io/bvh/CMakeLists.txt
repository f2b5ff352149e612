add_library(live_io_bvh STATIC bvh_reader.cpp bvh_writer.cpp)
target_include_directories(live_io_bvh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(live_io_bvh PUBLIC live_host)
set_target_properties(live_io_bvh PROPERTIES POSITION_INDEPENDENT_CODE ON)
