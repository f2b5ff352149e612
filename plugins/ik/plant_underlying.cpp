#include "plant_underlying.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

BoneWorld world_of(const live_mat4& m) {
  const glm::dmat3 r(m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]);
  return BoneWorld{glm::dvec3(m.m[12], m.m[13], m.m[14]), glm::normalize(glm::quat_cast(r))};
}

}  // namespace

UnderlyingPose::UnderlyingPose(const sdk::Host& host, std::string task_id, uint32_t character,
                               const live_skeleton& skeleton, std::vector<uint32_t> bones,
                               std::vector<uint32_t> wanted)
    : host_(host),
      task_id_(std::move(task_id)),
      character_(character),
      skeleton_(skeleton),
      bones_(std::move(bones)),
      wanted_(std::move(wanted)) {
  rotations_.assign(bones_.size(), glm::dquat(1, 0, 0, 0));
  wanted_world_.assign(wanted_.size(), BoneWorld{});
  const live_host* c_host = host_.c_host();
  if (c_host != nullptr && c_host->get_extension != nullptr) {
    extension_ = static_cast<const live_host_underlying_pose*>(
        c_host->get_extension(c_host, LIVE_HOST_UNDERLYING_POSE_ID));
  }
}

bool UnderlyingPose::track() {
  tracking_ = extension_ != nullptr && extension_->track != nullptr &&
              extension_->get_pose != nullptr &&
              extension_->track(host_.c_host(), task_id_.c_str()) == LIVE_OK;
  return tracking_;
}

void UnderlyingPose::read() {
  live_pose_snapshot pose{};
  bool got = tracking_ && extension_->get_pose(host_.c_host(), task_id_.c_str(), &pose) == LIVE_OK;
  if (!got) got = host_.previous_pose(character_, pose);
  if (!got || pose.bone_count != skeleton_.bone_count || pose.local_rotations == nullptr) return;
  for (size_t k = 0; k < bones_.size(); ++k) {
    const live_quat& q = pose.local_rotations[bones_[k]];
    const glm::dquat r(q.w, q.x, q.y, q.z);
    const double n = glm::length(r);
    rotations_[k] = n > 1e-9 && std::isfinite(n) ? r / n : glm::dquat(1, 0, 0, 0);
  }
  root_ = glm::dvec3(pose.root_translation.x, pose.root_translation.y, pose.root_translation.z);
  if (pose.world_matrices == nullptr) return;
  for (size_t w = 0; w < wanted_.size(); ++w)
    wanted_world_[w] = world_of(pose.world_matrices[wanted_[w]]);
}

BoneWorld UnderlyingPose::world(uint32_t bone) const {
  for (size_t w = 0; w < wanted_.size(); ++w)
    if (wanted_[w] == bone) return wanted_world_[w];
  return BoneWorld{};
}

}  // namespace live::ik
