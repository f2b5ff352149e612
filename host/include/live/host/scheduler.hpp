// The scheduler of one character: its tasks' state machine, the per-bone winners, the calls into
// the generators, the blending and the forward kinematics, once per frame.
//
// step() does, in this order and without allocating:
//   1. states: WAIT -> START (start_task) ... -> KILL (end_task), kill commands, fades, weights;
//   2. ResolveJob: which tasks drive at least one bone; the others go to STANDBY;
//   3. one evaluate() per driving task, into the task's buffer (see StepBuffers): first the tasks
//      that do not track an underlying pose, then those that do, in ascending priority, each
//      after a blend of the others for it (live.host.underlying-pose/2, see track_underlying());
//   4. BlendJob: the final local pose;
//   5. LocalToWorldJob: world transforms.
#ifndef LIVE_HOST_SCHEDULER_HPP
#define LIVE_HOST_SCHEDULER_HPP

#include <live/mcm.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "live/host/blend.hpp"
#include "live/host/skeleton.hpp"
#include "live/host/task.hpp"

namespace live {

// How much of a task shows at `time`, in [0, 1]: its fade-in from `start` and its fade-out to
// `end` (its end, or a kill plus its fade-out). The ramps follow a smoothstep, so that a bone's
// angular velocity is continuous at both ends of a fade instead of jumping.
float fade_factor(double time, double start, double end, double fade_in, double fade_out);

// The task's normalised time u in [0, 1] at `time`; 0 for a task whose end is open.
double normalised_time(const TaskSpec& spec, double time);

struct TaskEvent {
  uint64_t frame = 0;
  double time = 0.0;
  uint32_t task = 0;  // the scheduler's task index
  live_task_state from = LIVE_TASK_WAIT;
  live_task_state to = LIVE_TASK_WAIT;
};

// A whole character's pose for one frame. Its world matrices hold each bone's world rotation and
// position, which the pose does not keep a second time: the poses of many characters do not stay
// in the cache, and writing the same values twice cost bench_playback 9 to 22 % of its frame at
// 1000 characters. Forward kinematics keeps its world rotations in the step buffers instead.
struct Pose {
  std::vector<live_quat> local_rotations;
  glm::vec3 root_translation{0.0f};
  std::vector<live_mat4> world_matrices;

  void resize(uint32_t bone_count);
  live_pose_snapshot snapshot() const;
  uint32_t bone_count() const { return static_cast<uint32_t>(local_rotations.size()); }
  // Bone `bone`'s joint in the world: its matrix's translation.
  glm::vec3 world_position(uint32_t bone) const { return translation_of(world_matrices[bone]); }
};

// The working memory of a step, which the schedulers of one session share because it holds
// nothing from one step to the next: N characters then reuse one set that stays in the cache,
// instead of N sets that each frame brings back from memory. Schedulers that share it must not
// step at the same time.
//   - task_rotations: the tasks' output buffers (one rotation per task bone), written by each
//     task's evaluate() and read by the blend of the same step;
//   - world_rotations, world_positions: forward kinematics' walk down the hierarchy, before it
//     writes the pose's matrices (sized for the largest skeleton).
struct StepBuffers {
  std::vector<live_quat> task_rotations;
  std::vector<glm::quat> world_rotations;
  std::vector<glm::vec3> world_positions;
};

// Whether the task `task_data` of `mcm` declares that its evaluate() writes every rotation of its
// pose view (live.mcm.full-pose/1, mcm.h); false for an instance without the extension.
bool writes_every_rotation(const live_mcm* mcm, void* task_data);

class Scheduler {
 public:
  struct Settings {
    std::shared_ptr<const Skeleton> skeleton;
    uint32_t character_index = 0;  // what the host services call this character
    // Where bone 0 stands before any task moves it; afterwards a root no task drives keeps its
    // last pose.
    glm::vec3 rest_root_translation{0.0f};
    BlendMode blend_mode = BlendMode::quaternion;
    EulerOrder euler_order = EulerOrder::XYZ;
    // Shared with other schedulers (see StepBuffers); null: the scheduler makes its own.
    std::shared_ptr<StepBuffers> step_buffers;
  };

