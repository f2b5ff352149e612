# Plugins broken on purpose (or otherwise special), and the tests that load, list, validate and
# inspect them alongside the real plugins.
#
# Every test plugin is written to ${LIVE_TEST_PLUGIN_DIR}, never to the real plugin folder, so
# `live` meets them only when a test points it there. Other suites may use them too: depend on
# the target live_test_plugins.
add_custom_target(live_test_plugins)

# live_add_test_plugin(<name> SOURCES <files>... [DEFINITIONS <defs>...] [SUBFOLDER <folder>])
# A plugin built the way an author would build one, with the SDK's live_add_plugin(), into
# ${LIVE_TEST_PLUGIN_DIR}/<name>.so (or ${LIVE_TEST_PLUGIN_DIR}/<folder>/<name>.so).
function(live_add_test_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "SUBFOLDER" "SOURCES;DEFINITIONS")
  set(_directory ${LIVE_TEST_PLUGIN_DIR})
  if(ARG_SUBFOLDER)
    set(_directory ${LIVE_TEST_PLUGIN_DIR}/${ARG_SUBFOLDER})
  endif()
  live_add_plugin(live_test_plugin_${name}
    SOURCES ${ARG_SOURCES}
    OUTPUT_NAME ${name}
    OUTPUT_DIRECTORY ${_directory})
  target_compile_definitions(live_test_plugin_${name} PRIVATE ${ARG_DEFINITIONS})
  add_dependencies(live_test_plugins live_test_plugin_${name})
endfunction()

set(_libs ${CMAKE_CURRENT_SOURCE_DIR}/libs)

# good_c.c, a sound plugin in plain C against the C headers alone, and the same file built once
# per rule broken on purpose. -Wpedantic keeps it honest C, so that it proves the ABI needs no
# C++.
live_add_test_plugin(good_c SOURCES ${_libs}/good_c.c)
live_add_test_plugin(accepts_anything SOURCES ${_libs}/good_c.c
  DEFINITIONS C_PLUGIN_NAME="accepts_anything" C_PLUGIN_ID="org.live.test.accepts-anything"
              C_PLUGIN_TRUSTS_PARAMETERS)
live_add_test_plugin(abi_major_2 SOURCES ${_libs}/good_c.c
  DEFINITIONS C_PLUGIN_NAME="abi_major_2" C_PLUGIN_ID="org.live.test.abi_major_2"
              C_PLUGIN_ABI_MAJOR=2)
live_add_test_plugin(init_refuses SOURCES ${_libs}/good_c.c
  DEFINITIONS C_PLUGIN_NAME="init_refuses" C_PLUGIN_ID="org.live.test.init_refuses"
              C_PLUGIN_INIT_REFUSES)
# Libraries that crash, abort, exit or hang while the host loads them (their constructors, init(),
# get_factory()), in a folder of their own: whatever loads the main test folder in-process never
# meets them; the scan tests point the host at this one.
set(_fault_kinds segv abort exit hang)
set(_faults)
foreach(_where CONSTRUCTOR INIT FACTORY)
  set(_kind_number 1)
  foreach(_kind ${_fault_kinds})
    string(TOLOWER "${_kind}_in_${_where}" _fault)
    string(REPLACE "_" "-" _fault_id ${_fault})
    live_add_test_plugin(${_fault} SOURCES ${_libs}/good_c.c SUBFOLDER faults
      DEFINITIONS C_PLUGIN_NAME="${_fault}" C_PLUGIN_ID="org.live.test.${_fault_id}"
                  C_PLUGIN_FAULT_IN_${_where}=${_kind_number})
    list(APPEND _faults ${_fault})
    math(EXPR _kind_number "${_kind_number} + 1")
  endforeach()
endforeach()

foreach(_c_plugin good_c accepts_anything abi_major_2 init_refuses ${_faults})
  target_compile_options(live_test_plugin_${_c_plugin} PRIVATE -Wpedantic -Wstrict-prototypes)
  target_link_libraries(live_test_plugin_${_c_plugin} PRIVATE m)
endforeach()

# unit_c.c, a sound decision unit in plain C, and the same file built once per rule of
# decision.h broken on purpose (the validator must name each).
live_add_test_plugin(good_unit_c SOURCES ${_libs}/unit_c.c)
foreach(_rule CREATE_NULL_SILENTLY ORDER_COUNT_LIES ABORT_IN_ORDER HANG_IN_ORDER FAILS_SILENTLY
              IGNORES_REFUSALS ACCEPTS_ANY_SCRIPT ECHOES_ORDERS RETIRED_FACTORY)
  string(TOLOWER "unit_${_rule}" _unit)
  string(REPLACE "_" "-" _unit_id ${_unit})
  live_add_test_plugin(${_unit} SOURCES ${_libs}/unit_c.c
    DEFINITIONS UNIT_${_rule} UNIT_NAME="${_unit}" UNIT_PLUGIN_ID="org.live.test.${_unit_id}")
  list(APPEND _c_units ${_unit})
