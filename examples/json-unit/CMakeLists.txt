# A LIVE decision unit built out of tree: orders as JSON lists of tasks. Copy this folder to start
# a unit of your own. It needs only an installed LIVE SDK (find_package finds it through
# CMAKE_PREFIX_PATH) and nlohmann-json (Debian: nlohmann-json3-dev).
cmake_minimum_required(VERSION 3.25)
project(json_unit VERSION 0.1.0 LANGUAGES CXX)

# Version 1 accepts every 1.x SDK: the ABI stays compatible within a major version.
find_package(LiveSDK 1 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Builds json.so in this build folder, exporting only live_plugin_entry, so that
# `live run --plugin-path <build folder> --decision json` finds it.
live_add_plugin(json_unit SOURCES json_unit.cpp OUTPUT_NAME json)
target_link_libraries(json_unit PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(json_unit PRIVATE -Wall -Wextra)