  explicit Scheduler(Settings settings);
  ~Scheduler();  // ends the tasks still running (LIVE_END_SHUTDOWN)
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Adds a checked task: `bones` resolved to indices (ascending, unique), `mcm` the instance that
  // runs it (not owned; it must outlive the scheduler). Allocates; not for the frame loop.
  uint32_t add_task(const TaskSpec& spec, std::vector<uint32_t> bones, const live_mcm* mcm);

  // A kill command for task `task` at `time` (seconds). A task that has not started never will;
  // a running one fades out over its fade_out from `time`, then ends.
  void kill(uint32_t task, double time);

  // Computes frame `frame` at `time` (= frame / fps).
  void step(uint64_t frame, double time, double dt);

  // Hint the processor to bring into the cache what the next step() reads first: prefetch() this
  // scheduler's own state (its tasks, their frames, the bone map), prefetch_tasks() the
  // generators' task objects and instances (opaque: only hinted at, never read), whose addresses
  // are in that state. A session calls them a few characters ahead of the one it steps, so that
  // the states of many characters, scattered in memory, arrive while work is done instead of
  // one miss after another. Neither changes anything.
  void prefetch() const;
  void prefetch_tasks() const;

  // Ends every task still running, as at shutdown.
  void end_all(uint64_t frame, double time, double dt);

  const Settings& settings() const { return settings_; }
  const Skeleton& skeleton() const { return *settings_.skeleton; }
  uint32_t task_count() const { return static_cast<uint32_t>(tasks_.size()); }
  const TaskSpec& task_spec(uint32_t task) const { return tasks_[task].spec; }
  live_task_state task_state(uint32_t task) const { return tasks_[task].state; }
  // Why the task failed, or empty.
  const std::string& task_error(uint32_t task) const { return tasks_[task].error; }
  // Its `rotations` point into the task buffers, which hold the task's output of the last step
  // only until a scheduler sharing them (Settings::step_buffers) steps.
  const TaskFrame& task_frame(uint32_t task) const { return frames_[task]; }
  // Whether the task's generator declared that it writes every rotation of its pose view
  // (live.mcm.full-pose/1), so that the host does not fill the view before evaluate(); false
  // before its START.
  bool task_writes_every_rotation(uint32_t task) const {
    return tasks_[task].writes_every_rotation;
  }
  // The bones the task drives, resolved and ascending.
  std::span<const uint32_t> task_bones(uint32_t task) const { return tasks_[task].bones; }

  // The state changes of the last step() (and of end_all() after it), in order.
  std::span<const TaskEvent> events() const { return events_; }

  // The pose of the last step(); while a step runs, the previous frame's, which is what plugins
  // see through live_host::get_previous_pose.
  const Pose& pose() const { return poses_[current_]; }

  // The tasks that drove `bone` in the last step, ascending.
  void bone_winners(uint32_t bone, std::vector<uint32_t>& out) const;

  // The underlying pose of a task (live.host.underlying-pose/2, sdk/include/live/underlying.h):
  // from the next step on, the task is evaluated after every task that does not track, among the
  // tracking ones in ascending priority (then in the order they were added), and just before its
  // evaluate() the scheduler blends, from this step's outputs, every task of the character but
  // `task` and the tracking tasks evaluated after it, and runs the forward kinematics of that
  // pose. Allocates; call it when the task starts. A task whose output feeds such a blend is
  // evaluated (and in RUN) even where the tracking task hides it on every bone. False for an
  // unknown task.
  bool track_underlying(uint32_t task);
  // The last underlying pose of `task`'s bones, in its bone order (the previous pose until the
  // first blend). False when the task does not track it or `rotations` has the wrong size.
  // Does not allocate.
  bool underlying_pose(uint32_t task, std::span<live_quat> rotations,
                       glm::vec3* root_translation) const;
  // The last underlying pose of the whole character (every bone's local rotation and world
  // matrix, the root), or the previous pose until the first blend; the arrays stay valid until
  // the task's next blend. False when the task does not track it. Does not allocate.
  bool underlying_snapshot(uint32_t task, live_pose_snapshot& out) const;
  // The order in which the tracking tasks are evaluated (after all the others): task indices.
  std::span<const uint32_t> tracking_order() const { return tracking_order_; }