endforeach()
foreach(_c_unit good_unit_c ${_c_units})
  target_compile_options(live_test_plugin_${_c_unit} PRIVATE -Wpedantic -Wstrict-prototypes)
  set_target_properties(live_test_plugin_${_c_unit} PROPERTIES C_STANDARD 11 C_EXTENSIONS OFF)
endforeach()
# An MCM and a decision unit offered by one LIVE_SDK_PLUGIN.
live_add_test_plugin(mcm_and_unit SOURCES ${_libs}/mcm_and_unit.cpp)

# Not through live_add_plugin(): the point is a library that misses the rule. It defines
# live_plugin_entry with hidden visibility, so the symbol is in the file but not exported.
add_library(live_test_plugin_no_entry MODULE ${_libs}/good_c.c)
target_link_libraries(live_test_plugin_no_entry PRIVATE LiveSDK::sdk m)
target_compile_definitions(live_test_plugin_no_entry PRIVATE
  C_PLUGIN_NAME="no_entry" C_PLUGIN_ID="org.live.test.no_entry" C_PLUGIN_HIDDEN_ENTRY)
target_compile_options(live_test_plugin_no_entry PRIVATE -Wpedantic -Wstrict-prototypes)
set_target_properties(live_test_plugin_no_entry PROPERTIES
  PREFIX ""
  OUTPUT_NAME no_entry
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${LIVE_TEST_PLUGIN_DIR})
add_dependencies(live_test_plugins live_test_plugin_no_entry)

# A text file named like a plugin, written at build time.
add_custom_command(
  OUTPUT ${LIVE_TEST_PLUGIN_DIR}/not_a_library.so
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LIVE_TEST_PLUGIN_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${_libs}/not_a_library.txt
          ${LIVE_TEST_PLUGIN_DIR}/not_a_library.so
  DEPENDS ${_libs}/not_a_library.txt
  COMMENT "Writing the test plugin not_a_library.so (a text file)")
add_custom_target(live_test_plugin_not_a_library
  DEPENDS ${LIVE_TEST_PLUGIN_DIR}/not_a_library.so)
add_dependencies(live_test_plugins live_test_plugin_not_a_library)

# With the C++ layer.
live_add_test_plugin(duplicate_plugin_id SOURCES ${_libs}/duplicate_id.cpp
  DEFINITIONS DUPLICATE_PLUGIN_ID="org.live.pose" DUPLICATE_MCM_ID="duplicate_plugin_id"
              DUPLICATE_NAME="Duplicate plugin id")
live_add_test_plugin(duplicate_mcm_id SOURCES ${_libs}/duplicate_id.cpp
  DEFINITIONS DUPLICATE_PLUGIN_ID="org.live.test.duplicate-mcm-id" DUPLICATE_MCM_ID="pose"
              DUPLICATE_NAME="Duplicate MCM id")
live_add_test_plugin(bad_param_min_above_max SOURCES ${_libs}/bad_param.cpp
  DEFINITIONS BAD_PARAM_NAME="bad_param_min_above_max" BAD_PARAM_MIN_ABOVE_MAX)
live_add_test_plugin(bad_param_default_out_of_bounds SOURCES ${_libs}/bad_param.cpp
  DEFINITIONS BAD_PARAM_NAME="bad_param_default_out_of_bounds" BAD_PARAM_DEFAULT_OUT_OF_BOUNDS)
live_add_test_plugin(bad_param_choice_without_choices SOURCES ${_libs}/bad_param.cpp
  DEFINITIONS BAD_PARAM_NAME="bad_param_choice_without_choices" BAD_PARAM_CHOICE_WITHOUT_CHOICES)
live_add_test_plugin(bad_param_required_without_hint SOURCES ${_libs}/bad_param.cpp
  DEFINITIONS BAD_PARAM_NAME="bad_param_required_without_hint" BAD_PARAM_REQUIRED_WITHOUT_HINT)
live_add_test_plugin(crash_in_evaluate SOURCES ${_libs}/crash_in_evaluate.cpp)
live_add_test_plugin(nan_in_evaluate SOURCES ${_libs}/nan_in_evaluate.cpp)
live_add_test_plugin(false_full_pose SOURCES ${_libs}/false_full_pose.cpp)
live_add_test_plugin(hang_in_start SOURCES ${_libs}/hang_in_start.cpp)
# A sound plugin that tracks its underlying pose (live.host.underlying-pose/2): the scheduler's
# tests see through it what a tracking task sees inside its evaluate().
live_add_test_plugin(follow_underlying SOURCES ${_libs}/follow_underlying.cpp)

live_add_test(live_plugin_tests
  test_run_process.cpp
  test_plugin_loader.cpp
  test_plugin_validator.cpp
  test_plugins_command.cpp
  test_plugin_exports.cpp
  test_plugin_scan.cpp)
add_dependencies(live_plugin_tests live_test_plugins)
target_compile_definitions(live_plugin_tests PRIVATE LIVE_NM="${CMAKE_NM}")
