// The motion report of a run, per character of the scene: the MotionMetricsJob's figures
// (motion_metrics.hpp) from the frames a MotionRecorder kept (or a pose dump held) and the
// task timeline, written as metrics.json and as the "Motion" section of summary.txt.
//
// metrics.json ("schema": "live.motion-report/1"; times in seconds, lengths in metres, angles in
// degrees, each figure's unit in its name):
//   { "schema", "fps", "definitions": {contact_height_tolerance_m, contact_min_duration_s,
//                                      limit_tolerance_deg, boundary_window_frames},
//     "characters": [ { "name", "frames", "duration_s",
//       "feet": { "standing_reference": "first_frame" | "rest_pose",
//                 "joints": [{foot, kind, bone, standing_height_m, lowest_relative_m,
//                             lowest_time_s}],
//                 "contacts": [{foot, kind, bone, from_s, to_s, frames, slide_m, path_m}],
//                 "slide": {"toe": {contacts, median_m, max_m}, "heel": {...}},
//                 "worst_contact": a contact or null },
//       "ground": { "deepest_foot_joint": {bone, kind, below_standing_m, time_s} or null,
//                   "lowest_solid": {bone, height_m, below_ground_m, time_s} },
//       "joint_limits": [{bone, max_excess_deg, frames, worst_time_s}],
//       "angular_speed": {
//         "max": {bone, speed_deg_s, time_s}, "max_jump": {bone, jump_deg_s, time_s},
//         "at_boundaries": {"max": {bone, speed_deg_s, task, event, time_s} or null,
//                           "max_jump": {bone, jump_deg_s, task, event, time_s} or null},
//         "bones": [{bone, max_speed_deg_s, max_speed_time_s, max_jump_deg_s, max_jump_time_s,
//                    "at_boundaries": {speed_deg_s, speed_task, speed_event, speed_time_s,
//                                      jump_deg_s, jump_task, jump_event, jump_time_s} or null}] },
//       "tasks": [{id, mcm, "figures": {name: value}}] } ] }
// A boundary's time_s is the time of the frame it falls on; event is start, fade_in_end,
// fade_out_start, end or kill.
#ifndef LIVE_HOST_MOTION_REPORT_HPP
#define LIVE_HOST_MOTION_REPORT_HPP

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "live/host/motion_metrics.hpp"
#include "live/host/result.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live/host/timeline.hpp"

namespace live {

// Keeps every character's frames as a session computes them. Storage for `expected_frames`
// (at most a minute of frames, so that an open run does not claim its ten minutes up front) is
// reserved at construction; record() allocates nothing within it, and grows the storage by
// doubling beyond.
class MotionRecorder {
 public:
  MotionRecorder(const Session& session, uint64_t expected_frames);

  // Call after each Session::step().
  void record();
  const std::vector<MotionFrames>& characters() const { return characters_; }

 private:
  const Session& session_;
  std::vector<MotionFrames> characters_;
};

struct CharacterMotionReport {
  std::string name;
  std::shared_ptr<const Character> character;
  std::vector<MotionTask> tasks;
  CharacterMotionMetrics metrics;
};

struct MotionReport {
  double fps = 0.0;
  std::vector<CharacterMotionReport> characters;  // those with frames, in scene order
};

// The tasks of `character` as the report reads them from a timeline: when each started and
// ended (a KILL at or after `last_time`, the last frame's, ended nothing the frames show), the
// bones it won, the figures its generator reported.
std::vector<MotionTask> motion_tasks(const std::vector<TaskTimeline>& tasks,
                                     std::span<const BoneTimeline* const> bones,
                                     const std::string& character, const Skeleton& skeleton,
                                     double last_time);

// The report of every scene character that has frames (`frames` parallel to the scene's
// characters). An error names the character whose frames do not fit its skeleton.
Result<MotionReport> make_motion_report(const Scene& scene, double fps,
                                        std::span<const MotionFrames> frames,
                                        const std::vector<TaskTimeline>& tasks,
                                        std::span<const BoneTimeline* const> bones);

std::string motion_report_json(const MotionReport& report);
// The "Motion" section of summary.txt.
std::string motion_summary(const MotionReport& report);

}  // namespace live

#endif  // LIVE_HOST_MOTION_REPORT_HPP
