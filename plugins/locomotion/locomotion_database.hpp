// The locomotion MCM's database: the character's captured clips sampled once, at their own frame
// rate, into what the walker reads every frame (poses, the ground frame the motion travels in,
// foot contacts) and into the graph it walks (a start, a walking loop, stops), with the matched
// transitions between them prepared ahead. Built when the MCM's first task starts (it allocates
// there) and shared by every task of the instance; nothing in it changes afterwards.
//
// The ground frame of a frame is where the character stands and which way it faces: the hips
// dropped to the ground, and the yaw of the hips' left-right axis averaged over a second (the
// pelvis swings some 10 degrees each step; the average is the direction of travel). The walker
// moves the character's ground frame by the captured deltas of this frame, so the root follows
// the captured root motion; the hips' rotation and height are kept relative to it.
//
// Roles, found from the motion rather than from names:
//   - the start clip: from its standing frames, a start step into walking. The walk is entered
//     at its onset (the first frame whose ground speed passes 0.15 m/s, less 0.3 s) and left at
//     its exit, the frame of its steady walking whose pose best matches a frame of the loop;
//   - the walking loop: the whole walk clip when its last pose repeats its first (a closed
//     cycle), else the best-matching pair of its steady frames at least a step cycle apart;
//   - stops: each stop clip's last straight stretch of walking into standing still. Every frame
//     of the walk (the start clip's walking frames, the loop) knows, for each stop, the entry
//     frame of that stretch whose pose best matches it, and the cost of that match.
// The match cost compares the feet's positions and velocities and the hips' velocity, in the
// ground frame, each feature scaled by its spread over the database (Clavet 2016's features,
// without the trajectory, which the walker plans itself).
#ifndef LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_DATABASE_HPP
#define LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_DATABASE_HPP

#include <live/character.h>
#include <live/skeleton.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace live::locomotion {

// A foot: its heel (ankle) joint and its toe joint, skeleton indices.
struct FootBones {
  uint32_t heel = 0;
  uint32_t toe = 0;
};

// A place on the ground and a heading: x, z and the yaw about +Y (0 faces +Z, pi/2 faces +X).
struct Ground {
  glm::vec2 position{0.0f};  // (x, z)
  float yaw = 0.0f;
};

// `local` carried by `frame`: the world ground of a ground given relative to `frame`.
Ground compose(const Ground& frame, const Ground& local);
// `to` seen from `from`: compose(from, relative(from, to)) == to.
Ground relative(const Ground& from, const Ground& to);
// A 2D vector (x, z) turned by a yaw.
glm::vec2 turn(const glm::vec2& v, float yaw);
// The angle wrapped into (-pi, pi].
float wrap_angle(float angle);

// The number of pose features of a frame (see Frame::features).
constexpr uint32_t kFeatureCount = 15;

struct Frame {
  Ground ground;                // in the clip's own space; yaw unwrapped along the clip
  float speed = 0.0f;           // of the ground position, m/s
  float distance = 0.0f;        // of the ground position, travelled since the clip's first frame
  Ground to_end;                // the clip's last ground frame, seen from this one
  glm::vec3 hips_offset{0.0f};  // the hips' joint relative to the ground frame
  // The feet's joints relative to the ground frame, [foot][heel, toe] (feet: left, right).
  glm::vec3 feet[2][2];
  bool contact[2] = {false, false};  // the foot is planted (its heel or toe joint)
  // Left heel position, right heel position, left heel velocity, right heel velocity, hips
  // velocity: ground frame, each scaled by the database's spread of that feature.
  float features[kFeatureCount] = {};
};

// A matched transition: into `frame` (a frame index of the target clip) at this cost.
struct Match {
  uint32_t frame = UINT32_MAX;
  float cost = HUGE_VALF;
};

struct ClipData {
  std::string name;
  float rate = 30.0f;  // frames per second of the samples
  uint32_t frame_count = 0;
  uint32_t first_rotation = 0;  // its frames' rotations start here in Database::rotations
  float ground_height = 0.0f;   // the height its feet stand at (see Database::align_grounds)
  std::vector<Frame> frames;
};

struct StopData {
  uint32_t clip = 0;
  uint32_t first_entry = 0;  // the straight stretch into the stop: entry frames [first, last]
  uint32_t last_entry = 0;
  uint32_t settle_frame = 0;  // where it has slowed below 0.1 m/s (then it stands)
  // A standing pose rather than a captured stop (the fallback when no clip stops): entered from
  // a frame where both feet are planted, where the walk then stands.
  bool pose = false;
};

// A way to start walking: from the standing frame `entry` of clip `clip`, walking from `onset`
// (a stop may be entered from then on), into the loop after `exit` (at `to_loop`). The plain
// start (starts()[0]) goes straight; the others turn on the spot by `turn` first (rad, about +Y).
struct StartData {
  uint32_t clip = 0;
  uint32_t entry = 0, onset = 0, exit = 0;
  Match to_loop;
  float turn = 0.0f;
  uint32_t first_walking = 0;  // its frames' place in the walking frames
};

