// The motion report's figures for one character (issue 17's "motion report for researchers"):
// foot contacts and how far they slide, how deep feet and solids go below the ground, joint-limit
// violations, angular speeds (also at task boundaries), and what the task generators reported.
// A job in the ozz-animation manner: plain inputs (a character and its frames), a caller-owned
// output, validate() then run(). It runs once after the frames (it allocates its results), not
// in the frame loop; `live run` and `live metrics` give it the same inputs, from a session or
// from a pose dump, and so get the same figures.
//
// Definitions (every figure carries its unit in its name: _m, _s, _deg, _deg_s):
//   - feet: the character's groups left_foot and right_foot, [heel joint, toe joint]
//     (guess_foot_groups). Each joint's standing height is its height in the first frame when
//     that frame stands (each of the four joints within kContactHeightTolerance of its rest-pose
//     height), else its height in the rest pose (where the character stands in the scene).
//   - a contact: a toe or heel joint within kContactHeightTolerance of its standing height on
//     consecutive frames spanning at least kContactMinDuration (last frame's time minus first
//     frame's). Its slide is the largest horizontal (x, z) distance of the joint from where it
//     was on the contact's first frame: the drift a viewer sees, which path length would
//     overstate for a joint that jitters in place; path_m is kept beside it.
//   - depth: per foot joint, its lowest height relative to its standing height; per character,
//     the lowest point of its solids (bone properties' capsules and boxes) relative to y = 0.
//   - joint limits: delta = inverse(rest) * local in the bone's rest frame (JointLimit); the
//     excess is how far delta's swing, twist or Euler angle goes past its range, in degrees. An
//     Euler limit reads delta in whichever of its two decompositions lies nearer the ranges, as
//     the IK plugin does (an elbow bent 120 degrees is bent, not turned over), each angle taken
//     modulo a whole turn.
//   - angular speed: of each bone's local rotation from one frame to the next (the angle of
//     q(f) * inverse(q(f-1)) times the frame rate); its jump is the change of the angular
//     velocity vector between consecutive frames (so a reversal at full speed counts as twice
//     the speed). At a boundary: within kBoundaryWindowFrames frames of a start, end, kill or
//     fade end of a task that won the bone at some frame.
#ifndef LIVE_HOST_MOTION_METRICS_HPP
#define LIVE_HOST_MOTION_METRICS_HPP

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "live/host/character.hpp"
#include "live/host/math.hpp"
#include "live/host/task.hpp"

