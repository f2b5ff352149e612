# QtTest suites: models and widgets offscreen; the real window with OpenGL under Xvfb.
find_program(LIVE_XVFB_RUN xvfb-run)
if(NOT LIVE_XVFB_RUN)
  message(FATAL_ERROR "live-studio's GL test needs xvfb-run (Debian package xvfb, with xauth and "
                      "libgl1-mesa-dri); run scripts/install-deps or configure with "
                      "-DLIVE_BUILD_GUI=OFF")
endif()

set(_plugins live_plugin_pose live_plugin_playback live_plugin_ik live_plugin_locomotion
             live_plugin_livescript live_plugin_lua)
# live_studio_test(name SOURCES...) builds a suite with the plugins, the artefacts' folder and
# the program (LIVE_PLUGIN_DIR, LIVE_ARTEFACT_DIR, LIVE_STUDIO_PROGRAM).
function(live_studio_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE live_studio_core Qt6::Test)
  live_path_definitions(${name} PRIVATE
    LIVE_PLUGIN_DIR "${LIVE_PLUGIN_OUTPUT_DIRECTORY}"
    LIVE_ARTEFACT_DIR "${CMAKE_BINARY_DIR}/artefacts"
    LIVE_STUDIO_PROGRAM "$<TARGET_FILE:live-studio>")
  foreach(_plugin IN LISTS _plugins)
    if(TARGET ${_plugin})
      add_dependencies(${name} ${_plugin})
    endif()
  endforeach()
endfunction()

live_studio_test(gui_test_document test_document.cpp)
add_test(NAME gui_test_document COMMAND gui_test_document)
live_studio_test(gui_test_widgets test_widgets.cpp)
add_test(NAME gui_test_widgets COMMAND gui_test_widgets)
live_studio_test(gui_test_editing test_editing.cpp)
add_test(NAME gui_test_editing COMMAND gui_test_editing)
live_studio_test(gui_test_desktop test_desktop.cpp)
add_test(NAME gui_test_desktop COMMAND gui_test_desktop)
live_studio_test(gui_test_orders test_orders.cpp)
add_test(NAME gui_test_orders COMMAND gui_test_orders)
set_tests_properties(gui_test_document gui_test_widgets gui_test_editing gui_test_desktop
                     gui_test_orders PROPERTIES
  ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 300)

# The program itself, run without a display.
add_executable(gui_test_command_line test_command_line.cpp)
target_link_libraries(gui_test_command_line PRIVATE Qt6::Core Qt6::Test)
live_path_definitions(gui_test_command_line PRIVATE
  LIVE_STUDIO_PROGRAM "$<TARGET_FILE:live-studio>")
add_dependencies(gui_test_command_line live-studio)
add_test(NAME gui_test_command_line COMMAND gui_test_command_line)
set_tests_properties(gui_test_command_line PROPERTIES TIMEOUT 120)

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/artefacts)
live_studio_test(gui_test_window_gl test_window_gl.cpp)
add_test(NAME gui_test_window_gl
  COMMAND ${LIVE_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:gui_test_window_gl>)
# Under ASan, Mesa and libdbus leak at exit; that is theirs, not ours.
set_tests_properties(gui_test_window_gl PROPERTIES
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)

# The filmstrip (live-studio --render) and what it shows of the humanoid's body, under Xvfb.
live_studio_test(gui_test_filmstrip test_filmstrip.cpp)
add_dependencies(gui_test_filmstrip live-studio)
add_test(NAME gui_test_filmstrip
  COMMAND ${LIVE_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:gui_test_filmstrip>)
set_tests_properties(gui_test_filmstrip PROPERTIES
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)

live_studio_test(gui_bench_frame bench_frame.cpp)

# Pictures of the first run, the editor after undo, the Orders panel and the body mid-walk,
# under Xvfb, into the artefacts' folder (gui/README.md says which the docs show).
live_studio_test(gui_test_screenshots test_screenshots.cpp)
add_test(NAME gui_test_screenshots
  COMMAND ${LIVE_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:gui_test_screenshots>)
set_tests_properties(gui_test_screenshots PROPERTIES
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;LIBGL_ALWAYS_SOFTWARE=1" TIMEOUT 300)
