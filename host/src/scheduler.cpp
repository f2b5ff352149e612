#include "live/host/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "live/host/forward_kinematics.hpp"

namespace live {

namespace {

inline float smooth_ramp(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return static_cast<float>(x * x * (3.0 - 2.0 * x));
}

}  // namespace

double normalised_time(const TaskSpec& spec, double time) {
  if (!std::isfinite(spec.end)) return 0.0;
  return std::clamp((time - spec.start) / (spec.end - spec.start), 0.0, 1.0);
}

float fade_factor(double time, double start, double end, double fade_in, double fade_out) {
  const float in = fade_in > 0.0 ? smooth_ramp((time - start) / fade_in) : 1.0f;
  const float out =
      fade_out > 0.0 && std::isfinite(end) ? smooth_ramp((end - time) / fade_out) : 1.0f;
  return std::min(in, out);
}

void Pose::resize(uint32_t bone_count) {
  local_rotations.assign(bone_count, kIdentityQuat);
  world_matrices.assign(bone_count, live_mat4{});
}

live_pose_snapshot Pose::snapshot() const {
  return live_pose_snapshot{static_cast<uint32_t>(local_rotations.size()), local_rotations.data(),
                            to_live(root_translation), world_matrices.data()};
}

bool writes_every_rotation(const live_mcm* mcm, void* task_data) {
  if (mcm->get_extension == nullptr) return false;
  const auto* full_pose =
      static_cast<const live_mcm_full_pose*>(mcm->get_extension(mcm, LIVE_MCM_FULL_POSE_ID));
  return full_pose != nullptr && full_pose->writes_every_rotation != nullptr &&
         full_pose->writes_every_rotation(mcm, task_data);
}

Scheduler::Scheduler(Settings settings) : settings_(std::move(settings)) {
  if (settings_.step_buffers == nullptr) settings_.step_buffers = std::make_shared<StepBuffers>();
  const Skeleton& skeleton = *settings_.skeleton;
  const uint32_t bones = skeleton.bone_count();
  floor_levels_.assign(bones, -1);
  blend_scratch_.resize(bones);
  fallback_rotations_.assign(skeleton.rest_rotations().begin(), skeleton.rest_rotations().end());
  map_ = BoneTaskMap::build(bones, {}, {});
  StepBuffers& buffers = *settings_.step_buffers;
  if (buffers.world_rotations.size() < bones) {
    buffers.world_rotations.resize(bones);
    buffers.world_positions.resize(bones);
  }
  for (Pose& pose : poses_) {
    pose.resize(bones);
    std::copy(skeleton.rest_rotations().begin(), skeleton.rest_rotations().end(),
              pose.local_rotations.begin());
    pose.root_translation = settings_.rest_root_translation;
    forward_kinematics(pose);
  }
}

void Scheduler::forward_kinematics(Pose& pose) const {
  LocalToWorldJob fk;
  fk.skeleton = settings_.skeleton.get();
  fk.local_rotations = pose.local_rotations;
  fk.root_translation = pose.root_translation;
  fk.world_rotations = settings_.step_buffers->world_rotations;
  fk.world_positions = settings_.step_buffers->world_positions;
  fk.world_matrices = pose.world_matrices;
  fk.run();
}

Scheduler::~Scheduler() {
  // Shutting down is not a new frame: the generators see the last frame's clock.
  end_all(last_frame_, last_time_, 0.0);
}

uint32_t Scheduler::add_task(const TaskSpec& spec, std::vector<uint32_t> bones,
                             const live_mcm* mcm) {
  Slot slot;
  slot.spec = spec;
  slot.mcm = mcm;
  slot.bones = std::move(bones);
  slot.buffer_offset = buffer_size_;
  buffer_size_ += slot.bones.size();
  // Other schedulers' pointers into the buffers are set again at each of their steps.
  std::vector<live_quat>& buffers = settings_.step_buffers->task_rotations;
  if (buffers.size() < buffer_size_) buffers.resize(buffer_size_, kIdentityQuat);
  slot.drives_root = !slot.bones.empty() && slot.bones.front() == 0;
  slot.kill_time = spec.kill_at;
  slot.end_time = spec.end;
  tasks_.push_back(std::move(slot));

  TaskFrame frame;
  frame.priority = static_cast<uint8_t>(spec.priority);
  frames_.push_back(frame);
  drives_.push_back(0);
  refresh_frame_pointers();

  std::vector<std::vector<uint32_t>> task_bones;
  std::vector<uint8_t> priorities;
  for (const Slot& s : tasks_) {
    task_bones.push_back(s.bones);
    priorities.push_back(static_cast<uint8_t>(s.spec.priority));
  }
  map_ = BoneTaskMap::build(settings_.skeleton->bone_count(), task_bones, priorities);
  // A frame changes a task's state at most twice (to RUN or STANDBY, then to KILL when its
  // generator fails), and end_all() once more: room for that keeps the frame loop free of
  // reallocation.
  events_.reserve(3 * tasks_.size() + 2);
  if (tracking_count_ > 0) {
    underlying_frames_.resize(frames_.size());
    underlying_drives_.resize(frames_.size());
  }
  return static_cast<uint32_t>(tasks_.size() - 1);
}

void Scheduler::refresh_frame_pointers() {
  live_quat* buffers = settings_.step_buffers->task_rotations.data();
  for (size_t i = 0; i < tasks_.size(); ++i) {
    frames_[i].rotations = buffers + tasks_[i].buffer_offset;
    frames_[i].root_translation = tasks_[i].drives_root ? &tasks_[i].root : nullptr;
  }
}

void Scheduler::kill(uint32_t task, double time) {
  if (task < tasks_.size()) tasks_[task].kill_time = std::min(tasks_[task].kill_time, time);
}

live_task_info Scheduler::task_info(const Slot& slot) const {
  return live_task_info{slot.spec.id.c_str(), static_cast<uint32_t>(slot.bones.size()),
                        slot.bones.data(),    slot.spec.start,
                        slot.spec.end,        static_cast<uint32_t>(slot.spec.priority),
                        slot.spec.fade_in,    slot.spec.fade_out};
}

live_eval_context Scheduler::context(const Slot& slot, uint64_t frame, double time,
                                     double dt) const {
  live_eval_context context{};
  context.frame = frame;
  context.time = time;
  context.dt = dt;
  context.task_time = std::max(0.0, time - slot.spec.start);
  context.u = normalised_time(slot.spec, time);
  return context;
}

void Scheduler::change_state(uint32_t task, live_task_state to, uint64_t frame, double time) {
  Slot& slot = tasks_[task];
  if (slot.state == to) return;
  events_.push_back(TaskEvent{frame, time, task, slot.state, to});
  slot.state = to;
}

void Scheduler::end_task(uint32_t task, live_end_reason reason, uint64_t frame, double time,
                         double dt) {
  Slot& slot = tasks_[task];
  if (slot.started && slot.state != LIVE_TASK_KILL) {
    const live_eval_context ctx = context(slot, frame, time, dt);
    slot.mcm->end_task(slot.mcm, slot.task_data, reason, &ctx);
    slot.task_data = nullptr;
  }
  frames_[task].active = false;
  change_state(task, LIVE_TASK_KILL, frame, time);
}

void Scheduler::fail_task(uint32_t task, const live_error& error, const char* during,
                          uint64_t frame, double time) {
  Slot& slot = tasks_[task];
  slot.error = std::string(during) + ": " +
               (error.message[0] != '\0' ? error.message : "failed without a message");
  if (error.param[0] != '\0') slot.error += std::string(" (parameter ") + error.param + ")";
  if (slot.started) {
    end_task(task, LIVE_END_FAILED, frame, time, 0.0);
  } else {
    frames_[task].active = false;
    change_state(task, LIVE_TASK_KILL, frame, time);
  }
}

void Scheduler::update_states(uint64_t frame, double time, double dt) {
  for (uint32_t i = 0; i < tasks_.size(); ++i) {
    Slot& slot = tasks_[i];
    TaskFrame& task_frame = frames_[i];
    task_frame.active = false;
    if (slot.state == LIVE_TASK_KILL) continue;

    if (!slot.killed && time >= slot.kill_time) {
      slot.killed = true;
      if (!slot.started) {
        change_state(i, LIVE_TASK_KILL, frame, time);
        continue;
      }
      slot.end_time = std::min(slot.end_time, slot.kill_time + slot.spec.fade_out);
    }
    if (time >= slot.end_time) {
      const bool cut_short = slot.killed && slot.end_time < slot.spec.end;
      end_task(i, cut_short ? LIVE_END_KILLED : LIVE_END_REACHED, frame, time, dt);
      continue;
    }
    if (time < slot.spec.start) continue;  // WAIT

    if (!slot.started) {
      const live_task_info info = task_info(slot);
      const live_param_set& params = slot.spec.params.c_set();
      const live_eval_context ctx = context(slot, frame, time, dt);
      live_error error{};
      void* task_data = nullptr;
      if (slot.mcm->start_task(slot.mcm, &info, &params, &ctx, &task_data, &error) != LIVE_OK) {
        fail_task(i, error, "start", frame, time);
        continue;
      }
      slot.task_data = task_data;
      slot.writes_every_rotation = writes_every_rotation(slot.mcm, task_data);
      slot.started = true;
      slot.start_frame = frame;
      change_state(i, LIVE_TASK_START, frame, time);
    }

    task_frame.active = true;
    task_frame.fade =
        fade_factor(time, slot.spec.start, slot.end_time, slot.spec.fade_in, slot.spec.fade_out);
    task_frame.weight = slot.spec.weight.evaluate(normalised_time(slot.spec, time));
  }
}

void Scheduler::evaluate_task(uint32_t task, const Pose& previous, uint64_t frame, double time,
                              double dt) {
  Slot& slot = tasks_[task];
  // The view starts as the current pose of the task's bones: what a generator leaves alone
  // stays where it is; unless it declared that it writes every rotation
  // (live.mcm.full-pose/1), when the copy would be overwritten. Bones ascend without repeats
  // (add_task()), so when the last is as far from the first as their count allows they are
  // consecutive (a whole body, a limb): the copy is then one block.
  const size_t count = slot.bones.size();
  live_quat* buffer = settings_.step_buffers->task_rotations.data() + slot.buffer_offset;
  if (!slot.writes_every_rotation) {
    if (count > 0 && slot.bones[count - 1] - slot.bones[0] == count - 1) {
      std::memcpy(buffer, previous.local_rotations.data() + slot.bones[0],
                  count * sizeof(live_quat));
    } else {
      for (size_t k = 0; k < count; ++k)
        buffer[k] = previous.local_rotations[slot.bones[k]];
    }
  }
  slot.root = previous.root_translation;
  live_vec3 root = to_live(slot.root);
  live_pose_view view{static_cast<uint32_t>(slot.bones.size()), slot.bones.data(), buffer,
                      slot.drives_root ? &root : nullptr};
  const live_eval_context ctx = context(slot, frame, time, dt);
  live_error error{};
  if (slot.mcm->evaluate(slot.mcm, slot.task_data, &ctx, &view, &error) != LIVE_OK) {
    fail_task(task, error, "evaluate", frame, time);
    return;
  }
  // The host never passes on what it cannot blend: a NaN or a zero quaternion ends the task.
  bool valid = std::isfinite(root.x) && std::isfinite(root.y) && std::isfinite(root.z);
  if (const size_t k = valid ? normalize_rotations({buffer, count}) : count; k < count) {
    std::snprintf(error.message, sizeof error.message,
                  "the generator wrote a non-finite or zero rotation for bone '%s'",
                  settings_.skeleton->bone_name(slot.bones[k]).c_str());
    valid = false;
  }
  if (!valid) {
    if (error.message[0] == '\0') {
      std::snprintf(error.message, sizeof error.message,
                    "the generator wrote a non-finite root translation");
    }
    fail_task(task, error, "evaluate", frame, time);
    return;
  }
  slot.root = to_glm(root);
}

void Scheduler::evaluate_tasks(uint64_t frame, double time, double dt) {
  const Pose& previous = pose();
  for (uint32_t i = 0; i < tasks_.size(); ++i) {
    if (!frames_[i].active || !drives_[i] || tasks_[i].tracking_rank != kNotTracking) continue;
    evaluate_task(i, previous, frame, time, dt);
  }
  // The tracking tasks see this frame's outputs of the tasks above and of the tracking tasks
  // before them (live.host.underlying-pose/2). By index: a generator may ask to track during
  // its evaluate(), which changes the order only from the next step on.
  const size_t trackers = tracking_order_.size();
  for (size_t rank = 0; rank < trackers; ++rank) {
    const uint32_t t = tracking_order_[rank];
    if (!frames_[t].active || !drives_[t]) continue;
    blend_without(t, previous);
    evaluate_task(t, previous, frame, time, dt);
  }
}

void Scheduler::step(uint64_t frame, double time, double dt) {
  events_.clear();
  // The shared buffers may have grown (moved) since the last step.
  refresh_frame_pointers();
  last_frame_ = frame;
  last_time_ = time;
  update_states(frame, time, dt);
  // A task that started tracking (at its start, just now, or during the last evaluation).
  if (tracking_order_dirty_) order_tracking_tasks();

  resolve(frames_, floor_levels_, drives_);

  // A task whose output a tracking task blends under its own bones is working, not waiting:
  // it is evaluated, and stays in RUN, even where that task hides it on every bone.
  for (const uint32_t t : tracking_order_) {
    if (!frames_[t].active) continue;
    resolve_without(t);
    for (uint32_t i = 0; i < tasks_.size(); ++i)
      drives_[i] |= underlying_drives_[i];
  }

  for (uint32_t i = 0; i < tasks_.size(); ++i) {
    Slot& slot = tasks_[i];
    if (!frames_[i].active) continue;
    // A task without bones is hidden by nothing.
    if (slot.bones.empty()) drives_[i] = 1;
    // The START frame is shown as START whatever happens on it; the change to RUN or STANDBY
    // comes with the next frame.
    const bool start_frame = slot.state == LIVE_TASK_START && slot.start_frame == frame;
    if (start_frame) continue;
    if (drives_[i] && slot.state != LIVE_TASK_RUN) {
      if (slot.state == LIVE_TASK_STANDBY) {
        const live_eval_context ctx = context(slot, frame, time, dt);
        slot.mcm->resume(slot.mcm, slot.task_data, &ctx);
      }
      change_state(i, LIVE_TASK_RUN, frame, time);
    } else if (!drives_[i] && slot.state != LIVE_TASK_STANDBY) {
      const live_eval_context ctx = context(slot, frame, time, dt);
      slot.mcm->standby(slot.mcm, slot.task_data, &ctx);
      change_state(i, LIVE_TASK_STANDBY, frame, time);
    }
  }

  Pose& out = poses_[1 - current_];
  const Pose& previous = poses_[current_];
  // Before the tracking tasks' blends too: a root no task drives keeps its last pose.
  if (!fallback_rotations_.empty()) fallback_rotations_[0] = previous.local_rotations[0];

  evaluate_tasks(frame, time, dt);

  out.root_translation = previous.root_translation;
  blend(frames_, floor_levels_, out.local_rotations, out.root_translation);

  forward_kinematics(out);

  current_ = 1 - current_;
}

namespace {

// Hints the cache lines of [data, data + bytes): a hint only, which never faults or reads.
inline void prefetch_bytes(const void* data, size_t bytes) {
  if (data == nullptr) return;
  const char* p = static_cast<const char*>(data);
  for (size_t offset = 0; offset < bytes; offset += 64)
    __builtin_prefetch(p + offset);
}

}  // namespace

void Scheduler::prefetch() const {
  prefetch_bytes(this, sizeof *this);
  prefetch_bytes(tasks_.data(), tasks_.size() * sizeof(Slot));
  prefetch_bytes(frames_.data(), frames_.size() * sizeof(TaskFrame));
  prefetch_bytes(map_.offsets.data(), map_.offsets.size() * sizeof(uint32_t));
  prefetch_bytes(map_.entries.data(), 2 * sizeof(BoneTaskMap::Entry) * tasks_.size());
  prefetch_bytes(floor_levels_.data(), floor_levels_.size());
}

void Scheduler::prefetch_tasks() const {
  for (const Slot& slot : tasks_) {
    // The generator's task object (its first lines) and instance: opaque, so only hinted at.
    prefetch_bytes(slot.task_data, 128);
    prefetch_bytes(slot.mcm, sizeof(live_mcm));
  }
}

void Scheduler::end_all(uint64_t frame, double time, double dt) {
  for (uint32_t i = 0; i < tasks_.size(); ++i) {
    if (tasks_[i].started && tasks_[i].state != LIVE_TASK_KILL) {
      end_task(i, LIVE_END_SHUTDOWN, frame, time, dt);
    }
  }
}

bool Scheduler::track_underlying(uint32_t task) {
  if (task >= tasks_.size()) return false;
  Slot& slot = tasks_[task];
  if (slot.tracks_underlying) return true;
  slot.tracks_underlying = true;
  slot.underlying = std::make_unique<Slot::Underlying>();
  slot.underlying->pose.resize(settings_.skeleton->bone_count());
  ++tracking_count_;
  // The order is rebuilt before the next evaluation (this one may be under way).
  tracking_order_.reserve(tracking_count_);
  tracking_order_dirty_ = true;
  const uint32_t bones = settings_.skeleton->bone_count();
  underlying_frames_.resize(frames_.size());
  underlying_drives_.resize(frames_.size());
  underlying_floor_.resize(bones);
  return true;
}

void Scheduler::order_tracking_tasks() {
  tracking_order_.clear();
  for (uint32_t t = 0; t < tasks_.size(); ++t)
    if (tasks_[t].tracks_underlying) tracking_order_.push_back(t);
  // Ascending priority; within one, the order the tasks were added (stable).
  std::stable_sort(tracking_order_.begin(), tracking_order_.end(), [&](uint32_t a, uint32_t b) {
    return frames_[a].priority < frames_[b].priority;
  });
  for (uint32_t rank = 0; rank < tracking_order_.size(); ++rank)
    tasks_[tracking_order_[rank]].tracking_rank = rank;
  tracking_order_dirty_ = false;
}

bool Scheduler::underlying_pose(uint32_t task, std::span<live_quat> rotations,
                                glm::vec3* root_translation) const {
  if (task >= tasks_.size()) return false;
  const Slot& slot = tasks_[task];
  if (!slot.tracks_underlying || rotations.size() != slot.bones.size()) return false;
  const Pose& under = slot.underlying->ready ? slot.underlying->pose : pose();
  for (size_t k = 0; k < slot.bones.size(); ++k)
    rotations[k] = under.local_rotations[slot.bones[k]];
  if (root_translation != nullptr) *root_translation = under.root_translation;
  return true;
}

bool Scheduler::underlying_snapshot(uint32_t task, live_pose_snapshot& out) const {
  if (task >= tasks_.size() || !tasks_[task].tracks_underlying) return false;
  const Slot& slot = tasks_[task];
  out = (slot.underlying->ready ? slot.underlying->pose : pose()).snapshot();
  return true;
}

void Scheduler::resolve_without(uint32_t task) {
  std::copy(frames_.begin(), frames_.end(), underlying_frames_.begin());
  underlying_frames_[task].active = false;
  // The tracking tasks evaluated after it have no output yet this frame.
  for (size_t rank = tasks_[task].tracking_rank + 1; rank < tracking_order_.size(); ++rank)
    underlying_frames_[tracking_order_[rank]].active = false;
  resolve(underlying_frames_, underlying_floor_, underlying_drives_);
}

void Scheduler::resolve(std::span<const TaskFrame> frames, std::span<int8_t> floor_levels,
                        std::span<uint8_t> drives) const {
  ResolveJob job;
  job.map = &map_;
  job.tasks = frames;
  job.floor_levels = floor_levels;
  job.task_drives = drives;
  job.run();
}

void Scheduler::blend(std::span<const TaskFrame> frames, std::span<const int8_t> floor_levels,
                      std::span<live_quat> rotations, glm::vec3& root_translation) {
  BlendJob job;
  job.mode = settings_.blend_mode;
  job.euler_order = settings_.euler_order;
  job.map = &map_;
  job.tasks = frames;
  job.floor_levels = floor_levels;
  job.rest_rotations = fallback_rotations_;
  job.rest_root_translation = root_translation;
  job.rotations = rotations;
  job.root_translation = &root_translation;
  job.scratch = &blend_scratch_;
  job.run();
}

void Scheduler::blend_without(uint32_t task, const Pose& previous) {
  // Again now that the tasks before it ran: one may have failed, which leaves it inactive.
  resolve_without(task);
  Slot::Underlying& under = *tasks_[task].underlying;
  under.pose.root_translation = previous.root_translation;
  blend(underlying_frames_, underlying_floor_, under.pose.local_rotations,
        under.pose.root_translation);
  forward_kinematics(under.pose);
  under.ready = true;
}

void Scheduler::bone_winners(uint32_t bone, std::vector<uint32_t>& out) const {
  out.clear();
  const int floor = floor_levels_[bone];
  for (uint32_t e = map_.offsets[bone]; e < map_.offsets[bone + 1]; ++e) {
    const uint32_t task = map_.entries[e].task;
    const TaskFrame& frame = frames_[task];
    if (frame.active && drives_[task] && frame.fade > 0.0f &&
        static_cast<int>(frame.priority) >= floor) {
      out.push_back(task);
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace live
