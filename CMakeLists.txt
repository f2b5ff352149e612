cmake_minimum_required(VERSION 3.25)
project(LIVE VERSION 0.1.0 DESCRIPTION "Co-operative and concurrent blending of motion generators"
        LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LIVE_BUILD_TESTS "Build the tests and benchmarks" ON)
option(LIVE_BUILD_FUZZERS "Build the libFuzzer targets of the importers (clang)" OFF)

include(GNUInstallDirs)

# Programs go to bin/ and plugins to lib/live/plugins/, in the build tree as in an install, so
# `live` finds its plugins at <bin>/../lib/live/plugins either way.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(LIVE_PLUGIN_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/live/plugins)
set(LIVE_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/live/plugins)

# ccache, when installed (scripts/install-deps installs it), keeps compiled objects between
# builds and between clean clones on the same machine: CI rebuilds three trees, and most of a
# change leaves most objects as they were. Paths are hashed relative to the source tree, so that
# two clones, or two worktrees, share one cache. LIVE_CCACHE=OFF builds without it.
option(LIVE_CCACHE "Compile through ccache when it is installed" ON)
find_program(LIVE_CCACHE_PROGRAM ccache)
if(LIVE_CCACHE AND LIVE_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
                CCACHE_SLOPPINESS=pch_defines,time_macros ${LIVE_CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${_launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_launcher})
endif()

# Warnings are part of the build: every target of the tree is -Wall -Wextra clean.
add_compile_options(-Wall -Wextra)

find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

# live_path_definitions(), for the tests of tests/ and gui/tests.
include(tests/support/live_paths.cmake)

add_subdirectory(sdk)
add_subdirectory(host)
add_subdirectory(plugins)
option(LIVE_BUILD_GUI "Build live-studio, the Qt 6 GUI" ON)
if(LIVE_BUILD_GUI)
  add_subdirectory(gui)
endif()

if(LIVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIVE_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
