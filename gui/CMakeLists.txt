# live-studio: the Qt 6 Widgets GUI. The only part of LIVE that links Qt; it drives live_host.
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets Test)

set(CMAKE_AUTOMOC ON)

# Models, undo commands and widgets, apart from main() so the tests drive the same code.
add_library(live_studio_core STATIC
  src/document.cpp
  src/task_file_writer.cpp
  src/commands.cpp
  src/task_list_model.cpp
  src/timeline_widget.cpp
  src/param_editor.cpp
  src/task_editor.cpp
  src/scene_tree.cpp
  src/scene_renderer.cpp
  src/view3d.cpp
  src/order_box.cpp
  src/plugins_panel.cpp
  src/transport.cpp
  src/filmstrip.cpp
  src/help.cpp
  src/main_window.cpp)
target_include_directories(live_studio_core PUBLIC src)
target_link_libraries(live_studio_core
  PUBLIC live_host live_io Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets)

add_executable(live-studio app/main.cpp)
target_link_libraries(live-studio PRIVATE live_studio_core)
install(TARGETS live-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(LIVE_BUILD_TESTS)
  # The top level enables testing after this folder is added; tests added before would be lost.
  enable_testing()
  add_subdirectory(tests)
endif()
