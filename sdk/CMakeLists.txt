# The LIVE SDK: the C ABI headers, the header-only C++ layer, and the CMake package that lets a
# plugin build out of tree with find_package(LiveSDK).
include(CMakePackageConfigHelpers)

# The package's version is the ABI's, not the program's: a plugin asks for LiveSDK 1.
file(STRINGS include/live/version.h _abi_lines REGEX "#define LIVE_ABI_VERSION_(MAJOR|MINOR|REVISION) ")
foreach(_line IN LISTS _abi_lines)
  string(REGEX MATCH "LIVE_ABI_VERSION_([A-Z]+) ([0-9]+)" _ ${_line})
  set(LIVE_ABI_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
set(LIVE_SDK_VERSION ${LIVE_ABI_MAJOR}.${LIVE_ABI_MINOR}.${LIVE_ABI_REVISION} PARENT_SCOPE)
set(LIVE_SDK_VERSION ${LIVE_ABI_MAJOR}.${LIVE_ABI_MINOR}.${LIVE_ABI_REVISION})

add_library(live_sdk INTERFACE)
add_library(LiveSDK::sdk ALIAS live_sdk)
set_target_properties(live_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(live_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# live_add_plugin(), the same function that out-of-tree plugins get from the package.
include(cmake/LiveSDKPlugin.cmake)

set(_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/LiveSDK)
install(DIRECTORY include/live DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS live_sdk EXPORT LiveSDKTargets)
install(EXPORT LiveSDKTargets NAMESPACE LiveSDK:: DESTINATION ${_package_dir})
configure_package_config_file(cmake/LiveSDKConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/LiveSDKConfig.cmake INSTALL_DESTINATION ${_package_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/LiveSDKConfigVersion.cmake
  VERSION ${LIVE_SDK_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/LiveSDKConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/LiveSDKConfigVersion.cmake
  cmake/LiveSDKPlugin.cmake
  cmake/live-plugin.map
  DESTINATION ${_package_dir})
