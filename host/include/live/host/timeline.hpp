// What happened during a run, for people and for tools: each task's state intervals, and for
// each bone the intervals of which tasks won it. Written as JSON, drawn as SVG (after the paper's
// Figure 5), and summed up as text.
#ifndef LIVE_HOST_TIMELINE_HPP
#define LIVE_HOST_TIMELINE_HPP

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "live/host/session.hpp"

namespace live {

struct StateInterval {
  live_task_state state = LIVE_TASK_WAIT;
  double from = 0.0;
  double to = 0.0;
};

struct TaskTimeline {
  std::string id;
  std::string mcm;
  std::string character;
  live_priority priority = LIVE_PRIORITY_LOW;
  double start = 0.0;
  double end = 0.0;  // +infinity when open
  WeightFunction weight;
  double fade_in = 0.0;
  double fade_out = 0.0;
  double kill_at = 0.0;  // +infinity when no kill command is planned
  std::vector<StateInterval> states;
  std::string error;
  std::string status;  // what its generator last said of it (live.host.task-status/1)
  // The figures its generator reported (live.host.task-metric/1), copied when the run finishes.
  std::vector<std::pair<std::string, double>> metrics;
};

struct WinnerInterval {
  double from = 0.0;
  double to = 0.0;
  std::vector<std::string> tasks;  // ids, in the order the tasks were added
  live_quat first_rotation{};      // the bone's local rotation on the interval's first frame,
  live_quat middle_rotation{};     // near its middle (within a few frames on long intervals),
  live_quat last_rotation{};       // and on its last frame
};

struct BoneTimeline {
  std::string character;
  std::string bone;
  std::vector<WinnerInterval> winners;
};

class TimelineRecorder {
 public:
  explicit TimelineRecorder(const Session& session);

  // Call after each Session::step().
  void record();
  // Closes the open intervals at `end_time` (the end of the run).
  void finish(double end_time);

  const std::vector<TaskTimeline>& tasks() const { return tasks_; }
  // Bones that some task won at some time, in character then skeleton order.
  std::vector<const BoneTimeline*> driven_bones() const;
  double duration() const { return end_time_; }

  std::string to_json() const;
  std::string to_svg() const;

 private:
  void copy_statuses();
  // An interval still running. Its rotations are sampled every `stride` frames into at most
  // kMaxSamples entries (the stride doubles when full), so that its middle is known when it
  // closes without keeping every frame.
  static constexpr size_t kMaxSamples = 128;
  struct OpenWinners {
    std::vector<uint32_t> tasks;
    double from = 0.0;
    live_quat first_rotation{};
    live_quat last_rotation{};
    std::vector<live_quat> samples;
    uint64_t frames = 0;
    uint64_t stride = 1;
  };
  void close(size_t row, double to);
  void add_new_tasks();

  const Session& session_;
  std::vector<TaskTimeline> tasks_;
  std::vector<std::vector<size_t>> task_rows_;  // per character: scheduler task -> tasks_ row
  std::vector<BoneTimeline> bones_;             // every bone of every character
  std::vector<OpenWinners> open_;               // parallel to bones_
  std::vector<uint32_t> bone_offsets_;          // per character: its first row in bones_
  std::vector<uint32_t> scratch_;
  uint64_t status_version_ = 0;          // the session's task-status version last copied
  std::vector<size_t> events_recorded_;  // per character: events of the last step already read
  double end_time_ = 0.0;
};

// A timeline.json read back (for `live metrics`): its tasks (id, mcm, character, priority, start,
// end, fades, kill, states, error, status, metrics) and its bones' winner intervals (without the
// rotations, which the file does not hold). Errors name the file and the JSON path.
struct TimelineFile {
  double fps = 0.0;
  double duration = 0.0;
  std::vector<TaskTimeline> tasks;
  std::vector<BoneTimeline> bones;
};
Result<TimelineFile> parse_timeline_json(std::string_view text, const std::string& source);

// A plain-text account of the run: the tasks and their states, and for each driven bone who won
// it when, with its rotation at the start, middle and end of each interval (Euler degrees).
std::string run_summary(const TimelineRecorder& timeline, EulerOrder order);

}  // namespace live

#endif  // LIVE_HOST_TIMELINE_HPP
