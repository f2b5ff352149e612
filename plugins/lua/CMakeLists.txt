# The Lua 5.4 decision unit. The binding (sandbox, live module, bounds) is a small static library
# of its own, so that the tests drive it without a host; the plugin wraps it in the C ABI. The
# order library (orders.lua) ships beside the plugin, in scripts/, where the host looks for it.
find_package(PkgConfig REQUIRED)
# GLOBAL: the tests make bytecode with a plain Lua state of their own.
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET GLOBAL lua5.4)

add_library(live_lua STATIC lua_unit.cpp lua_sandbox.cpp)
target_include_directories(live_lua PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_lua PUBLIC LiveSDK::sdk PRIVATE PkgConfig::LUA)
target_compile_features(live_lua PUBLIC cxx_std_20)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_lua PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_lua
  SOURCES lua_plugin.cpp
  OUTPUT_NAME lua
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_lua PRIVATE live_lua)
install(TARGETS live_plugin_lua LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})

# Copied at build time (and again whenever it changes), so the built tree runs like an install.
set(LIVE_LUA_ORDERS ${LIVE_PLUGIN_OUTPUT_DIRECTORY}/scripts/orders.lua)
add_custom_command(
  OUTPUT ${LIVE_LUA_ORDERS}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/orders.lua ${LIVE_LUA_ORDERS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/orders.lua
  COMMENT "Copying the Lua order library")
add_custom_target(live_lua_orders DEPENDS ${LIVE_LUA_ORDERS})
add_dependencies(live_plugin_lua live_lua_orders)
install(FILES orders.lua DESTINATION ${LIVE_INSTALL_PLUGIN_DIR}/scripts)
