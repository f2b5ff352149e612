#include "playback_root.hpp"

#include <algorithm>

namespace live::playback {

namespace {

constexpr float kPi = 3.14159265358979323846f;

}  // namespace

float yaw_of(const glm::quat& q) {
  // The twist about +Y keeps the quaternion's w and y; its angle is 2 atan2(y, w), taken on the
  // side w >= 0 so that it falls in (-pi, pi]. A half turn about a horizontal axis has no twist.
  float y = q.y, w = q.w;
  if (w < 0.0f) {
    y = -y;
    w = -w;
  }
  if (y * y + w * w < 1e-12f) return 0.0f;
  return 2.0f * std::atan2(y, w);
}

glm::quat with_yaw(const glm::quat& q, float yaw) {
  const glm::quat tilt = glm::conjugate(yaw_rotation(yaw_of(q))) * q;
  return glm::normalize(yaw_rotation(yaw) * tilt);
}

float angle_difference(float a, float b) {
  float d = std::remainder(a - b, 2.0f * kPi);
  if (d <= -kPi) d += 2.0f * kPi;
  return d;
}

InPlaceRoot::Result InPlaceRoot::step(const Frame& frame) {
  const float clip_yaw = yaw_of(frame.clip_rotation);
  const float heading_before = yaw_of(frame.previous_rotation);
  Result result;
  result.translation = frame.previous_translation;
  float heading = heading_before;
  if (frame.continues) {
    heading = heading_before + angle_difference(clip_yaw, last_yaw_);
    if (frame.clip_position != nullptr) {
      // The clip's horizontal step since the last frame, from the clip's heading then onto the
      // character's heading then.
      glm::vec3 step = *frame.clip_position - last_position_;
      step.y = 0.0f;
      const glm::vec3 turned = yaw_rotation(angle_difference(heading_before, last_yaw_)) * step;
      result.translation.x += turned.x;
      result.translation.z += turned.z;
    }
  }
  if (frame.clip_position != nullptr) {
    result.translation.y = frame.clip_position->y;
    last_position_ = *frame.clip_position;
  }
  result.rotation = with_yaw(frame.clip_rotation, angle_difference(heading, 0.0f));
  last_yaw_ = clip_yaw;
  return result;
}

float RootWarp::share(double clip_time) const {
  if (!(std::abs(to - from) > 1e-9)) return 1.0f;
  const float x = static_cast<float>(std::clamp((clip_time - from) / (to - from), 0.0, 1.0));
  return x * x * (3.0f - 2.0f * x);
}

glm::quat RootWarp::rotation(const glm::quat& root, double clip_time) const {
  return glm::normalize(yaw_rotation(share(clip_time) * yaw) * root);
}

glm::vec3 RootWarp::translation(const glm::vec3& root, double clip_time) const {
  return root + share(clip_time) * offset;
}

}  // namespace live::playback
