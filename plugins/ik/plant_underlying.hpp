// The motion under a plant task, read from the host: the local rotations of the task's bones as
// every other task blends them, and where a few bones above the legs (the hips) are this frame.
//
// This is the one place that knows how the host serves it. With live.host.underlying-pose/1 the
// blend is the previous frame's; the bones the task does not hold (the hips, when the task is on
// the legs) are taken from the host's last two blended poses and carried one frame forward, so
// that a leg hangs where the hips will be this frame, within their acceleration times dt^2. A host
// that serves the current frame's blend with world matrices (underlying-pose/2) will only change
// this file. Without the extension (or when the host refuses to track the task) the previous
// frame's blended pose stands in.
#ifndef LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP
#define LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP

#include <live/underlying.h>
#include <live/cpp/plugin.hpp>

#include <limits>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace live::ik {

struct BoneWorld {
  glm::dvec3 position{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
};

class UnderlyingPose {
 public:
  // `bones` are the task's (live_task_info::bones order); `wanted` the bones whose world
  // transforms world() will give. Allocates here, never after.
  UnderlyingPose(const sdk::Host& host, std::string task_id, uint32_t character,
                 const live_skeleton& skeleton, std::vector<uint32_t> bones,
                 const std::vector<uint32_t>& wanted);

  // Asks the host to blend the other tasks under this one (from start_task). False when it cannot:
  // the previous frame's blended pose then stands in.
  bool track();
  bool tracking() const { return tracking_; }

  // Reads this frame's pose; then rotation(), root() and world() give it. Allocates nothing.
  void read(double time);
  // The local rotation of the task's k-th bone.
  const glm::dquat& rotation(size_t k) const { return rotations_[k]; }
  const glm::dvec3& root() const { return root_; }
  // The world transform of wanted bone `bone` (one of those given to the constructor).
  BoneWorld world(uint32_t bone) const;

  // Forgets the poses seen so far (after a standby, or a clock that went back).
  void reset() {
    history_ = 0;
    time_ = kUnknownTime;
  }

 private:
  // How a wanted bone's world transform is found: from `anchor` (a bone the task does not hold,
  // carried forward from the host's blended poses; -1 for the root translation), down through
  // `path` (task bones, top down: slots in the task's bones).
  struct Route {
    uint32_t bone = 0;
    int32_t anchor = -1;
    std::vector<uint32_t> path;
  };

  BoneWorld anchor_world(int32_t anchor) const;

  sdk::Host host_;
  std::string task_id_;
  uint32_t character_ = 0;
  const live_skeleton& skeleton_;
  std::vector<uint32_t> bones_;
  bool drives_root_ = false;
  const live_host_underlying_pose* extension_ = nullptr;
  bool tracking_ = false;

  std::vector<live_quat> raw_;
  std::vector<glm::dquat> rotations_;
  glm::dvec3 root_{0.0};
  std::vector<Route> routes_;
  // The anchors' world transforms in the host's last two blended poses, and when.
  std::vector<int32_t> anchors_;
  std::vector<BoneWorld> anchor_now_, anchor_before_;
  // NaN until known: a pose whose time is unknown is not carried forward.
  static constexpr double kUnknownTime = std::numeric_limits<double>::quiet_NaN();
  double time_now_ = kUnknownTime, time_before_ = kUnknownTime, time_ = kUnknownTime;
  int history_ = 0;  // how many of those two are known
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP
