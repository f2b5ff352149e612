// The host extensions that tell about the scene and its tasks: live.host.scene/1 (where
// characters stand and face, and clip summaries, for decision scripts that plan with them) and
// live.host.task-status/1 (a generator's word on one of its tasks, for the timeline) and
// live.host.underlying-pose/2 (this frame's blend of the other tasks under a task).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "live/host/session.hpp"

namespace live {

const live_host_scene* Session::scene_extension() {
  static const live_host_scene extension = {&host_character_count, &host_get_character,
                                            &host_find_character, &host_get_clip_summary};
  return &extension;
}

uint32_t Session::host_character_count(const live_host* host) {
  return host == nullptr ? 0 : self(host).character_count();
}

live_status Session::host_get_character(const live_host* host, uint32_t index,
                                        live_scene_character* out) {
  if (host == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const Session& session = self(host);
  if (index >= session.character_count()) return LIVE_ERROR_NOT_FOUND;
  const Pose& pose = session.schedulers_[index]->pose();
  const glm::vec3 root = pose.root_translation;
  // The root's forward (+Z of the model, glTF's front) flattened onto the ground; the root's
  // world rotation is its local one.
  const glm::quat rotation = pose.local_rotations.empty() ? glm::quat(1.0f, 0.0f, 0.0f, 0.0f)
                                                          : to_glm(pose.local_rotations[0]);
  const glm::vec3 forward = rotation * glm::vec3(0.0f, 0.0f, 1.0f);
  double heading = 0.0;
  if (std::hypot(forward.x, forward.z) > 1e-6)
    heading = std::atan2(double(forward.x), double(forward.z)) * 180.0 / M_PI;
  if (heading <= -180.0) heading += 360.0;
  out->name = session.scene_.characters[index].name.c_str();
  out->position = {root.x, 0.0f, root.z};
  out->heading_deg = heading;
  out->root_height = root.y;
  out->bone_count = static_cast<uint32_t>(session.schedulers_[index]->skeleton().bone_count());
  return LIVE_OK;
}

live_status Session::host_find_character(const live_host* host, const char* name, uint32_t* index) {
  if (host == nullptr || name == nullptr || index == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const int found = self(host).scene_.character_index(name);
  if (found < 0) return LIVE_ERROR_NOT_FOUND;
  *index = static_cast<uint32_t>(found);
  return LIVE_OK;
}

live_status Session::host_get_clip_summary(const live_host* host, uint32_t character,
                                           const char* name, live_clip_summary* out) {
  if (host == nullptr || name == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const Session& session = self(host);
  if (character >= session.scene_.characters.size()) return LIVE_ERROR_NOT_FOUND;
  const Clip* clip = session.scene_.characters[character].character->library.find(name);
  if (clip == nullptr) return LIVE_ERROR_NOT_FOUND;
  out->name = clip->name.c_str();
  out->duration = double(clip->end_time()) - double(clip->start_time());
  out->root_displacement = {0.0f, 0.0f, 0.0f};
  // The root is the skeleton's bone 0; its translation track, first value to last.
  const Skeleton& skeleton = session.schedulers_[character]->skeleton();
  for (const Track& track : clip->tracks) {
    if (track.target != TrackTarget::translation || track.times.empty()) continue;
    if (track.bone >= clip->bone_names.size() ||
        clip->bone_names[track.bone] != skeleton.bone_name(0))
      continue;
    const size_t stride = track.interpolation == Interpolation::cubic_spline ? 9 : 3;
    const size_t first = track.interpolation == Interpolation::cubic_spline ? 3 : 0;
    const size_t last = (track.times.size() - 1) * stride + first;
    out->root_displacement = {track.values[last] - track.values[first],
                              track.values[last + 1] - track.values[first + 1],
                              track.values[last + 2] - track.values[first + 2]};
    break;
  }
  return LIVE_OK;
}

const live_host_task_status* Session::task_status_extension() {
  static const live_host_task_status extension = {&host_set_task_status};
  return &extension;
}

live_status Session::host_set_task_status(const live_host* host, const char* task_id,
                                          const char* text) {
  if (host == nullptr || task_id == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  if (session.find_task(task_id).first == nullptr) return LIVE_ERROR_NOT_FOUND;
  // One line: a status is shown in a bar of the timeline.
  std::string line = text != nullptr ? text : "";
  line = line.substr(0, std::min(line.find('\n'), size_t{200}));
  if (line.empty()) {
    session.task_status_.erase(task_id);
  } else {
    session.task_status_[task_id] = std::move(line);
  }
  ++session.task_status_version_;
  return LIVE_OK;
}

const live_host_task_control* Session::task_control_extension() {
  static const live_host_task_control extension = {&host_kill_task};
  return &extension;
}

live_status Session::host_kill_task(const live_host* host, const char* task_id) {
  if (host == nullptr || task_id == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  const auto [scheduler, task] = session.find_task(task_id);
  if (scheduler == nullptr) return LIVE_ERROR_NOT_FOUND;
  scheduler->kill(task, session.clock_time());
  return LIVE_OK;
}

const live_host_task_metric* Session::task_metric_extension() {
  static const live_host_task_metric extension = {&host_set_task_metric};
  return &extension;
}

live_status Session::host_set_task_metric(const live_host* host, const char* task_id,
                                          const char* name, double value) {
  if (host == nullptr || task_id == nullptr || name == nullptr || !std::isfinite(value))
    return LIVE_ERROR_INVALID_ARGUMENT;
  const std::string_view name_view(name);
  const bool well_formed = !name_view.empty() && name_view.size() <= 64 &&
                           std::all_of(name_view.begin(), name_view.end(), [](char c) {
                             return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
                           });
  if (!well_formed) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  // Known tasks report every frame: find them without allocating (a heterogeneous lookup).
  auto found = session.task_metrics_.find(std::string_view(task_id));
  if (found == session.task_metrics_.end()) {
    if (session.find_task(task_id).first == nullptr) return LIVE_ERROR_NOT_FOUND;
    found = session.task_metrics_.emplace(task_id, TaskMetrics{}).first;
  }
  for (auto& [metric, metric_value] : found->second) {
    if (metric == name_view) {
      metric_value = value;
      return LIVE_OK;
    }
  }
  found->second.emplace_back(std::string(name_view), value);
  return LIVE_OK;
}

const Session::TaskMetrics* Session::task_metrics(const std::string& task_id) const {
  const auto found = task_metrics_.find(task_id);
  return found == task_metrics_.end() ? nullptr : &found->second;
}

std::pair<Scheduler*, uint32_t> Session::find_task(const char* task_id) const {
  for (const auto& scheduler : schedulers_)
    for (uint32_t t = 0; t < scheduler->task_count(); ++t)
      if (scheduler->task_spec(t).id == task_id) return {scheduler.get(), t};
  return {nullptr, 0};
}

const live_host_underlying_pose* Session::underlying_pose_extension() {
  static const live_host_underlying_pose extension = {&host_track_underlying, &host_get_underlying,
                                                      &host_get_underlying_pose};
  return &extension;
}

live_status Session::host_track_underlying(const live_host* host, const char* task_id) {
  if (host == nullptr || task_id == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const auto [scheduler, task] = self(host).find_task(task_id);
  if (scheduler == nullptr) return LIVE_ERROR_NOT_FOUND;
  return scheduler->track_underlying(task) ? LIVE_OK : LIVE_ERROR_NOT_FOUND;
}

live_status Session::host_get_underlying(const live_host* host, const char* task_id,
                                         live_quat* rotations, uint32_t count,
                                         live_vec3* root_translation) {
  if (host == nullptr || task_id == nullptr || rotations == nullptr)
    return LIVE_ERROR_INVALID_ARGUMENT;
  const auto [scheduler, task] = self(host).find_task(task_id);
  if (scheduler == nullptr) return LIVE_ERROR_NOT_FOUND;
  if (count != scheduler->task_bones(task).size()) return LIVE_ERROR_INVALID_ARGUMENT;
  glm::vec3 root{0.0f};
  if (!scheduler->underlying_pose(task, std::span<live_quat>(rotations, count), &root)) {
    return LIVE_ERROR_NOT_FOUND;
  }
  if (root_translation != nullptr) *root_translation = to_live(root);
  return LIVE_OK;
}

live_status Session::host_get_underlying_pose(const live_host* host, const char* task_id,
                                              live_pose_snapshot* out) {
  if (host == nullptr || task_id == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const auto [scheduler, task] = self(host).find_task(task_id);
  if (scheduler == nullptr) return LIVE_ERROR_NOT_FOUND;
  return scheduler->underlying_snapshot(task, *out) ? LIVE_OK : LIVE_ERROR_NOT_FOUND;
}

const std::string* Session::task_status(const std::string& task_id) const {
  const auto found = task_status_.find(task_id);
  return found == task_status_.end() ? nullptr : &found->second;
}

}  // namespace live
