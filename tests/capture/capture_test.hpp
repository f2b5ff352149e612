// What the capture tests share: a session of the built-in humanoid with the real plugins, capture
// tasks over the replay files of data/, the log kept, and rotations compared in degrees.
#ifndef LIVE_TESTS_CAPTURE_CAPTURE_TEST_HPP
#define LIVE_TESTS_CAPTURE_CAPTURE_TEST_HPP

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live::test::capture {

inline constexpr double kPi = 3.14159265358979323846;

inline std::string data_file(const std::string& name) {
  return std::string(LIVE_CAPTURE_DATA_DIR) + "/" + name;
}

inline glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

inline glm::dquat about(double degrees, glm::dvec3 axis) {
  return glm::angleAxis(degrees * kPi / 180.0, glm::normalize(axis));
}

// The angle between two rotations, in degrees (either sign of a quaternion).
inline double degrees_between(const glm::dquat& a, const glm::dquat& b) {
  const glm::dquat r = glm::conjugate(a) * b;
  return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::fabs(r.w)) * 180.0 / kPi;
}

struct LogLine {
  live_log_level level;
  std::string text;
};

class CaptureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("capture").descriptor, nullptr) << "capture.so was not loaded";
  }

  Session& start(double fps = 30.0, Scene scene = default_scene()) {
    SessionSettings settings;
    settings.fps = fps;
    session_ = std::make_unique<Session>(std::move(scene), plugins_, settings,
                                         [this](live_log_level level, const std::string& text) {
                                           log_.push_back({level, text});
                                         });
    return *session_;
  }

  // A capture task with the declared defaults, replaying `replay` (a file of data/, or "").
  TaskSpec capture_task(std::string id, std::vector<std::string> bones, double start, double end,
                        const std::string& replay) const {
    TaskSpec spec;
    spec.id = std::move(id);
    spec.mcm = "capture";
    spec.bones = std::move(bones);
    spec.start = start;
    spec.end = end;
    spec.priority = LIVE_PRIORITY_HIGH;
    spec.params = ParamSet::defaults(*plugins_.find_mcm("capture").descriptor);
    if (!replay.empty()) spec.params.find("replay")->text = data_file(replay);
    return spec;
  }

  void add(const TaskSpec& spec) {
    auto added = session_->add_task(spec);
    ASSERT_TRUE(added) << added.error().where << ": " << added.error().message;
  }

  // Steps until `time` (inclusive), calling `each` after every frame.
  template <class Each>
  void run_until(double time, Each&& each) {
    while (session_->frames_computed() == 0 || session_->time() + 1e-9 < time) {
      session_->step();
      each();
    }
  }
  void run_until(double time) {
    run_until(time, [] {});
  }

  uint32_t bone(const char* name) const {
    return *session_->scene().characters[0].skeleton->find_bone(name);
  }
  glm::dquat rotation(const char* name) const {
    return to_dquat(session_->scheduler(0).pose().local_rotations[bone(name)]);
  }
  glm::dquat rest(const char* name) const {
    return to_dquat(session_->scene().characters[0].skeleton->c_view().rest_rotations[bone(name)]);
  }
  glm::dvec3 root() const {
    const live_vec3 p = session_->scheduler(0).pose().snapshot().root_translation;
    return glm::dvec3(p.x, p.y, p.z);
  }
  glm::dvec3 rest_root() const {
    const glm::vec3 p = session_->scene().characters[0].rest_root_translation;
    return glm::dvec3(p.x, p.y, p.z);
  }

  // How many log lines of this level contain every one of `parts`.
  size_t logged(live_log_level level, std::vector<std::string> parts) const {
    size_t count = 0;
    for (const LogLine& line : log_) {
      if (line.level != level) continue;
      bool all = true;
      for (const std::string& part : parts)
        all = all && line.text.find(part) != std::string::npos;
      if (all) ++count;
    }
    return count;
  }
  std::string log_text() const {
    std::string text;
    for (const LogLine& line : log_)
      text += std::to_string(line.level) + " " + line.text + "\n";
    return text;
  }

  PluginRegistry plugins_;
  std::vector<LogLine> log_;  // before the session, which logs while it is destroyed
  std::unique_ptr<Session> session_;
};

}  // namespace live::test::capture

#endif  // LIVE_TESTS_CAPTURE_CAPTURE_TEST_HPP
