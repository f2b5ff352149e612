# A LIVE motion generator built out of tree: copy this folder and rename things to start your own.
# It needs only an installed LIVE SDK (find_package finds it through CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.25)
project(minimal_mcm VERSION 0.1.0 LANGUAGES CXX)

# Version 1 accepts every 1.x SDK: the ABI stays compatible within a major version.
find_package(LiveSDK 1 REQUIRED)

# Builds sway.so in this build folder, exporting only live_plugin_entry, so that
# `live run --plugin-path <build folder>` finds it.
live_add_plugin(minimal_mcm SOURCES sway_mcm.cpp OUTPUT_NAME sway)
target_compile_options(minimal_mcm PRIVATE -Wall -Wextra)
