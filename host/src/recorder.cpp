#include "live/host/recorder.hpp"

#include <algorithm>
#include <cmath>

namespace live {

ClipRecorder::ClipRecorder(const Skeleton& skeleton, std::vector<uint32_t> bones,
                           std::string clip_name, double start, double end, double fps,
                           glm::vec3 character_position)
    : skeleton_(skeleton),
      bones_(std::move(bones)),
      clip_name_(std::move(clip_name)),
      start_(start),
      end_(end),
      fps_(fps),
      character_position_(character_position) {
  rotations_.resize(bones_.size());
  if (std::isfinite(end_)) {
    // Reserved up to ten minutes of frames: a far end (a task file may say 1e6 s) must not
    // claim gigabytes up front; beyond that the storage grows as frames come.
    const double span = std::min(end_ - start_, 600.0);
    const size_t frames = static_cast<size_t>(std::ceil(span * fps_)) + 2;
    times_.reserve(frames);
    for (auto& track : rotations_) track.reserve(4 * frames);
    if (!bones_.empty() && bones_.front() == 0) root_translation_.reserve(3 * frames);
  }
}

bool ClipRecorder::capture(double time, const live_pose_snapshot& pose) {
  // Half a frame of slack: frame times are exact multiples of 1/fps but the bounds may not be.
  const double slack = 0.5 / fps_;
  if (time < start_ - slack || time > end_ + slack) return false;
  // Keys count from the first frame kept, so that they stay one frame apart even when the
  // recording's bounds fall between frames.
  if (times_.empty()) first_time_ = time;
  times_.push_back(static_cast<float>(time - first_time_));
  for (size_t b = 0; b < bones_.size(); ++b) {
    live_quat q = pose.local_rotations[bones_[b]];
    std::vector<float>& track = rotations_[b];
    // Keep neighbours in one hemisphere, so that interpolation takes the short way.
    if (track.size() >= 4) {
      const float* last = &track[track.size() - 4];
      if (last[0] * q.x + last[1] * q.y + last[2] * q.z + last[3] * q.w < 0.0f)
        q = live_quat{-q.x, -q.y, -q.z, -q.w};
    }
    track.insert(track.end(), {q.x, q.y, q.z, q.w});
  }
  if (!bones_.empty() && bones_.front() == 0) {
    const glm::vec3 p = to_glm(pose.root_translation) - character_position_;
    root_translation_.insert(root_translation_.end(), {p.x, p.y, p.z});
  }
  return true;
}

Result<Clip> ClipRecorder::make_clip() const {
  if (times_.empty())
    return Error{"recording \"" + clip_name_ + "\" kept no frame: the run ended before it began"};
  Clip clip;
  clip.name = clip_name_;
  clip.source = "recorded";
  clip.frame_rate = static_cast<float>(fps_);
  for (size_t b = 0; b < bones_.size(); ++b) {
    clip.bone_names.push_back(skeleton_.bone_name(bones_[b]));
    Track track;
    track.bone = static_cast<uint32_t>(b);
    track.target = TrackTarget::rotation;
    track.times = times_;
    track.values = rotations_[b];
    clip.tracks.push_back(std::move(track));
  }
  if (!root_translation_.empty()) {
    Track track;
    track.bone = 0;
    track.target = TrackTarget::translation;
    track.times = times_;
    track.values = root_translation_;
    clip.tracks.push_back(std::move(track));
  }
  return clip;
}

}  // namespace live
