// The playback MCM's runtime: sampling a clip of the character's library (as the SDK shows it,
// live_clip_view) into the local rotations of a task's bones, with cyclic wrapping, entry at the
// closest frame, an init-time transition and root motion. A static library of the plugin, so that
// the tests and the benchmark drive it directly; it uses the SDK's C types and GLM only.
//
// Time. The task's clip time is `u = base + speed * task_time`, unwrapped: `base` is `offset`, or
// the frame chosen by `entry: closest`. A one-shot clip samples u as it is (a track holds its
// first value before its first key and its last after its last key, as glTF says). A cyclic clip
// wraps u over its key span [start, end]:
//   - when the clip's last pose repeats its first (a duplicated closing frame), the period is
//     end - start and the wrap goes from the last key straight to the second;
//   - otherwise the period is end - start + h, h one frame interval (1 / frame_rate, or the mean
//     key spacing), and during that extra interval every track interpolates from its last value
//     to its first (slerp, lerp), so the cycle closes without a jump and without a stall.
// "Repeats" means the largest angle between a rotation track's first and last keys is at most
// half the largest angle of the tracks' last frame steps (or below 1e-4 rad): a duplicated frame
// leaves a gap far smaller than one frame of motion, a missing one about as large.
//
// Interpolation follows glTF 2.0 appendix C: STEP holds a key until the next; LINEAR lerps vectors
// and slerps rotations along the shortest arc; CUBICSPLINE is the cubic Hermite spline of
// (in-tangent, value, out-tangent) keys with the tangents scaled by the key interval, rotations
// normalised afterwards.
//
// Cost. Each track keeps a cursor on its current key interval, so forward playback finds keys in
// amortised constant time (a few steps forward; a binary search after a jump or a wrap), and the
// interval's slerp angle is computed once when the cursor enters it. sample() allocates nothing.
#ifndef LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP
#define LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP

#include <live/character.h>
#include <live/skeleton.h>

#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace live::playback {

// Shortest-arc slerp, accurate to a few 1e-7 rad; the polynomial sine keeps it cheap.
glm::quat slerp(const glm::quat& a, const glm::quat& b, float t);

// The angle of the rotation between two unit quaternions, radians in [0, pi].
float angle_between(const glm::quat& a, const glm::quat& b);

// One track's cursor and the cached interval it points into.
struct TrackCursor {
  uint32_t interval = UINT32_MAX;  // key interval [i, i + 1]; UINT32_MAX before any search
  // LINEAR rotations: the interval's end key turned onto the shortest arc, and its angle.
  glm::quat end_aligned{1.0f, 0.0f, 0.0f, 0.0f};
  float angle = 0.0f;
  float inverse_sin = 0.0f;
};

// Samples one track at `time` (seconds, the clip's own time). Rotations come back normalised.
glm::quat sample_rotation(const live_track_view& track, float time, TrackCursor& cursor);
glm::vec3 sample_translation(const live_track_view& track, float time, TrackCursor& cursor);
// The first and last values of a track (the middle tuple of a CUBICSPLINE key).
glm::quat first_rotation(const live_track_view& track);
glm::quat last_rotation(const live_track_view& track);
glm::vec3 first_translation(const live_track_view& track);
glm::vec3 last_translation(const live_track_view& track);

struct PlayerSettings {
  const live_clip_view* clip = nullptr;
  const live_skeleton* skeleton = nullptr;
  const uint32_t* bones = nullptr;  // the task's bones, skeleton indices ascending
  uint32_t bone_count = 0;
  bool cyclic = false;
  double speed = 1.0;   // not 0; negative plays backwards
  double offset = 0.0;  // seconds of clip time at task time 0
};

// Where a cyclic clip time falls: its cycle, and the time within the cycle's key span.
struct Phase {
  double cycle = 0.0;     // floor((u - start) / period), 0 for a one-shot clip
  float time = 0.0f;      // in [start, end] while on keys
  float closing = -1.0f;  // in [0, 1) inside the closing interval of an open cycle, else < 0
};

