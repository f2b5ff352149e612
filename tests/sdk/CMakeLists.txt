# The SDK's own checks: its headers compile cleanly as strict C11, C++17 and C++20 and hold the
# ABI facts plugins rely on (sdk.headers.*), and an installed SDK builds and runs the out-of-tree
# example plugin in examples/minimal-mcm (sdk.install).

# Every public header, found rather than listed, so that a new header is checked the day it lands.
set(_sdk_include ${PROJECT_SOURCE_DIR}/sdk/include)
file(GLOB _c_headers CONFIGURE_DEPENDS RELATIVE ${_sdk_include} ${_sdk_include}/live/*.h)
file(GLOB _cxx_headers CONFIGURE_DEPENDS RELATIVE ${_sdk_include} ${_sdk_include}/live/cpp/*.hpp)

# One translation unit per header that includes it alone, twice: it must bring everything it
# uses with it and have an include guard. The typedef keeps the unit non-empty for -pedantic.
function(live_header_sources out extension)
  set(sources)
  foreach(header IN LISTS ARGN)
    string(MAKE_C_IDENTIFIER ${header} name)
    set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${name}.${extension})
    file(CONFIGURE OUTPUT ${source} CONTENT
         "#include <${header}>\n#include <${header}>\ntypedef int ${name}_compiles_alone;\n")
    list(APPEND sources ${source})
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()
live_header_sources(_c_header_sources c ${_c_headers})
live_header_sources(_cxx_header_sources cpp ${_c_headers} ${_cxx_headers})

# The strict flags belong to these targets only: they test the headers, not the rest of the tree.
function(live_sdk_check name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "CXX_STANDARD" "SOURCES")
  set(target live_sdk_check_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE LiveSDK::sdk)
  target_compile_options(${target} PRIVATE -Wall -Wextra -pedantic -Werror)
  set_target_properties(${target} PROPERTIES
    C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(ARG_CXX_STANDARD)
    set_target_properties(${target} PROPERTIES
      CXX_STANDARD ${ARG_CXX_STANDARD} CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  endif()
  # Running it proves that every unit above compiled under these flags, and checks at run time
  # what a static assertion cannot.
  add_test(NAME sdk.headers.${name} COMMAND ${target})
endfunction()

live_sdk_check(c11 SOURCES abi_check.c ${_c_header_sources})
foreach(standard 17 20)
  live_sdk_check(cxx${standard} CXX_STANDARD ${standard}
    SOURCES abi_check.cpp abi_layout.c ${_cxx_header_sources})
endforeach()

# Installs this build tree (it must be built: ctest runs after the build) and builds the example
# against the install, as a researcher would; see install_test.cmake.
add_test(NAME sdk.install
  COMMAND ${CMAKE_COMMAND}
    -DLIVE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DLIVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DLIVE_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}
    -DLIVE_GENERATOR=${CMAKE_GENERATOR}
    -DLIVE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DLIVE_BUILD_TYPE=$<CONFIG>
    -DLIVE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DLIVE_NM=${CMAKE_NM}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(sdk.install PROPERTIES TIMEOUT 600)
