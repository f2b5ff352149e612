// The playback MCM's root modes, beside the clip's own root motion (ClipPlayer::root_position):
//
//   in place  the clip's root motion as deltas on the root as the blend left it last frame: its
//             translation moves by the clip's horizontal steps turned onto the character's
//             heading, its heading (the root rotation's twist about +Y) turns by the clip's yaw
//             steps, and its height and tilt are the clip's (the clip's root rotation with its
//             yaw replaced, the clip's root height). An idle that runs under everything then
//             sways wherever the character stands and faces, and gives the root back where it
//             found it over a closed cycle;
//   warp      a root goal reached at the clip's end: the difference between where the clip's
//             own root motion ends (position and heading) and the goal is spread over the clip
//             by a smooth ramp, so that a sit clip lowers the hips onto a seat of any height.
//
// Plain inputs and outputs, no allocation, no SDK call: the MCM reads the pose and the clip and
// hands them in.
#ifndef LIVE_PLUGINS_PLAYBACK_PLAYBACK_ROOT_HPP
#define LIVE_PLUGINS_PLAYBACK_PLAYBACK_ROOT_HPP

#include <cmath>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace live::playback {

// The heading of a rotation: the angle, radians in (-pi, pi], of its twist about +Y (q = twist *
// tilt, the tilt's axis horizontal). 0 for a rotation with no yaw; for a root that stands up it is
// the direction it faces, 0 towards +Z, pi/2 towards +X.
float yaw_of(const glm::quat& q);

// The rotation about +Y by `angle` radians.
inline glm::quat yaw_rotation(float angle) {
  return glm::quat(std::cos(0.5f * angle), 0.0f, std::sin(0.5f * angle), 0.0f);
}

// `q` with its heading replaced by `yaw`: yaw_rotation(yaw) * q's tilt.
glm::quat with_yaw(const glm::quat& q, float yaw);

// The difference a - b of two angles, wrapped into (-pi, pi].
float angle_difference(float a, float b);

// The in-place root of one task, frame after frame.
class InPlaceRoot {
 public:
  struct Frame {
    glm::quat clip_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // the clip's root rotation at this frame
    const glm::vec3* clip_position = nullptr;  // its root position, or null (no translation track)
    glm::quat previous_rotation{1.0f, 0.0f, 0.0f, 0.0f};  // the root as the blend left it
    glm::vec3 previous_translation{0.0f};
    // False on the task's first frame and after frames it was not evaluated (STANDBY): no step
    // is taken from a clip frame that was not shown.
    bool continues = false;
  };
  struct Result {
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 translation{0.0f};
  };

  Result step(const Frame& frame);

 private:
  float last_yaw_ = 0.0f;          // the clip's heading at the last frame
  glm::vec3 last_position_{0.0f};  // the clip's root position at the last frame
};

// A root goal spread over a clip (see the top).
struct RootWarp {
  glm::vec3 offset{0.0f};  // goal - the clip's own end position, world axes
  float yaw = 0.0f;        // goal heading - the clip's own end heading, radians (wrapped)
  double from = 0.0;       // the clip time where the spreading starts (the task's start)
  double to = 0.0;         // the clip time of the clip's end

  // How much of the difference is applied at `clip_time`: a smoothstep from 0 at `from` to 1 at
  // `to` and after (1 throughout when they coincide).
  float share(double clip_time) const;
  // The root rotation and translation of the clip's own root motion, warped.
  glm::quat rotation(const glm::quat& root, double clip_time) const;
  glm::vec3 translation(const glm::vec3& root, double clip_time) const;
};

}  // namespace live::playback

#endif  // LIVE_PLUGINS_PLAYBACK_PLAYBACK_ROOT_HPP