class ClipPlayer {
 public:
  // Binds the clip's tracks to the task's bones (a rotation track per bone; the root's
  // translation track when the task drives bone 0). Allocates every buffer sample() uses.
  explicit ClipPlayer(const PlayerSettings& settings);

  uint32_t bone_count() const { return bone_count_; }
  bool cyclic() const { return cyclic_; }  // false for a clip with nothing to loop over
  float start() const { return start_; }
  float end() const { return end_; }
  double period() const { return period_; }
  bool closed() const { return closed_; }      // the last pose repeats the first
  float frame_interval() const { return h_; }  // h above
  // Names of the clip's bones that match none of the character's, each once, in clip order.
  const std::vector<std::string>& unmatched_bones() const { return unmatched_; }

  // The unwrapped clip time at a task time.
  double clip_time(double task_time) const { return base_ + speed_ * task_time; }
  void set_base(double base) { base_ = base; }
  double base() const { return base_; }
  Phase phase(double clip_time) const;

  // The clip's pose of the task's bones at an unwrapped clip time: `rotations[i]` for bones[i]
  // (the rest rotation where the clip has no rotation track). No allocation.
  void sample(double clip_time, glm::quat* rotations);

  // The root's translation track in the clip, continued across cycles: within a cycle the track
  // (and the closing interval's lerp), plus the per-cycle horizontal displacement for every
  // cycle. Zero when the clip has no translation track on bone 0.
  bool has_root_translation() const { return root_track_ != nullptr; }
  glm::vec3 root_position(double clip_time);
  // The horizontal displacement of one cycle (of the whole clip when one-shot).
  glm::vec3 cycle_displacement() const { return displacement_; }

  // The start of the clip frame (at frame_interval() spacing within the key span, the closing
  // duplicate left out) whose pose over the task's bones is closest to `pose` (sum of squared
  // rotation angles). `root_yaw` turns the clip's root rotation as root motion will. Returns the
  // frame's index; `*time` is its clip time.
  uint32_t closest_frame(const glm::quat* pose, const glm::quat& root_yaw, double* time);
  uint32_t frame_count() const { return frame_count_; }
  double frame_time(uint32_t frame) const { return start_ + frame * static_cast<double>(h_); }

 private:
  struct Binding {
    const live_track_view* track = nullptr;  // null: the bone keeps its rest rotation
    glm::quat rest{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat first{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat last{1.0f, 0.0f, 0.0f, 0.0f};
    TrackCursor cursor;
  };

  uint32_t bone_count_ = 0;
  bool drives_root_ = false;
  bool cyclic_ = false;
  double speed_ = 1.0;
  double base_ = 0.0;
  float start_ = 0.0f, end_ = 0.0f, h_ = 0.0f;
  double period_ = 0.0;
  bool closed_ = true;
  std::vector<Binding> bindings_;  // [bone_count]
  const live_track_view* root_track_ = nullptr;
  TrackCursor root_cursor_;
  glm::vec3 root_first_{0.0f}, root_last_{0.0f};
  glm::vec3 displacement_{0.0f};
  uint32_t frame_count_ = 1;
  std::vector<glm::quat> scratch_;  // [bone_count], for closest_frame
  std::vector<std::string> unmatched_;
};

// The smooth ramp of the init-time transition: 0 at 0, 1 at 1, zero slope at both ends.
inline float smooth_ramp(float x) {
  x = x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
  return x * x * (3.0f - 2.0f * x);
}

// The rotation about +Y by `angle` radians.
inline glm::quat yaw_rotation(float angle) {
  return glm::quat(std::cos(0.5f * angle), 0.0f, std::sin(0.5f * angle), 0.0f);
}

// The yaw that turns a horizontal travel direction onto a heading (radians about +Y, 0 = +Z,
// pi/2 = +X). A travel shorter than 1e-6 is taken as +Z.
float heading_yaw(const glm::vec3& travel, float heading);

}  // namespace live::playback

#endif  // LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP
