# The livescript decision unit. The parser and interpreter are a small static library of their
# own, so that the tests drive them without a host; the plugin wraps it in the C ABI. The order
# library (orders.live) ships beside the plugin, in scripts/, where the host looks for it.
add_library(live_livescript STATIC parser.cpp interpreter.cpp library.cpp)
target_include_directories(live_livescript PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_livescript PUBLIC LiveSDK::sdk)
target_compile_features(live_livescript PUBLIC cxx_std_20)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_livescript PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_livescript
  SOURCES livescript_plugin.cpp
  OUTPUT_NAME livescript
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_livescript PRIVATE live_livescript)
install(TARGETS live_plugin_livescript LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})

# Copied at build time (and again whenever it changes), so the built tree runs like an install.
set(LIVE_LIVESCRIPT_ORDERS ${LIVE_PLUGIN_OUTPUT_DIRECTORY}/scripts/orders.live)
add_custom_command(
  OUTPUT ${LIVE_LIVESCRIPT_ORDERS}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/orders.live
          ${LIVE_LIVESCRIPT_ORDERS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/orders.live
  COMMENT "Copying the livescript order library")
add_custom_target(live_livescript_orders DEPENDS ${LIVE_LIVESCRIPT_ORDERS})
add_dependencies(live_plugin_livescript live_livescript_orders)
install(FILES orders.live DESTINATION ${LIVE_INSTALL_PLUGIN_DIR}/scripts)
