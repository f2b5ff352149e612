# sdk.install: what a researcher and an integrator do with a released LIVE, end to end. Installs
# the build tree to a fresh prefix, builds examples/minimal-mcm and examples/json-unit against
# that prefix only, and runs the installed `live` on the results. Run by ctest as
#   cmake -DLIVE_BUILD_DIR=... -DLIVE_SOURCE_DIR=... -DLIVE_WORK_DIR=... -DLIVE_GENERATOR=...
#         -DLIVE_MAKE_PROGRAM=... -DLIVE_BUILD_TYPE=... -DLIVE_CXX_COMPILER=... -DLIVE_NM=...
#         -P install_test.cmake
cmake_minimum_required(VERSION 3.25)

foreach(variable LIVE_BUILD_DIR LIVE_SOURCE_DIR LIVE_WORK_DIR LIVE_GENERATOR LIVE_CXX_COMPILER
                 LIVE_NM)
  if(NOT DEFINED ${variable} OR "${${variable}}" STREQUAL "")
    message(FATAL_ERROR "install_test.cmake: -D${variable}=... is required")
  endif()
endforeach()

string(TIMESTAMP _started "%s")
string(RANDOM LENGTH 8 _suffix)
set(_root ${LIVE_WORK_DIR}/install-test-${_suffix})
file(REMOVE_RECURSE ${_root})
file(MAKE_DIRECTORY ${_root}/prefix ${_root}/example)
# `live` reports canonical paths; compare against the same spelling.
file(REAL_PATH ${_root} _root)
set(_prefix ${_root}/prefix)
set(_example ${_root}/example)
set(_example_source ${LIVE_SOURCE_DIR}/examples/minimal-mcm)

# Only the prefix may supply plugins, so that the check of `live plugins` means something.
unset(ENV{LIVE_PLUGIN_PATH})

# Cleans up before failing: the prefix is temporary whatever the outcome. The message is the
# arguments joined, each taken whole (an output may hold semicolons).
function(fail)
  set(text "")
  math(EXPR last "${ARGC} - 1")
  foreach(i RANGE ${last})
    string(APPEND text "${ARGV${i}}")
  endforeach()
  file(REMOVE_RECURSE ${_root})
  message(FATAL_ERROR "${text}")
endfunction()

# Runs a command; fails unless it exits 0. Its output goes to <prefix>_OUT. The timeout stops a
# hang here, well before ctest's, so that the prefix is still removed.
function(run prefix)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  TIMEOUT 240)
  if(NOT rc EQUAL 0)
    list(JOIN ARGN " " command)
    fail("`${command}` exited with ${rc}\n--- stdout:\n${out}\n--- stderr:\n${err}")
  endif()
  set(${prefix}_OUT "${out}" PARENT_SCOPE)
endfunction()

function(expect_contains text expected what)
  string(FIND "${text}" "${expected}" at)
  if(at EQUAL -1)
    fail("${what}: expected to find \"${expected}\" in:\n${text}")
  endif()
endfunction()

# 1. Install, and check the layout that `live`, find_package and users rely on.
set(_config_args)
if(LIVE_BUILD_TYPE)
  set(_config_args --config ${LIVE_BUILD_TYPE})
endif()
run(install ${CMAKE_COMMAND} --install ${LIVE_BUILD_DIR} --prefix ${_prefix} ${_config_args})
foreach(file bin/live lib/live/plugins/pose.so lib/cmake/LiveSDK/LiveSDKConfig.cmake
             lib/cmake/LiveSDK/LiveSDKConfigVersion.cmake lib/cmake/LiveSDK/LiveSDKTargets.cmake
             lib/cmake/LiveSDK/LiveSDKPlugin.cmake lib/cmake/LiveSDK/live-plugin.map)
  if(NOT EXISTS ${_prefix}/${file})
    fail("the install lacks ${file}")
  endif()