 private:
  static constexpr uint32_t kNotTracking = UINT32_MAX;
  struct Slot {
    TaskSpec spec;
    const live_mcm* mcm = nullptr;
    std::vector<uint32_t> bones;
    // Where the task's output (one rotation per bone) starts in the task buffers.
    size_t buffer_offset = 0;
    glm::vec3 root{0.0f};  // its root translation, when it drives bone 0
    bool drives_root = false;
    void* task_data = nullptr;
    bool writes_every_rotation = false;  // live.mcm.full-pose/1: no fill before evaluate()
    live_task_state state = LIVE_TASK_WAIT;
    bool started = false;
    uint64_t start_frame = 0;
    bool killed = false;          // a kill command has been applied
    double kill_time = kOpenEnd;  // the earliest kill command
    double end_time = kOpenEnd;   // when it ends: its end, or a kill plus its fade-out
    std::string error;
    bool tracks_underlying = false;
    // Where it comes in tracking_order_, or kNotTracking.
    uint32_t tracking_rank = kNotTracking;
    // The blend of the others under it and its world matrices, when it tracks: behind a pointer,
    // so that the slots of the tasks that do not (nearly all) stay small in the cache.
    struct Underlying {
      Pose pose;
      bool ready = false;  // blended at least once
    };
    std::unique_ptr<Underlying> underlying;
  };

  live_task_info task_info(const Slot& slot) const;
  live_eval_context context(const Slot& slot, uint64_t frame, double time, double dt) const;
  void change_state(uint32_t task, live_task_state to, uint64_t frame, double time);
  void end_task(uint32_t task, live_end_reason reason, uint64_t frame, double time, double dt);
  void fail_task(uint32_t task, const live_error& error, const char* during, uint64_t frame,
                 double time);
  void update_states(uint64_t frame, double time, double dt);
  // One evaluate() into the task's buffer, with the checks of its output (a failure ends it).
  void evaluate_task(uint32_t task, const Pose& previous, uint64_t frame, double time, double dt);
  // Every active, driving task that does not track an underlying pose; then, in tracking_order_,
  // each tracking one after the blend of the others for it.
  void evaluate_tasks(uint64_t frame, double time, double dt);
  void refresh_frame_pointers();
  // The pose's world matrices from its local rotations and root, through the step buffers.
  void forward_kinematics(Pose& pose) const;
  // The blending layer's two jobs on this character's map. `root_translation` is the root's
  // fallback on entry and the blended root on return.
  void resolve(std::span<const TaskFrame> frames, std::span<int8_t> floor_levels,
               std::span<uint8_t> drives) const;
  void blend(std::span<const TaskFrame> frames, std::span<const int8_t> floor_levels,
             std::span<live_quat> rotations, glm::vec3& root_translation);
  // tracking_order_ from the tasks that track, and each one's rank in it.
  void order_tracking_tasks();
  // Resolves every task but `task` and the tracking tasks evaluated after it (its resolve in
  // underlying_drives_), and blends them into the task's underlying pose, with its world matrices.
  void resolve_without(uint32_t task);
  void blend_without(uint32_t task, const Pose& previous);

  Settings settings_;
  std::vector<Slot> tasks_;
  std::vector<TaskFrame> frames_;
  size_t buffer_size_ = 0;  // the rotations its tasks' buffers take in step_buffers
  std::vector<uint8_t> drives_;
  std::vector<int8_t> floor_levels_;
  BoneTaskMap map_;
  BlendScratch blend_scratch_;
  // What a bone no task drives takes: its rest rotation, except the root, which keeps its last
  // pose (rotation and translation) so a character stays where a walk left it.
  std::vector<live_quat> fallback_rotations_;
  // Working memory of the underlying-pose blends, sized by the first track_underlying().
  uint32_t tracking_count_ = 0;
  std::vector<uint32_t> tracking_order_;  // the tracking tasks, in the order they are evaluated
  bool tracking_order_dirty_ = false;     // a task began to track since it was made
  std::vector<TaskFrame> underlying_frames_;
  std::vector<int8_t> underlying_floor_;
  std::vector<uint8_t> underlying_drives_;
  std::vector<TaskEvent> events_;
  Pose poses_[2];
  int current_ = 0;
  uint64_t last_frame_ = 0;
  double last_time_ = 0.0;
};

}  // namespace live

#endif  // LIVE_HOST_SCHEDULER_HPP
