// A session: a scene, its characters' schedulers, the MCM instances that run their tasks, the
// host services plugins call, and the fixed-rate clock. What `live run` and the GUI drive.
#ifndef LIVE_HOST_SESSION_HPP
#define LIVE_HOST_SESSION_HPP

#include <live/character.h>
#include <live/control.h>
#include <live/host.h>
#include <live/recording.h>
#include <live/scene.h>
#include <live/status.h>
#include <live/underlying.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "live/host/blend.hpp"
#include "live/host/plugins.hpp"
#include "live/host/recorder.hpp"
#include "live/host/result.hpp"
#include "live/host/scene.hpp"
#include "live/host/scheduler.hpp"
#include "live/host/task.hpp"

namespace live {

struct SessionSettings {
  double fps = 30.0;
  BlendMode blend_mode = BlendMode::quaternion;
  EulerOrder euler_order = EulerOrder::XYZ;
};

// Where a task of the session lives.
struct TaskRef {
  uint32_t character = 0;
  uint32_t task = 0;  // index in that character's scheduler
};

class Session {
 public:
  // Log lines from plugins and from the session: level, text.
  using LogSink = std::function<void(live_log_level, const std::string&)>;

  Session(Scene scene, const PluginRegistry& plugins, SessionSettings settings,
          LogSink log = nullptr);
  ~Session();  // ends every task, then destroys the MCM instances
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Checks a task against the scene and its MCM (character, bones, parameters: the MCM's own
  // validate_task) and adds it. An error's `where` names the field ("bones[1]", "params.speed").
  Result<TaskRef> add_task(const TaskSpec& spec);

  void kill(TaskRef task, double time);

  // Records the final pose of bones between two times into the character's library (see
  // recorder.hpp); the clip is stored when the recording ends or the run finishes. An error's
  // `where` names the field ("bones[1]", "clip").
  Result<size_t> add_recording(const RecordSpec& spec);
  size_t recording_count() const { return recordings_.size(); }
  // The stored clip of a recording, or null while it runs (or when it kept no frame).
  const Clip* recorded_clip(size_t recording) const;
  uint32_t recording_character(size_t recording) const { return recordings_[recording].character; }
  // The file a plugin asked the clip to be saved to (live.host.recording/1), or empty.
  const std::string& recording_save_path(size_t recording) const {
    return recordings_[recording].save;
  }

  // Computes the next frame; the first step() computes frame 0 at time 0.
  void step();
  // Ends the tasks still running (at the end of a run).
  void finish();

  uint64_t frame() const { return next_frame_ == 0 ? 0 : next_frame_ - 1; }  // last computed
  uint64_t frames_computed() const { return next_frame_; }
  double time() const { return static_cast<double>(frame()) / settings_.fps; }
  double dt() const { return 1.0 / settings_.fps; }
  const SessionSettings& settings() const { return settings_; }
  const Scene& scene() const { return scene_; }

  uint32_t character_count() const { return static_cast<uint32_t>(schedulers_.size()); }
  Scheduler& scheduler(uint32_t character) { return *schedulers_[character]; }
  const Scheduler& scheduler(uint32_t character) const { return *schedulers_[character]; }

  const live_host* host() const { return &host_; }

  // What a task's generator last said of it through live.host.task-status/1, or null; the
  // version grows at every change, so a reader need not look every frame.
  const std::string* task_status(const std::string& task_id) const;
  uint64_t task_status_version() const { return task_status_version_; }
  // The figures a task's generator reported through live.host.task-metric/1 (the last value of
  // each name, in the order first reported), or null when it reported none.
  using TaskMetrics = std::vector<std::pair<std::string, double>>;
  const TaskMetrics* task_metrics(const std::string& task_id) const;
  void log(live_log_level level, const std::string& message) const;

 private:
  struct Resolved {
    uint32_t character = 0;
    std::vector<uint32_t> bones;
    const live_mcm* mcm = nullptr;
  };
  Result<Resolved> resolve(const TaskSpec& spec);
  Result<const live_mcm*> instance(uint32_t character, const std::string& mcm_id);

  static Session& self(const live_host* host);
  static const void* host_get_extension(const live_host*, const char*);
  static void host_log(const live_host*, uint32_t, const char*);
  static const live_skeleton* host_get_skeleton(const live_host*, uint32_t);
  static live_status host_get_previous_pose(const live_host*, uint32_t, live_pose_snapshot*);
  static uint32_t host_object_count(const live_host*);
  static live_status host_get_object(const live_host*, uint32_t, live_scene_object*);
  static live_status host_find_object(const live_host*, const char*, live_scene_object*);
  static void host_get_clock(const live_host*, live_clock*);
  static live_status host_get_bone_properties(const live_host*, uint32_t, uint32_t,
                                              live_bone_properties*);
  static uint32_t host_clip_count(const live_host*, uint32_t);
  static live_status host_get_clip(const live_host*, uint32_t, uint32_t, live_clip_view*);
  static live_status host_find_clip(const live_host*, uint32_t, const char*, live_clip_view*);
  live_status clip_view(uint32_t character, const Clip& clip, live_clip_view* out);

  // The host extension live.host.underlying-pose/2 (scene_extension.cpp).
  static const live_host_underlying_pose* underlying_pose_extension();
  static live_status host_track_underlying(const live_host*, const char*);
  static live_status host_get_underlying(const live_host*, const char*, live_quat*, uint32_t,
                                         live_vec3*);
  static live_status host_get_underlying_pose(const live_host*, const char*, live_pose_snapshot*);
  // Whether the parameter `refused` of a task names a clip (LIVE_PARAM_HINT_CLIP) that an
  // earlier task of its character records (LIVE_PARAM_HINT_NEW_CLIP) before the task starts;
  // an error when it is recorded too late.
  Result<bool> pending_clip(uint32_t character, const TaskSpec& spec,
                            const live_mcm_descriptor& descriptor, const char* refused) const;
  // The scheduler and index of the task called `task_id`, or {nullptr, 0}.
  std::pair<Scheduler*, uint32_t> find_task(const char* task_id) const;

  // The host extension live.host.task-status/1 (scene_extension.cpp).
  static const live_host_task_status* task_status_extension();
  static live_status host_set_task_status(const live_host*, const char*, const char*);
  std::map<std::string, std::string> task_status_;
  // The host extension live.host.task-control/1 (scene_extension.cpp).
  static const live_host_task_control* task_control_extension();
  static live_status host_kill_task(const live_host*, const char*);
  // The host extension live.host.task-metric/1 (scene_extension.cpp).
  static const live_host_task_metric* task_metric_extension();
  static live_status host_set_task_metric(const live_host*, const char*, const char*, double);
  std::map<std::string, TaskMetrics, std::less<>> task_metrics_;
  uint64_t task_status_version_ = 0;

  // The host extension live.host.scene/1 (scene_extension.cpp).
  static const live_host_scene* scene_extension();
  static uint32_t host_character_count(const live_host*);
  static live_status host_get_character(const live_host*, uint32_t, live_scene_character*);
  static live_status host_find_character(const live_host*, const char*, uint32_t*);
  static live_status host_get_clip_summary(const live_host*, uint32_t, const char*,
                                           live_clip_summary*);

  // The host extension live.host.recording/1 (recording_extension.cpp).
  static const live_host_recording* recording_extension();
  static live_status host_begin_recording(const live_host*, const live_recording_request*,
                                          uint32_t*, live_error*);
  static live_status host_end_recording(const live_host*, uint32_t, double, live_error*);
  static live_status host_recording_stored(const live_host*, uint32_t, bool*);

  struct Recording {
    uint32_t character = 0;
    ClipRecorder recorder;
    bool stored = false;
    double stop = kOpenEnd;  // moved earlier by live.host.recording/1's end()
    std::string save;        // a plugin's save file, written by the program after the run
  };
  void store(Recording& recording);

  Scene scene_;
  const PluginRegistry& plugins_;
  SessionSettings settings_;
  LogSink log_;
  live_host host_{};
  std::vector<live_character> characters_;  // the C views given to MCM instances
  std::vector<std::unique_ptr<Scheduler>> schedulers_;
  std::map<std::pair<uint32_t, std::string>, const live_mcm*> instances_;
  uint64_t next_frame_ = 0;
  uint64_t clock_frame_ = 0;  // the frame being computed, for host_get_clock
  double clock_time() const { return static_cast<double>(clock_frame_) / settings_.fps; }
  live_host_character character_extension_{};
  // The track views handed to plugins, built on first request; clips never move (ClipLibrary).
  std::map<const Clip*, std::vector<live_track_view>> clip_views_;
  std::vector<Recording> recordings_;
};

}  // namespace live

#endif  // LIVE_HOST_SESSION_HPP
