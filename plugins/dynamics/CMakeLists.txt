# The dynamics MCM. Its physics core (Bullet's btMultiBody) is a small static library of its own,
# so that the tests and the benchmark drive it directly; the plugin links it like any other
# library. Bullet in double precision: Debian's find_package(Bullet CONFIG) is broken, pkg-config
# is not (docs/DESIGN.md).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(live_dynamics_core STATIC dynamics_simulation.cpp)
target_include_directories(live_dynamics_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(live_dynamics_core PUBLIC LiveSDK::sdk glm::glm live_ik_solver
                      PRIVATE PkgConfig::BULLET)
target_compile_features(live_dynamics_core PUBLIC cxx_std_20)
# Linked into a shared module, so position independent, and hidden like the module's own code.
set_target_properties(live_dynamics_core PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

live_add_plugin(live_plugin_dynamics
  SOURCES dynamics_mcm.cpp
  OUTPUT_NAME dynamics
  OUTPUT_DIRECTORY ${LIVE_PLUGIN_OUTPUT_DIRECTORY})
target_link_libraries(live_plugin_dynamics PRIVATE live_dynamics_core)
install(TARGETS live_plugin_dynamics LIBRARY DESTINATION ${LIVE_INSTALL_PLUGIN_DIR})
