// Helpers shared by the test suites: where things are, the real plugins, small builders.
#ifndef LIVE_TESTS_LIVE_TEST_HPP
#define LIVE_TESTS_LIVE_TEST_HPP

#include <filesystem>
#include <string>
#include <vector>

#include "live/host/euler.hpp"
#include "live/host/plugins.hpp"
#include "live/host/task.hpp"

namespace live::test {

inline std::filesystem::path plugin_dir() {
  return LIVE_PLUGIN_DIR;
}
inline std::filesystem::path test_plugin_dir() {
  return LIVE_TEST_PLUGIN_DIR;
}
inline std::filesystem::path source_dir() {
  return LIVE_SOURCE_DIR;
}
inline std::filesystem::path data_dir() {
  return LIVE_TEST_DATA_DIR;
}
inline std::filesystem::path live_binary() {
  return LIVE_BINARY;
}

// The plugins of plugins/, as built: the real ones, loaded at run time.
inline void load_real_plugins(PluginRegistry& registry) {
  registry.load_path(plugin_dir(), true);
}

// The angle in radians of the rotation between two unit quaternions, accurate near zero (the
// atan2 of the relative rotation, not the acos of a dot product).
inline double angle_between(const live_quat& a, const live_quat& b) {
  const glm::dquat qa(a.w, a.x, a.y, a.z), qb(b.w, b.x, b.y, b.z);
  const glm::dquat r = glm::conjugate(qa) * qb;
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w));
}

inline live_quat from_degrees(double x, double y, double z, EulerOrder order = EulerOrder::XYZ) {
  return euler_to_quat(glm::dvec3(x, y, z) * sdk::kDegreesToRadians, order);
}

inline glm::dvec3 to_degrees(const live_quat& q, EulerOrder order = EulerOrder::XYZ) {
  return quat_to_euler(q, order) / sdk::kDegreesToRadians;
}

// A task of the pose MCM holding `bones` at Euler angles (degrees, XYZ).
inline TaskSpec pose_task(const PluginRegistry& registry, std::string id,
                          std::vector<std::string> bones, double start, double end,
                          live_priority priority, glm::dvec3 degrees, double weight = 1.0) {
  TaskSpec spec;
  spec.id = std::move(id);
  spec.mcm = "pose";
  spec.bones = std::move(bones);
  spec.start = start;
  spec.end = end;
  spec.priority = priority;
  spec.weight.value = weight;
  spec.params = ParamSet::defaults(*registry.find_mcm("pose").descriptor);
  spec.params.find("euler_deg")->numbers = {degrees.x, degrees.y, degrees.z};
  return spec;
}

// A task of the test plugin follow_underlying (tests/plugins/libs/follow_underlying.cpp, in
// test_plugin_dir()): it tracks its underlying pose and writes it turned by `add_deg` about X.
inline TaskSpec follow_task(const PluginRegistry& registry, std::string id,
                            std::vector<std::string> bones, live_priority priority,
                            double add_deg = 0.0) {
  TaskSpec spec;
  spec.id = std::move(id);
  spec.mcm = "follow_underlying";
  spec.bones = std::move(bones);
  spec.priority = priority;
  spec.params = ParamSet::defaults(*registry.find_mcm("follow_underlying").descriptor);
  spec.params.find("add_deg")->number = add_deg;
  return spec;
}

}  // namespace live::test

#endif  // LIVE_TESTS_LIVE_TEST_HPP
