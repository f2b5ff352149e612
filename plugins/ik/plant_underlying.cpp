#include "plant_underlying.hpp"

#include <algorithm>
#include <cmath>

namespace live::ik {

namespace {

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

glm::dvec3 to_dvec3(const live_vec3& v) {
  return glm::dvec3(v.x, v.y, v.z);
}

BoneWorld world_of(const live_mat4& m) {
  const glm::dmat3 r(m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]);
  return BoneWorld{glm::dvec3(m.m[12], m.m[13], m.m[14]), glm::normalize(glm::quat_cast(r))};
}

// `before`'s motion to `now`, carried `k` times further on.
BoneWorld carried(const BoneWorld& before, const BoneWorld& now, double k) {
  BoneWorld next;
  next.position = now.position + k * (now.position - before.position);
  glm::dquat turn = glm::normalize(now.rotation * glm::conjugate(before.rotation));
  if (turn.w < 0.0) turn = -turn;
  const double angle = 2.0 * std::acos(std::min(1.0, turn.w));
  const glm::dvec3 axis(turn.x, turn.y, turn.z);
  const double length = glm::length(axis);
  next.rotation = length > 1e-12
                      ? glm::normalize(glm::angleAxis(k * angle, axis / length) * now.rotation)
                      : now.rotation;
  return next;
}

}  // namespace

UnderlyingPose::UnderlyingPose(const sdk::Host& host, std::string task_id, uint32_t character,
                               const live_skeleton& skeleton, std::vector<uint32_t> bones,
                               const std::vector<uint32_t>& wanted)
    : host_(host),
      task_id_(std::move(task_id)),
      character_(character),
      skeleton_(skeleton),
      bones_(std::move(bones)) {
  drives_root_ = !bones_.empty() && bones_.front() == 0;
  raw_.assign(bones_.size(), live_quat{0, 0, 0, 1});
  rotations_.assign(bones_.size(), glm::dquat(1, 0, 0, 0));
  auto slot = [&](uint32_t bone) -> int32_t {
    for (size_t k = 0; k < bones_.size(); ++k)
      if (bones_[k] == bone) return static_cast<int32_t>(k);
    return -1;
  };
  for (uint32_t bone : wanted) {
    Route route;
    route.bone = bone;
    int32_t b = static_cast<int32_t>(bone);
    while (b >= 0 && slot(static_cast<uint32_t>(b)) >= 0) {
      route.path.push_back(static_cast<uint32_t>(slot(static_cast<uint32_t>(b))));
      b = skeleton_.parents[b];
    }
    std::reverse(route.path.begin(), route.path.end());
    route.anchor = b;
    if (b >= 0 && std::find(anchors_.begin(), anchors_.end(), b) == anchors_.end())
      anchors_.push_back(b);
    routes_.push_back(std::move(route));
  }
  anchor_now_.assign(anchors_.size(), BoneWorld{});
  anchor_before_.assign(anchors_.size(), BoneWorld{});
  const live_host* c_host = host_.c_host();
  if (c_host != nullptr && c_host->get_extension != nullptr) {
    extension_ = static_cast<const live_host_underlying_pose*>(
        c_host->get_extension(c_host, LIVE_HOST_UNDERLYING_POSE_ID));
  }
}

bool UnderlyingPose::track() {
  tracking_ = extension_ != nullptr && extension_->track != nullptr && extension_->get != nullptr &&
              extension_->track(host_.c_host(), task_id_.c_str()) == LIVE_OK;
  return tracking_;
}

void UnderlyingPose::read(double time) {
  live_pose_snapshot snapshot{};
  const bool has_pose =
      host_.previous_pose(character_, snapshot) && snapshot.bone_count == skeleton_.bone_count;
  live_vec3 root{0, 0, 0};
  bool got = false;
  if (tracking_) {
    got = extension_->get(host_.c_host(), task_id_.c_str(), raw_.data(),
                          static_cast<uint32_t>(raw_.size()),
                          drives_root_ ? &root : nullptr) == LIVE_OK;
  }
  if (!got && has_pose && snapshot.local_rotations != nullptr) {
    for (size_t k = 0; k < bones_.size(); ++k)
      raw_[k] = snapshot.local_rotations[bones_[k]];
  }
  if ((!got || !drives_root_) && has_pose) root = snapshot.root_translation;
  for (size_t k = 0; k < raw_.size(); ++k) {
    const glm::dquat q = to_dquat(raw_[k]);
    const double n = glm::length(q);
    rotations_[k] = n > 1e-9 && std::isfinite(n) ? q / n : glm::dquat(1, 0, 0, 0);
  }
  root_ = to_dvec3(root);

  // The anchors as the host last blended them, one frame old.
  if (has_pose && snapshot.world_matrices != nullptr) {
    std::swap(anchor_before_, anchor_now_);
    for (size_t a = 0; a < anchors_.size(); ++a)
      anchor_now_[a] = world_of(snapshot.world_matrices[anchors_[a]]);
    time_before_ = time_now_;
    time_now_ = time_;  // the time of the frame that pose was blended at
    history_ = std::min(history_ + 1, 2);
  }
  time_ = time;
}

BoneWorld UnderlyingPose::anchor_world(int32_t anchor) const {
  if (anchor < 0) return BoneWorld{};
  size_t a = 0;
  while (a < anchors_.size() && anchors_[a] != anchor)
    ++a;
  if (a == anchors_.size() || history_ == 0) return BoneWorld{};
  if (history_ < 2 || !(time_now_ > time_before_)) return anchor_now_[a];
  const double k = std::clamp((time_ - time_now_) / (time_now_ - time_before_), 0.0, 2.0);
  return carried(anchor_before_[a], anchor_now_[a], k);
}

BoneWorld UnderlyingPose::world(uint32_t bone) const {
  const Route* route = nullptr;
  for (const Route& r : routes_)
    if (r.bone == bone) route = &r;
  if (route == nullptr) return BoneWorld{};
  BoneWorld world = anchor_world(route->anchor);
  for (uint32_t slot : route->path) {
    const uint32_t b = bones_[slot];
    if (skeleton_.parents[b] < 0) {
      world.position = root_;
    } else {
      const live_vec3& offset = skeleton_.rest_offsets[b];
      world.position += world.rotation * to_dvec3(offset);
    }
    world.rotation = glm::normalize(world.rotation * rotations_[slot]);
  }
  return world;
}

}  // namespace live::ik