endforeach()
file(GLOB_RECURSE _headers RELATIVE ${LIVE_SOURCE_DIR}/sdk/include ${LIVE_SOURCE_DIR}/sdk/include/*)
foreach(header IN LISTS _headers)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${LIVE_SOURCE_DIR}/sdk/include/${header}
                          ${_prefix}/include/${header} RESULT_VARIABLE differs)
  if(NOT differs EQUAL 0)
    fail("include/${header} is missing from the install or differs from sdk/include/${header}")
  endif()
endforeach()

# 2. Build the example against the prefix alone, with the tree's generator, build type and
# compiler, but none of its flags: under the sanitizer build this makes an uninstrumented plugin
# that the instrumented `live` must still load, as a researcher's plugin would be.
set(_generator_args -G ${LIVE_GENERATOR})
if(LIVE_MAKE_PROGRAM)
  list(APPEND _generator_args -DCMAKE_MAKE_PROGRAM=${LIVE_MAKE_PROGRAM})
endif()
if(LIVE_BUILD_TYPE)
  list(APPEND _generator_args -DCMAKE_BUILD_TYPE=${LIVE_BUILD_TYPE})
endif()
run(configure ${CMAKE_COMMAND} -S ${_example_source} -B ${_example} ${_generator_args}
    -DCMAKE_CXX_COMPILER=${LIVE_CXX_COMPILER} -DCMAKE_PREFIX_PATH=${_prefix})
file(STRINGS ${_example}/CMakeCache.txt _found REGEX "^LiveSDK_DIR:")
if(NOT _found STREQUAL "LiveSDK_DIR:PATH=${_prefix}/lib/cmake/LiveSDK")
  fail("find_package(LiveSDK) should find the fresh install, found: ${_found}")
endif()
run(build ${CMAKE_COMMAND} --build ${_example} ${_config_args})
set(_plugin ${_example}/sway.so)
if(NOT EXISTS ${_plugin})
  fail("the example build made no ${_plugin}")
endif()

# 3. A plugin exports its entry and nothing else (docs/DESIGN.md, "The SDK ABI").
foreach(library ${_plugin} ${_prefix}/lib/live/plugins/pose.so)
  run(nm ${LIVE_NM} -D --defined-only ${library})
  string(REPLACE "\n" ";" _lines "${nm_OUT}")
  set(_symbols)
  foreach(line IN LISTS _lines)
    if(line MATCHES "([^ ]+)$")
      list(APPEND _symbols ${CMAKE_MATCH_1})
    endif()
  endforeach()
  if(NOT _symbols STREQUAL "live_plugin_entry")
    fail("${library} should export live_plugin_entry alone; `nm -D --defined-only` lists:\n"
         "${nm_OUT}")
  endif()
endforeach()

# 4. The installed `live` accepts the plugin and finds the installed plugins by itself.
run(validate ${_prefix}/bin/live plugin validate ${_plugin})
expect_contains("${validate_OUT}" "PASSED" "live plugin validate")
run(plugins ${_prefix}/bin/live plugins --plugin-path ${_example})
expect_contains("${plugins_OUT}" "MCM sway:" "live plugins")
expect_contains("${plugins_OUT}" "file: ${_plugin}\n" "live plugins")
expect_contains("${plugins_OUT}" "MCM pose:" "live plugins")
expect_contains("${plugins_OUT}" "file: ${_prefix}/lib/live/plugins/pose.so\n" "live plugins")
expect_contains("${plugins_OUT}" "Skipped (0):" "live plugins")

# 5. Run the example's task file and read the poses back: the bones its tasks drive swing about
# their axis, and no other bone leaves its rest rotation (identity on the built-in humanoid).
run(live_run ${_prefix}/bin/live run --plugin-path ${_example} --tasks ${_example_source}/tasks.json
    --output ${_root}/out --duration 3)
set(_poses ${_root}/out/poses.csv)
if(NOT EXISTS ${_poses})
  fail("live run wrote no ${_poses}")
endif()

# What tasks.json asks for, per bone: the quaternion component of its axis (qx 4, qy 5, qz 6 in
# the CSV row), the task's start, and sin(amplitude / 2), the most that component may reach (a
# generator that adds to last frame's pose instead of the rest pose overshoots it). "spine" is
# the group of Spine and Chest.
set(_swaying Spine Chest Head)
set(_axis_Spine 6)
set(_axis_Chest 6)
set(_axis_Head 4)
set(_start_Spine 0)
set(_start_Chest 0)
set(_start_Head 0.5)
set(_bound_Spine 0.0523361)  # 6 degrees
set(_bound_Chest 0.0523361)
set(_bound_Head 0.1045286)  # 12 degrees
set(_tolerance 1e-6)

file(STRINGS ${_poses} _rows)
list(POP_FRONT _rows _header)
if(NOT _header STREQUAL "frame,time,character,bone,qx,qy,qz,qw,px,py,pz")
  fail("${_poses}: unexpected header ${_header}")
endif()
set(_last_frame -1)
foreach(row IN LISTS _rows)
  string(REPLACE "," ";" fields "${row}")
  list(GET fields 0 frame)
  list(GET fields 1 time)
  list(GET fields 3 bone)
  set(_last_frame ${frame})
  set(axis -1)
  if(bone IN_LIST _swaying)
    if(NOT time LESS _start_${bone})
      set(axis ${_axis_${bone}})
    endif()
  endif()
  # Off its axis a swaying bone has no rotation; a bone at rest has none on any axis.
  foreach(component 4 5 6)
    list(GET fields ${component} value)
    if(component EQUAL axis)
      if(NOT DEFINED _min_${bone} OR value LESS _min_${bone})
        set(_min_${bone} ${value})
      endif()
      if(NOT DEFINED _max_${bone} OR value GREATER _max_${bone})
        set(_max_${bone} ${value})
      endif()
    elseif(NOT (value GREATER_EQUAL -${_tolerance} AND value LESS_EQUAL ${_tolerance}))
      fail("${_poses}: frame ${frame}, ${bone}: component ${component} is ${value}, expected 0 "
           "(row: ${row})")
    endif()
  endforeach()
  if(axis EQUAL -1)
    list(GET fields 7 w)
    if(NOT w GREATER_EQUAL 0.999999)
      fail("${_poses}: frame ${frame}, ${bone} should be at rest (row: ${row})")
    endif()
  endif()
endforeach()
if(NOT _last_frame EQUAL 90)
  fail("${_poses}: expected frames 0 to 90 (3 s at 30 fps), the last is ${_last_frame}")
endif()
# Half the sine of half the smallest amplitude (6 degrees): more than rounding, less than a sway.
foreach(bone IN LISTS _swaying)
  if(NOT DEFINED _max_${bone} OR NOT _max_${bone} GREATER_EQUAL 0.026 OR
     NOT _min_${bone} LESS_EQUAL -0.026)
    fail("${_poses}: ${bone} should swing both ways about its axis; its component ranged over "
         "[${_min_${bone}}, ${_max_${bone}}]")
  endif()
  if(NOT (_max_${bone} LESS_EQUAL _bound_${bone} AND _min_${bone} GREATER_EQUAL -${_bound_${bone}}))
    fail("${_poses}: ${bone} swings beyond its amplitude: its component ranged over "
         "[${_min_${bone}}, ${_max_${bone}}], the amplitude allows +/-${_bound_${bone}}")
  endif()
endforeach()

# 6. The decision unit example, built the same way: it passes the validator (which runs its
# orders), and `live run --decision json` takes an order written with capitals, line breaks and
# a choice ("ZYX") that only the text as written keeps.
set(_unit_source ${LIVE_SOURCE_DIR}/examples/json-unit)
set(_unit ${_root}/json-unit)
run(configure_unit ${CMAKE_COMMAND} -S ${_unit_source} -B ${_unit} ${_generator_args}
    -DCMAKE_CXX_COMPILER=${LIVE_CXX_COMPILER} -DCMAKE_PREFIX_PATH=${_prefix})
run(build_unit ${CMAKE_COMMAND} --build ${_unit} ${_config_args})
set(_unit_plugin ${_unit}/json.so)
if(NOT EXISTS ${_unit_plugin})
  fail("the example build made no ${_unit_plugin}")
endif()
run(validate_unit ${_prefix}/bin/live plugin validate ${_unit_plugin} --verbose)
expect_contains("${validate_unit_OUT}" "  PASS json: handle_order (known: " "live plugin validate")
expect_contains("${validate_unit_OUT}" "PASSED" "live plugin validate")
run(plugins_unit ${_prefix}/bin/live plugins --plugin-path ${_unit})
expect_contains("${plugins_unit_OUT}" "decision unit json:" "live plugins")
set(_order "[{\"id\": \"Look\", \"mcm\": \"pose\", \"bones\": [\"Head\"],\n  \"end\": 3, \"fade_in\": 0,\n  \"params\": {\"euler_deg\": [20, 30, 0], \"order\": \"ZYX\"}}]")
run(run_unit ${_prefix}/bin/live run --plugin-path ${_unit} --decision json --order "${_order}"
    --output ${_root}/unit-out --duration 2)
expect_contains("${run_unit_OUT}" ": Look\n" "live run --decision json")
# The Head at Euler (20, 30, 0) degrees composed Z, then Y, then X: z = -0.044943 (XYZ, the
# default order, would give +0.044943), x = 0.167731, y = 0.254887, w = 0.951251.
file(STRINGS ${_root}/unit-out/poses.csv _unit_rows REGEX "^60,[^,]*,[^,]*,Head,")
if(NOT _unit_rows MATCHES "^60,[^,]*,[^,]*,Head,0\\.16773[0-9]*,0\\.25488[0-9]*,-0\\.04494[0-9]*,0\\.95125")
  fail("${_root}/unit-out/poses.csv: the Head at frame 60 should be the ZYX rotation "
       "(0.16773, 0.25489, -0.04494, 0.95125), found: ${_unit_rows}")
endif()
# A syntax error on the order's second line is placed there, in the order as written: at the
# string "end" where a ',' or '}' was due (nlohmann names the last byte it read, its closing quote).
execute_process(COMMAND ${_prefix}/bin/live run --plugin-path ${_unit} --decision json
                        --order "[{\"mcm\": \"pose\",\n  \"bones\": [\"Head\"] \"end\": 3}]"
                        --output ${_root}/unit-bad
                RESULT_VARIABLE _bad_rc ERROR_VARIABLE _bad_err TIMEOUT 240)
if(NOT _bad_rc EQUAL 1)
  fail("live run with a malformed JSON order should exit with 1, exited with ${_bad_rc}")
endif()
expect_contains("${_bad_err}" ": line 2, column 25: malformed JSON: syntax error while parsing "
                "object - unexpected string literal; expected '}'" "live run --decision json")

file(REMOVE_RECURSE ${_root})
string(TIMESTAMP _finished "%s")
math(EXPR _seconds "${_finished} - ${_started}")
message(STATUS "sdk.install: installed, built examples/minimal-mcm and examples/json-unit, "
               "validated and ran them in ${_seconds} s")