namespace live {

inline constexpr double kContactHeightTolerance = 0.02;  // m
inline constexpr double kContactMinDuration = 0.1;       // s
// Excess a limit may show without counting as a violation: float noise of a clamped rotation.
inline constexpr double kLimitToleranceDeg = 0.1;
inline constexpr int kBoundaryWindowFrames = 2;

// What the report knows of one task of the character.
struct MotionTask {
  std::string id;
  std::string mcm;
  double start = kOpenEnd;        // its first START; +infinity when it never started
  double end = kOpenEnd;          // its KILL; +infinity when it ran past the last frame
  double planned_end = kOpenEnd;  // the end its settings gave
  double fade_in = 0.0;
  double fade_out = 0.0;
  std::vector<uint32_t> bones;                          // the bones it won at some frame, ascending
  std::vector<std::pair<std::string, double>> figures;  // live.host.task-metric/1's, in order
};

enum class FootJointKind : uint8_t { heel, toe };
const char* foot_joint_kind_name(FootJointKind kind);

enum class BoundaryKind : uint8_t { start, fade_in_end, fade_out_start, end, kill };
const char* boundary_kind_name(BoundaryKind kind);

enum class StandingReference : uint8_t { first_frame, rest_pose };
const char* standing_reference_name(StandingReference reference);

struct FootJointMetrics {
  uint32_t foot = 0;  // 0: left_foot, 1: right_foot
  FootJointKind kind = FootJointKind::heel;
  uint32_t bone = 0;
  double standing_height_m = 0.0;
  double lowest_relative_m = 0.0;  // lowest height minus the standing height (< 0: below)
  double lowest_time_s = 0.0;
};

struct FootContact {
  uint32_t joint = 0;  // index in CharacterMotionMetrics::foot_joints
  double from_s = 0.0, to_s = 0.0;
  uint32_t frames = 0;
  double slide_m = 0.0;  // largest horizontal distance from the first frame's position
  double path_m = 0.0;   // horizontal path length, for comparison
};

struct SlideStatistics {
  uint32_t contacts = 0;
  double median_m = 0.0;  // of the contacts' slides; 0 without contacts
  double max_m = 0.0;
};

// A task boundary near which a figure was found.
struct BoundaryRef {
  int32_t task = -1;  // index in the job's tasks; -1: none
  BoundaryKind kind = BoundaryKind::start;
  uint64_t frame = 0;  // the frame the boundary falls on (its time times the rate, rounded)
};

struct BoneMotion {
  uint32_t bone = 0;
  double max_speed_deg_s = 0.0;
  uint64_t max_speed_frame = 0;
  double max_jump_deg_s = 0.0;
  uint64_t max_jump_frame = 0;
  // Within kBoundaryWindowFrames of a boundary of a task that won the bone (task < 0: none).
  double boundary_speed_deg_s = 0.0;
  BoundaryRef boundary_speed;
  double boundary_jump_deg_s = 0.0;
  BoundaryRef boundary_jump;
};

struct JointLimitViolation {
  uint32_t bone = 0;
  double max_excess_deg = 0.0;
  uint32_t frames = 0;  // frames past the limit by more than kLimitToleranceDeg
  uint64_t worst_frame = 0;
};

struct CharacterMotionMetrics {
  uint64_t frames = 0;
  double fps = 0.0;
  // Feet (empty without foot groups).
  StandingReference standing_reference = StandingReference::rest_pose;
  std::vector<FootJointMetrics> foot_joints;  // left heel, left toe, right heel, right toe
  std::vector<FootContact> contacts;          // joint by joint, in time order
  SlideStatistics toe_slide, heel_slide;
  int32_t worst_contact = -1;  // index in contacts of the largest slide
  int32_t deepest_joint = -1;  // index in foot_joints of the lowest relative height
  // The lowest point of any solid over the frames, relative to y = 0 (< 0: below the ground).
  uint32_t lowest_solid_bone = 0;
  double lowest_solid_m = 0.0;
  uint64_t lowest_solid_frame = 0;
  // Bones whose rotation went past their limit, in skeleton order.
  std::vector<JointLimitViolation> limit_violations;
  std::vector<BoneMotion> bones;  // every bone, in skeleton order
  // The task figures, per task of the job's tasks that reported any: (task index, figures).
  std::vector<std::pair<uint32_t, std::vector<std::pair<std::string, double>>>> task_figures;
};

// One character's frames: per frame, every bone's local rotation and joint world position.
struct MotionFrames {
  uint32_t bone_count = 0;
  std::vector<live_quat> local_rotations;  // [frame * bone_count + bone]
  std::vector<glm::vec3> world_positions;

  uint64_t frame_count() const { return bone_count == 0 ? 0 : local_rotations.size() / bone_count; }
};

struct MotionMetricsJob {
  const Character* character = nullptr;   // skeleton, bone properties (limits, solids)
  glm::vec3 rest_root_translation{0.0f};  // where bone 0 stands at rest, in the world
  double fps = 0.0;
  // Frame after frame, bone_count values each: the local rotations and the joints' world
  // positions (bone 0's is the root translation).
  std::span<const live_quat> local_rotations;
  std::span<const glm::vec3> world_positions;
  std::span<const MotionTask> tasks;  // the character's tasks

  CharacterMotionMetrics* output = nullptr;

  bool validate() const;
  bool run() const;  // false when validate() fails
};

}  // namespace live

#endif  // LIVE_HOST_MOTION_METRICS_HPP
