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
// The LINEAR rotation tracks (nearly every track of a real clip) are sampled in a batch: tracks
// with the same key times share one cursor; the player keeps each track's current interval in
// arrays (its two keys, the end one on the shortest arc, and the slerp angle, taken from a table
// of the intervals' angles made when the player is), reloads them only when the group's time
// leaves the interval, and runs one branch-free loop over all the tracks that the compiler
// vectorises; the other tracks go through sample_rotation() one by one. Both give the same
// rotations to within 1e-6 rad: sample_per_bone() is the one-by-one path, kept as the reference.
//
// Sharing. What a group's keys give each interval (its two keys made unit and on one arc, the
// slerp angle and its scale) depends on the keys alone, so it is prepared once, when a player is
// made, into an immutable table that every player of the same keys shares: the tasks of one
// character and of every character that plays the clip (a process-wide cache, keyed by the keys'
// contents, holds each table while a player uses it). A frame then reads the interval's row of
// the table in place: nothing is reloaded when the time leaves an interval, and N characters
// playing a clip read one table instead of N copies. The rows are made by the same arithmetic as
// the per-player reload, so both give the same floats; a group whose table would exceed
// kSharedTableLimit rows x lanes keeps the per-player reload.
#ifndef LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP
#define LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP

#include <live/character.h>
#include <live/skeleton.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "playback_root.hpp"  // yaw_rotation()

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
  // Use the shared interval tables (see "Sharing" above); false keeps every group on the
  // per-player reload, the reference the tests compare the shared tables with.
  bool share_tables = true;
};

// A group's intervals prepared once (see "Sharing" above), [row][lane]: row 0 holds the first key
// (before and at its time), row k + 1 the interval [k, k + 1], row key_count the last key.
struct IntervalTable;

// Where a cyclic clip time falls: its cycle, and the time within the cycle's key span.
struct Phase {
  double cycle = 0.0;     // floor((u - start) / period), 0 for a one-shot clip
  float time = 0.0f;      // in [start, end] while on keys
  float closing = -1.0f;  // in [0, 1) inside the closing interval of an open cycle, else < 0
};

// A rotation key of the batched sampler, as a track stores it.
struct LaneKey {
  float x, y, z, w;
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
  // The same written straight into a pose view's rotations (the same floats).
  void sample(double clip_time, live_quat* rotations);
  // The same through sample_rotation() on every bone (no batch): the reference of sample().
  void sample_per_bone(double clip_time, glm::quat* rotations);
  // How many of the task's bones sample() runs in its batch (their tracks are LINEAR).
  uint32_t batched_count() const { return static_cast<uint32_t>(lanes_.binding.size()); }
  // How many of its batch groups read a shared table (the others reload per player).
  uint32_t shared_group_count() const;
  // The shared tables alive in this process (held by at least one player).
  static size_t shared_table_count();

  // The root's translation track in the clip, continued across cycles: within a cycle the track
  // (and the closing interval's lerp), plus the per-cycle horizontal displacement for every
  // cycle. Zero when the clip has no translation track on bone 0.
  bool has_root_translation() const { return root_track_ != nullptr; }
  glm::vec3 root_position(double clip_time);
  // The same without the travel of the cycles: a cyclic clip's root path less its per-cycle
  // displacement spread evenly over the cycle, so that it comes back to where it was at every
  // cycle (for a root that moves in place); root_position() for a one-shot clip.
  glm::vec3 periodic_root_position(double clip_time);
  // The horizontal displacement of one cycle (of the whole clip when one-shot).
  glm::vec3 cycle_displacement() const { return displacement_; }

  // The start of the clip frame (at frame_interval() spacing within the key span, the closing
  // duplicate left out) whose pose over the task's bones is closest to `pose` (sum of squared
  // rotation angles). `root_yaw` turns the clip's root rotation as root motion will; with
  // `keep_pose_heading`, the clip's root rotation takes the pose's heading instead (a root moved
  // in place). Returns the frame's index; `*time` is its clip time.
  uint32_t closest_frame(const glm::quat* pose, const glm::quat& root_yaw, double* time,
                         bool keep_pose_heading = false);
  uint32_t frame_count() const { return frame_count_; }
  double frame_time(uint32_t frame) const { return start_ + frame * static_cast<double>(h_); }

 private:
  struct Binding {
    const live_track_view* track = nullptr;  // null: the bone keeps its rest rotation
    glm::quat rest{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat first{1.0f, 0.0f, 0.0f, 0.0f};
    glm::quat last{1.0f, 0.0f, 0.0f, 0.0f};
    TrackCursor cursor;
    bool batched = false;  // sampled by the batch (lanes_), not by sample_rotation()
  };

