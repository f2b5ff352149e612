# Tests of live_io's clip files (format_clip_file, save_clip_file): the format chosen by the
# file's extension, read back with LIVE's importers.
live_add_test(test_clip_files test_clip_files.cpp)
target_link_libraries(test_clip_files PRIVATE live_io)