struct DatabaseSettings {
  const live_skeleton* skeleton = nullptr;
  // The clips, valid for as long as the database: the start, the walk, then the stops.
  // Without a start clip the walk starts in its loop (inertialized from the current pose);
  // when no stop clip stops, the walk stops into `stand_clip`'s first pose.
  const live_clip_view* start_clip = nullptr;
  const live_clip_view* walk_clip = nullptr;
  std::vector<const live_clip_view*> stop_clips;
  const live_clip_view* stand_clip = nullptr;
  FootBones feet[2];                     // left, right
  uint32_t left_hip = 0, right_hip = 0;  // the up-leg joints, whose axis gives the facing
};

class Database {
 public:
  // Builds everything; on failure `error` says why (a clip that does not walk, a stop clip that
  // does not stop, ...) and the database is empty.
  static bool build(const DatabaseSettings& settings, Database& out, std::string& error);

  uint32_t bone_count() const { return bone_count_; }
  const ClipData& clip(uint32_t index) const { return clips_[index]; }
  uint32_t clip_count() const { return static_cast<uint32_t>(clips_.size()); }
  // Clip 0 is the start, clip 1 the walk, clips 2.. the stops (in stops() order).
  static constexpr uint32_t kStartClip = 0;
  static constexpr uint32_t kWalkClip = 1;
  const std::vector<StopData>& stops() const { return stops_; }
  // Local rotations of frame `frame` of clip `clip`, [bone_count]; bone 0 (the hips) relative
  // to the frame's ground (its yaw taken out).
  const glm::quat* rotations(uint32_t clip, uint32_t frame) const {
    return rotations_.data() + clips_[clip].first_rotation + size_t{frame} * bone_count_;
  }

  // The plain start first, then the turns on the spot found in the clips.
  const std::vector<StartData>& starts() const { return starts_; }
  uint32_t loop_first() const { return loop_first_; }  // frames of the walk clip
  uint32_t loop_last() const { return loop_last_; }    // continues at loop_first()
  float walk_speed() const { return walk_speed_; }     // mean speed over the loop, m/s

  // Whether (clip, frame) is a walking frame from which a stop may be entered.
  bool walking(uint32_t clip, uint32_t frame) const;
  // The k-th best entry into stop `stop` from walking frame (clip, frame), k below
  // kEntriesPerStop (an empty Match when there are fewer).
  static constexpr uint32_t kEntriesPerStop = 6;
  Match stop_entry(uint32_t clip, uint32_t frame, uint32_t stop, uint32_t k) const;
  // All of them at once, [stop][k] (stops().size() * kEntriesPerStop), or null where (clip,
  // frame) is not a walking frame.
  const Match* stop_entries(uint32_t clip, uint32_t frame) const;
  // The walking frame that follows (clip, frame) in the graph (the next frame, the loop's wrap,
  // the start's exit into the loop): returns false at a frame with no successor.
  bool next_walking(uint32_t& clip, uint32_t& frame) const;
  // The cost of moving from one frame's pose to another's.
  float match_cost(const Frame& from, const Frame& to) const;
  // The clips whose feet never came near the ground, which were put back on it.
  const std::vector<std::string>& lifted_clips() const { return lifted_; }
  // Why each stop clip that was left out was (it does not end standing, ...).
  const std::vector<std::string>& skipped_stops() const { return skipped_; }

 private:
  bool sample_clip(const DatabaseSettings& settings, const live_clip_view& view, bool pose,
                   ClipData& out, std::string& error);
  void derive_motion(const std::vector<std::array<glm::vec3, 5>>& joints, float lift,
                     ClipData& out);
  void align_grounds();
  void scale_features();
  bool find_start(bool captured, std::string& error);
  void exit_into_loop(uint32_t clip, uint32_t first, uint32_t last, StartData& start);
  void find_turning_starts(uint32_t clip);
  uint32_t walking_index(uint32_t clip, uint32_t frame) const;
  bool find_loop(std::string& error);
  bool find_stop(uint32_t clip, std::string& error);
  void add_pose_stop(uint32_t clip);
  void match_stops();

  uint32_t bone_count_ = 0;
  std::vector<ClipData> clips_;
  std::vector<glm::quat> rotations_;
  std::vector<StopData> stops_;
  std::vector<StartData> starts_;
  uint32_t loop_first_ = 0, loop_last_ = 0;
  float walk_speed_ = 0.0f;
  // [walking frame][stop][k]: the walking frames are each start's [onset, exit]
  // then the loop's [loop_first_, loop_last_].
  std::vector<Match> stop_matches_;
  std::vector<std::pair<uint32_t, uint32_t>> walking_frames_;  // (clip, frame)
  uint32_t loop_walking_ = 0;  // where the loop's frames begin in walking_frames_
  std::vector<std::string> lifted_;
  std::vector<std::string> skipped_;
};

}  // namespace live::locomotion

#endif  // LIVE_PLUGINS_LOCOMOTION_LOCOMOTION_DATABASE_HPP