  // The batch, one entry (lane) per LINEAR rotation track of at least two keys, in arrays over
  // which the sampling loop runs four tracks at a time. Tracks with the same key times
  // (all of them in a BVH clip, most in a glTF one) form a group, whose lanes are contiguous and
  // share one cursor: the group finds its key interval once per frame, and reloads its lanes'
  // keys only when the interval changes (the angles of a group's intervals are computed once,
  // when the player is made, if they take at most kAngleTableLimit floats). Lane j holds the
  // interval's keys made unit, a and b (turned onto a's side), and the slerp angle between
  // them; the rotation is the slerp from a to b at the group's s = (time - t0) * inverse_dt. Before
  // the first key and after the last, a = b = that key and inverse_dt = 0. A group's keys hold
  // while lo <= time < hi.
  struct Group {
    uint32_t begin = 0, end = 0;  // its lanes
    // The task bone of its first lane when its lanes' bones are consecutive (the rotations are
    // then written straight into place), else UINT32_MAX (they are scattered).
    uint32_t first_binding = UINT32_MAX;
    const live_track_view* track = nullptr;  // one of its tracks: they share the times
    TrackCursor cursor;                      // only its interval is used
    float lo = 1.0f, hi = 0.0f;              // an empty range: loaded on the first sample
    float t0 = 0.0f, inverse_dt = 0.0f;
    // Where its intervals' angles start in Lanes::angles ([interval][lane], negative when the
    // interval's end key is to be negated onto the shortest arc), or UINT32_MAX when they are
    // computed as the group reaches each interval.
    uint32_t angles = UINT32_MAX;
    bool unit_keys = false;  // every key of its tracks is unit already: none is normalised
    // The shared table of its intervals, or null when it reloads its lanes itself; `row` is the
    // table's row at the current time.
    std::shared_ptr<const IntervalTable> table;
    uint32_t row = 0;
  };
  using Key = LaneKey;
  struct Lanes {
    void resize(size_t count);
    std::vector<Group> groups;         // first: the one vector a shared-table sample reads
    std::vector<uint32_t> binding;     // the binding (task bone) each lane samples
    std::vector<const float*> values;  // its track's values
    // Quaternions whole rather than split by component, so that reloading one is two copies
    // (the loops over them still vectorise, deinterleaving four at a time).
    std::vector<Key> a, b;
    std::vector<float> angle;
    std::vector<float> scale;   // 1 / sine_ratio(angle), see key_scales()
    std::vector<float> angles;  // the groups' interval angles, computed once (see Group)
  };
  void load_keys(const Group& group, uint32_t k0, uint32_t k1);
  // Finds the group's interval at `time` (its range, t0 and inverse_dt); returns its keys.
  void place_group(Group& group, float time, uint32_t& k0, uint32_t& k1);
  void refresh_group(Group& group, float time);
  template <class Quat>
  void sample_lanes(float time, Quat* rotations);
  template <class Quat>
  void sample_into(double clip_time, Quat* rotations);

  uint32_t bone_count_ = 0;
  bool drives_root_ = false;
  bool cyclic_ = false;
  double speed_ = 1.0;
  double base_ = 0.0;
  float start_ = 0.0f, end_ = 0.0f, h_ = 0.0f;
  double period_ = 0.0;
  bool closed_ = true;
  // What every sample() reads comes first (above and here), the rest after: with many
  // characters each task's state is a cache miss a frame, the fewer lines the better.
  std::vector<uint32_t> unbatched_;  // the bindings sample_rotation() samples, or rest ones
  const live_track_view* root_track_ = nullptr;
  TrackCursor root_cursor_;
  glm::vec3 root_first_{0.0f}, root_last_{0.0f};
  glm::vec3 displacement_{0.0f};
  Lanes lanes_;
  std::vector<Binding> bindings_;  // [bone_count]
  // The most interval angles a player keeps (256 KiB): beyond, a long clip's are computed as
  // playback reaches each interval.
  static constexpr size_t kAngleTableLimit = 65536;
  // The largest shared table, in rows x lanes (40 bytes each, 40 MiB): a longer clip reloads.
  static constexpr size_t kSharedTableLimit = size_t{1} << 20;
  std::vector<glm::quat> scattered_;  // a group's rotations before they are scattered
  uint32_t frame_count_ = 1;
  std::vector<glm::quat> scratch_;  // [bone_count], for closest_frame
  std::vector<std::string> unmatched_;
};

// The smooth ramp of the init-time transition: 0 at 0, 1 at 1, zero slope at both ends.
inline float smooth_ramp(float x) {
  x = x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x);
  return x * x * (3.0f - 2.0f * x);
}

// The yaw that turns a horizontal travel direction onto a heading (radians about +Y, 0 = +Z,
// pi/2 = +X). A travel shorter than 1e-6 is taken as +Z.
float heading_yaw(const glm::vec3& travel, float heading);

}  // namespace live::playback

#endif  // LIVE_PLUGINS_PLAYBACK_PLAYBACK_PLAYER_HPP
