// What the locomotion tests share: a session on ACCAD's Male1 skeleton (standing in a captured
// stand, then a locomotion task to a goal) and the figures a walk is judged by.
#ifndef LIVE_TESTS_LOCOMOTION_LOCOMOTION_TEST_HPP
#define LIVE_TESTS_LOCOMOTION_LOCOMOTION_TEST_HPP

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include "live/host/session.hpp"

namespace live::test {

// The walk's task starts here, once the stand has settled; it may take this long at most.
constexpr double kWalkStart = 1.0;
constexpr double kWalkBound = 25.0;
constexpr double kWalkFadeOut = 0.4;

// The scene of tests/data/locomotion, its session and tasks: a stand under a locomotion task.
struct WalkSession {
  std::unique_ptr<PluginRegistry> plugins;
  std::unique_ptr<Session> session;
  std::vector<std::string> log;
};

// Where the character stands and faces once the stand has played to kWalkStart.
struct Standing {
  glm::vec2 position{0.0f};
  float yaw = 0.0f;
};

// The session without the walk, stepped to just before kWalkStart.
WalkSession stand_session(Standing& standing);

// The locomotion task's spec with the ACCAD clips, to a point.
TaskSpec walk_spec(const PluginRegistry& plugins, const glm::vec2& goal);

// What a walk did, from its poses.
struct WalkFigures {
  bool arrived = false;
  double arrival_time = 0.0;  // when the task reported it had arrived
  double ended_time = 0.0;    // when it reached KILL
  float stop_error = 0.0f;    // the hips' horizontal distance to the goal at arrival, m
  float facing = 0.0f;        // the facing at arrival (the up-legs' axis), rad
  uint32_t contacts = 0;
  float median_slide = 0.0f, worst_slide = 0.0f;  // m, per contact, up to the arrival
  float max_angular_speed = 0.0f;                 // rad/s, any bone, the whole run
  uint32_t tpose_frames = 0;  // both hands within 8 cm of their shoulders' height
  double metric_stop_error = -1.0, metric_facing_error = -1.0;
};

// Walks to `goal` (with `adjust` applied to the task's spec first, when given).
WalkFigures walk_to(const glm::vec2& goal, Standing* standing = nullptr,
                    const std::function<void(TaskSpec&)>& adjust = {});

}  // namespace live::test

#endif  // LIVE_TESTS_LOCOMOTION_LOCOMOTION_TEST_HPP
