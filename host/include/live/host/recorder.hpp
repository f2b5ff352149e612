// Recording, a host service as in the paper: the final (blended) pose of a set of bones between
// a start and an end time, kept as a keyframe sequence in the character's library, where
// playback finds it at once.
#ifndef LIVE_HOST_RECORDER_HPP
#define LIVE_HOST_RECORDER_HPP

#include <live/skeleton.h>

#include <cstdint>
#include <string>
#include <vector>

#include "live/host/clip.hpp"
#include "live/host/skeleton.hpp"
#include "live/host/task.hpp"

namespace live {

// What to record; `bones` are bones or groups (empty: every bone). Times are seconds of the run.
struct RecordSpec {
  std::string character;  // empty: the scene's first character
  std::vector<std::string> bones;
  double start = 0.0;
  double end = kOpenEnd;  // open: until the run ends
  std::string clip;       // the name it gets in the library
};

// Collects one frame at a time. The clip's keys start at 0 (the recording's start), one LINEAR
// rotation track per bone and a translation track for the root when it is recorded, relative
// to where the character stands. Storage is reserved up front for a bounded recording, so
// capturing allocates nothing per frame.
class ClipRecorder {
 public:
  ClipRecorder(const Skeleton& skeleton, std::vector<uint32_t> bones, std::string clip_name,
               double start, double end, double fps, glm::vec3 character_position);

  // Keeps the pose if `time` is within [start, end]; returns whether it did.
  bool capture(double time, const live_pose_snapshot& pose);
  bool finished(double time) const { return time >= end_; }
  size_t frames() const { return times_.size(); }
  const std::string& clip_name() const { return clip_name_; }

  // The clip so far (at least one key is needed: an empty recording is an error).
  Result<Clip> make_clip() const;

 private:
  const Skeleton& skeleton_;
  std::vector<uint32_t> bones_;
  std::string clip_name_;
  double start_, end_, fps_;
  glm::vec3 character_position_;
  double first_time_ = 0.0;  // the first frame kept: the clip's time 0
  std::vector<float> times_;
  std::vector<std::vector<float>> rotations_;  // per bone, 4 per frame
  std::vector<float> root_translation_;        // 3 per frame, when bone 0 is recorded
};

}  // namespace live

#endif  // LIVE_HOST_RECORDER_HPP
