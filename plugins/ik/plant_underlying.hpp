// The motion under a plant task, read from the host: the local rotations of the task's bones as
// every other task blends them this frame, and where a few bones above the legs (the hips' joints'
// parents) are in that pose.
//
// This is the one place that knows how the host serves it: live.host.underlying-pose/2, the
// same frame's blend with its world matrices (get_pose), so a leg hangs where the hips are this
// frame. Without the extension (or when the host refuses to track the task) the previous frame's
// blended pose stands in.
#ifndef LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP
#define LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP

#include <live/underlying.h>
#include <live/cpp/plugin.hpp>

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
                 std::vector<uint32_t> wanted);

  // Asks the host to blend the other tasks under this one (from start_task). False when it cannot:
  // the previous frame's blended pose then stands in.
  bool track();
  bool tracking() const { return tracking_; }

  // Reads this frame's pose (from evaluate()); then rotation(), root() and world() give it.
  // Allocates nothing.
  void read();
  // The local rotation of the task's k-th bone.
  const glm::dquat& rotation(size_t k) const { return rotations_[k]; }
  const glm::dvec3& root() const { return root_; }
  // The world transform of wanted bone `bone` (one of those given to the constructor).
  BoneWorld world(uint32_t bone) const;

 private:
  sdk::Host host_;
  std::string task_id_;
  uint32_t character_ = 0;
  const live_skeleton& skeleton_;
  std::vector<uint32_t> bones_;
  std::vector<uint32_t> wanted_;
  const live_host_underlying_pose* extension_ = nullptr;
  bool tracking_ = false;

  std::vector<glm::dquat> rotations_;
  glm::dvec3 root_{0.0};
  std::vector<BoneWorld> wanted_world_;  // [wanted_]
};

}  // namespace live::ik

#endif  // LIVE_PLUGINS_IK_PLANT_UNDERLYING_HPP
