#include "live/host/session.hpp"

#include <live/cpp/params.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <iostream>

#include "live/host/version.hpp"

namespace live {

namespace {

// Names of things in single quotes, found values in double quotes (as JSON writes them).
std::string in_quotes(const std::string& text) {
  return "'" + text + "'";
}
std::string found(const std::string& text) {
  return "\"" + text + "\"";
}

// The edit distance between two names, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// "; did you mean 'RightForeArm'?" when a bone or group is close to `name`, else "".
std::string suggestion(const Skeleton& skeleton, const std::string& name) {
  // Close means a slip of the keyboard: one edit per four letters (case does not count).
  std::string best;
  size_t best_distance = std::max<size_t>(1, name.size() / 4) + 1;
  auto consider = [&](const std::string& candidate) {
    const size_t distance = edit_distance(name, candidate);
    if (distance < best_distance) {
      best_distance = distance;
      best = candidate;
    }
  };
  for (uint32_t b = 0; b < skeleton.bone_count(); ++b)
    consider(skeleton.bone_name(b));
  for (const BoneGroup& group : skeleton.groups())
    consider(group.name);
  return best.empty() ? "" : "; did you mean " + in_quotes(best) + "?";
}

std::string character_names(const Scene& scene) {
  std::string names;
  for (const SceneCharacter& c : scene.characters)
    names += (names.empty() ? "" : ", ") + c.name;
  return names;
}

}  // namespace

Session::Session(Scene scene, const PluginRegistry& plugins, SessionSettings settings, LogSink log)
    : scene_(std::move(scene)), plugins_(plugins), settings_(settings), log_(std::move(log)) {
  host_.abi_version = LIVE_ABI_VERSION_INIT;
  host_.host_data = this;
  host_.name = "LIVE";
  host_.version = kVersion;
  host_.get_extension = &host_get_extension;
  host_.log = &host_log;
  host_.get_skeleton = &host_get_skeleton;
  host_.get_previous_pose = &host_get_previous_pose;
  host_.object_count = &host_object_count;
  host_.get_object = &host_get_object;
  host_.find_object = &host_find_object;
  host_.get_clock = &host_get_clock;
  character_extension_.get_bone_properties = &host_get_bone_properties;
  character_extension_.clip_count = &host_clip_count;
  character_extension_.get_clip = &host_get_clip;
  character_extension_.find_clip = &host_find_clip;

  characters_.reserve(scene_.characters.size());
  // Stepped one after the other (step()), the schedulers share one set of task buffers.
  const auto step_buffers = std::make_shared<StepBuffers>();
  for (uint32_t i = 0; i < scene_.characters.size(); ++i) {
    const SceneCharacter& character = scene_.characters[i];
    characters_.push_back(live_character{i, character.name.c_str(), &character.skeleton->c_view(),
                                         to_live(character.rest_root_translation)});
    Scheduler::Settings scheduler;
    scheduler.skeleton = character.skeleton;
    scheduler.character_index = i;
    scheduler.rest_root_translation = character.rest_root_translation;
    scheduler.blend_mode = settings_.blend_mode;
    scheduler.euler_order = settings_.euler_order;
    scheduler.step_buffers = step_buffers;
    schedulers_.push_back(std::make_unique<Scheduler>(scheduler));
  }
}

Session::~Session() {
  finish();
  schedulers_.clear();  // every task has ended before its generator goes
  for (auto& [key, mcm] : instances_)
    mcm->destroy(mcm);
}

void Session::log(live_log_level level, const std::string& message) const {
  if (log_) {
    log_(level, message);
  } else if (level >= LIVE_LOG_WARNING) {
    std::cerr << (level == LIVE_LOG_ERROR ? "error: " : "warning: ") << message << "\n";
  }
}

Result<const live_mcm*> Session::instance(uint32_t character, const std::string& mcm_id) {
  const auto key = std::make_pair(character, mcm_id);
  if (auto found = instances_.find(key); found != instances_.end()) return found->second;
  const PluginRegistry::McmRef ref = plugins_.find_mcm(mcm_id);
  if (ref.descriptor == nullptr) {
    return Error{
        "expected one of the loaded MCMs (" + plugins_.mcm_ids() + "), found " + found(mcm_id),
        "mcm"};
  }
  live_error error{};
  const live_mcm* mcm = ref.plugin->mcm_factory->create(
      ref.plugin->mcm_factory, &host_, mcm_id.c_str(), &characters_[character], &error);
  if (mcm == nullptr) {
    return Error{"MCM " + in_quotes(mcm_id) + " could not be created for character " +
                     in_quotes(scene_.characters[character].name) + ": " +
                     (error.message[0] != '\0' ? error.message : "no reason given"),
                 "mcm"};
  }
  instances_.emplace(key, mcm);
  return mcm;
}

Result<Session::Resolved> Session::resolve(const TaskSpec& spec) {
  Resolved resolved;
  if (!spec.character.empty()) {
    const int index = scene_.character_index(spec.character);
    if (index < 0) {
      return Error{"expected a character of the scene (" + character_names(scene_) + "), found " +
                       found(spec.character),
                   "character"};
    }
    resolved.character = static_cast<uint32_t>(index);
  }
  if (!std::isfinite(spec.start) || spec.start < 0) {
    return Error{"expected a start time of 0 s or more", "start"};
  }
  if (!(spec.end > spec.start)) {
    return Error{"expected an end after the start (" + sdk::format_number(spec.start) +
                     " s), found " + sdk::format_number(spec.end) + " s",
                 "end"};
  }
  if (!std::isfinite(spec.fade_in) || spec.fade_in < 0) {
    return Error{"expected a fade of 0 s or more", "fade_in"};
  }
  if (!std::isfinite(spec.fade_out) || spec.fade_out < 0) {
    return Error{"expected a fade of 0 s or more", "fade_out"};
  }
  if (spec.weight.needs_end() && !std::isfinite(spec.end)) {
    return Error{std::string("the weight shape '") + weight_shape_name(spec.weight.shape) +
                     "' is placed on the task's normalised time, so the task needs an end",
                 "weight.shape"};
  }
  const Skeleton& skeleton = *scene_.characters[resolved.character].skeleton;
  if (spec.bones.empty()) return Error{"expected at least one bone or group", "bones"};
  size_t unknown = 0;
  auto bones = skeleton.resolve(spec.bones, &unknown);
  if (!bones) {
    return Error{"expected a bone or group of " +
                     in_quotes(scene_.characters[resolved.character].name) + ", found " +
                     found(spec.bones[unknown]) + suggestion(skeleton, spec.bones[unknown]),
                 "bones[" + std::to_string(unknown) + "]"};
  }
  resolved.bones = std::move(bones.value());

  auto mcm = instance(resolved.character, spec.mcm);
  if (!mcm) return mcm.error();
  resolved.mcm = mcm.value();

  const live_mcm_descriptor& descriptor = *resolved.mcm->descriptor;
  const live_param_set& params = spec.params.c_set();
  live_error error{};
  live_status status =
      sdk::check_param_set(descriptor.params, descriptor.param_count, &params, &error);
  if (status == LIVE_OK) {
    const live_task_info info{spec.id.c_str(),
                              static_cast<uint32_t>(resolved.bones.size()),
                              resolved.bones.data(),
                              spec.start,
                              spec.end,
                              static_cast<uint32_t>(spec.priority),
                              spec.fade_in,
                              spec.fade_out};
    status = resolved.mcm->validate_task(resolved.mcm, &info, &params, &error);
  }
  if (status == LIVE_ERROR_INVALID_PARAMETER) {
    auto pending = pending_clip(resolved.character, spec, descriptor, error.param);
    if (!pending) return pending.error();
    if (pending.value()) status = LIVE_OK;
  }
  if (status != LIVE_OK) {
    const std::string message =
        error.message[0] != '\0' ? error.message : "refused without a reason";
    const std::string where =
        error.param[0] != '\0' ? "params." + std::string(error.param) : "params";
    return Error{"MCM " + in_quotes(spec.mcm) + " refused: " + message, where};
  }
  return resolved;
}

Result<TaskRef> Session::add_task(const TaskSpec& spec) {
  auto resolved = resolve(spec);
  if (!resolved) return resolved.error();
  Resolved& r = resolved.value();
  const uint32_t index = schedulers_[r.character]->add_task(spec, std::move(r.bones), r.mcm);
  return TaskRef{r.character, index};
}

void Session::kill(TaskRef task, double time) {
  schedulers_[task.character]->kill(task.task, time);
}

void Session::step() {
  clock_frame_ = next_frame_;
  const double time = static_cast<double>(next_frame_) / settings_.fps;
  // With many characters, the first touch of each scheduler's state (its tasks, their map, the
  // generators' task objects) is a cache miss, one after another. Hinted two characters ahead
  // (the scheduler's own state) and one ahead (the task objects, whose addresses that state
  // holds), the misses overlap with the work of the characters before (1.15x at 1000 characters
  // in bench_playback).
  const size_t count = schedulers_.size();
  for (size_t i = 0; i < count; ++i) {
    if (i + 2 < count) schedulers_[i + 2]->prefetch();
    if (i + 1 < count) schedulers_[i + 1]->prefetch_tasks();
    schedulers_[i]->step(next_frame_, time, dt());
  }
  for (Recording& recording : recordings_) {
    if (recording.stored) continue;
    // Half a frame of slack, as the recorder has for its own bounds.
    if (time <= recording.stop + 0.5 / settings_.fps)
      recording.recorder.capture(time, schedulers_[recording.character]->pose().snapshot());
    if (recording.recorder.finished(time) || time >= recording.stop) store(recording);
  }
  ++next_frame_;
}

void Session::finish() {
  for (auto& scheduler : schedulers_)
    scheduler->end_all(frame(), time(), dt());
  for (Recording& recording : recordings_)
    if (!recording.stored) store(recording);
}

Result<size_t> Session::add_recording(const RecordSpec& spec) {
  int character = 0;
  if (!spec.character.empty()) {
    character = scene_.character_index(spec.character);
    if (character < 0)
      return Error{"no character is named \"" + spec.character + "\"", "character"};
  }
  const Skeleton& skeleton = *scene_.characters[character].skeleton;
  std::vector<uint32_t> bones;
  if (spec.bones.empty()) {
    for (uint32_t b = 0; b < skeleton.bone_count(); ++b)
      bones.push_back(b);
  } else {
    size_t unknown = 0;
    auto resolved = skeleton.resolve(spec.bones, &unknown);
    if (!resolved)
      return Error{"no bone or group is named \"" + spec.bones[unknown] + "\"" +
                       suggestion(skeleton, spec.bones[unknown]),
                   "bones[" + std::to_string(unknown) + "]"};
    bones = std::move(resolved.value());
  }
  if (spec.clip.empty()) return Error{"a recording needs a clip name", "clip"};
  const Character& model = *scene_.characters[character].character;
  if (model.library.find(spec.clip) != nullptr)
    return Error{"character \"" + scene_.characters[character].name +
                     "\" already has a clip named \"" + spec.clip + "\"",
                 "clip"};
  for (const Recording& other : recordings_)
    if (other.character == static_cast<uint32_t>(character) &&
        other.recorder.clip_name() == spec.clip)
      return Error{"another recording already makes clip \"" + spec.clip + "\"", "clip"};
  if (!(spec.start >= 0.0) || !(spec.end > spec.start))
    return Error{"a recording needs 0 <= start < end", "end"};
  recordings_.push_back(
      Recording{static_cast<uint32_t>(character),
                ClipRecorder(skeleton, std::move(bones), spec.clip, spec.start, spec.end,
                             settings_.fps, scene_.characters[character].position),
                false, kOpenEnd, std::string()});
  return recordings_.size() - 1;
}

const Clip* Session::recorded_clip(size_t recording) const {
  const Recording& r = recordings_[recording];
  if (!r.stored) return nullptr;
  return scene_.characters[r.character].character->library.find(r.recorder.clip_name());
}

void Session::store(Recording& recording) {
  recording.stored = true;
  auto clip = recording.recorder.make_clip();
  if (!clip) {
    log(LIVE_LOG_WARNING, clip.error().message);
    return;
  }
  Character& character = *scene_.characters[recording.character].character;
  const size_t frames = recording.recorder.frames();
  if (Status added = character.library.add(std::move(clip.value())); !added) {
    log(LIVE_LOG_ERROR, added.error().message);
    return;
  }
  log(LIVE_LOG_INFO, "recorded clip \"" + recording.recorder.clip_name() + "\" of " +
                         scene_.characters[recording.character].name + ": " +
                         std::to_string(frames) + " frames");
}

Session& Session::self(const live_host* host) {
  return *static_cast<Session*>(host->host_data);
}

Result<bool> Session::pending_clip(uint32_t character, const TaskSpec& spec,
                                   const live_mcm_descriptor& descriptor,
                                   const char* refused) const {
  const live_param_info* info = nullptr;
  for (uint32_t p = 0; p < descriptor.param_count; ++p)
    if (std::strcmp(descriptor.params[p].id, refused) == 0) info = &descriptor.params[p];
  if (info == nullptr || info->hint != LIVE_PARAM_HINT_CLIP || info->type != LIVE_PARAM_STRING)
    return false;
  const ParamSet::Value* value = spec.params.find(info->id);
  if (value == nullptr || value->text.empty()) return false;
  // A clip the library holds was refused for another reason: the generator's word stands.
  if (scene_.characters[character].character->library.find(value->text) != nullptr) return false;
  const Scheduler& scheduler = *schedulers_[character];
  for (uint32_t t = 0; t < scheduler.task_count(); ++t) {
    const TaskSpec& recorder = scheduler.task_spec(t);
    const live_mcm_descriptor* recorder_mcm = plugins_.find_mcm(recorder.mcm).descriptor;
    if (recorder_mcm == nullptr) continue;
    for (uint32_t p = 0; p < recorder_mcm->param_count; ++p) {
      const live_param_info& declared = recorder_mcm->params[p];
      if (declared.hint != LIVE_PARAM_HINT_NEW_CLIP || declared.type != LIVE_PARAM_STRING) continue;
      const ParamSet::Value* recorded = recorder.params.find(declared.id);
      if (recorded == nullptr || recorded->text != value->text) continue;
      // The clip is in the library at the end of the recording task's last frame.
      if (std::isfinite(recorder.end) && spec.start > recorder.end) return true;
      std::string why = "clip " + in_quotes(value->text) + " is recorded by task " +
                        in_quotes(recorder.id) + " until ";
      why += std::isfinite(recorder.end) ? sdk::format_number(recorder.end) + " s" : "its open end";
      why += "; a task that plays it must start after that, found a start at ";
      why += sdk::format_number(spec.start);
      why += " s";
      return Error{std::move(why), std::string("params.") + info->id};
    }
  }
  return false;
}

const void* Session::host_get_extension(const live_host* host, const char* extension_id) {
  if (host == nullptr || extension_id == nullptr) return nullptr;
  if (std::strcmp(extension_id, LIVE_HOST_CHARACTER_ID) == 0)
    return &self(host).character_extension_;
  if (std::strcmp(extension_id, LIVE_HOST_RECORDING_ID) == 0) return recording_extension();
  if (std::strcmp(extension_id, LIVE_HOST_SCENE_ID) == 0) return scene_extension();
  if (std::strcmp(extension_id, LIVE_HOST_TASK_STATUS_ID) == 0) return task_status_extension();
  if (std::strcmp(extension_id, LIVE_HOST_TASK_METRIC_ID) == 0) return task_metric_extension();
  if (std::strcmp(extension_id, LIVE_HOST_TASK_CONTROL_ID) == 0) return task_control_extension();
  if (std::strcmp(extension_id, LIVE_HOST_UNDERLYING_POSE_ID) == 0)
    return underlying_pose_extension();
  return nullptr;
}

// The host's enums are handed to plugins by value: they must match the SDK's.
static_assert(static_cast<uint32_t>(JointLimit::Kind::swing_twist) == LIVE_JOINT_LIMIT_SWING_TWIST);
static_assert(static_cast<uint32_t>(JointLimit::Kind::euler) == LIVE_JOINT_LIMIT_EULER);
static_assert(static_cast<uint32_t>(EulerOrder::ZYX) == LIVE_EULER_ZYX);
static_assert(static_cast<uint32_t>(EulerOrder::YZX) == LIVE_EULER_YZX);
static_assert(static_cast<uint32_t>(TrackTarget::scale) == LIVE_TRACK_SCALE);
static_assert(static_cast<uint32_t>(Interpolation::cubic_spline) ==
              LIVE_INTERPOLATION_CUBIC_SPLINE);

live_status Session::host_get_bone_properties(const live_host* host, uint32_t character,
                                              uint32_t bone, live_bone_properties* out) {
  if (host == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  if (character >= session.scene_.characters.size()) return LIVE_ERROR_NOT_FOUND;
  const Character& model = *session.scene_.characters[character].character;
  if (bone >= model.bone_properties.size()) return LIVE_ERROR_NOT_FOUND;
  const BoneProperties& p = model.bone_properties[bone];
  live_bone_properties c{};
  c.mass = p.mass;
  c.stiffness = p.stiffness;
  c.damping = p.damping;
  c.limit_kind = static_cast<uint32_t>(p.limit.kind);
  c.twist_axis = to_live(p.limit.twist_axis);
  c.swing_max = p.limit.swing_max;
  c.twist_min = p.limit.twist_min;
  c.twist_max = p.limit.twist_max;
  c.euler_order = static_cast<uint32_t>(p.limit.order);
  for (int axis = 0; axis < 3; ++axis) {
    c.euler_min[axis] = p.limit.euler_min[axis];
    c.euler_max[axis] = p.limit.euler_max[axis];
  }
  c.shape = static_cast<uint32_t>(p.shape);
  c.shape_size = to_live(p.shape_size);
  c.shape_center = to_live(p.shape_center);
  *out = c;
  return LIVE_OK;
}

uint32_t Session::host_clip_count(const live_host* host, uint32_t character) {
  if (host == nullptr) return 0;
  Session& session = self(host);
  if (character >= session.scene_.characters.size()) return 0;
  return static_cast<uint32_t>(session.scene_.characters[character].character->library.size());
}

live_status Session::host_get_clip(const live_host* host, uint32_t character, uint32_t index,
                                   live_clip_view* out) {
  if (host == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  if (character >= session.scene_.characters.size()) return LIVE_ERROR_NOT_FOUND;
  const ClipLibrary& library = session.scene_.characters[character].character->library;
  if (index >= library.size()) return LIVE_ERROR_NOT_FOUND;
  return session.clip_view(character, library.at(index), out);
}

live_status Session::host_find_clip(const live_host* host, uint32_t character, const char* name,
                                    live_clip_view* out) {
  if (host == nullptr || out == nullptr || name == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  if (character >= session.scene_.characters.size()) return LIVE_ERROR_NOT_FOUND;
  const Clip* clip = session.scene_.characters[character].character->library.find(name);
  if (clip == nullptr) return LIVE_ERROR_NOT_FOUND;
  return session.clip_view(character, *clip, out);
}

live_status Session::clip_view(uint32_t character, const Clip& clip, live_clip_view* out) {
  auto [it, inserted] = clip_views_.try_emplace(&clip);
  if (inserted) {
    const Skeleton& skeleton = *scene_.characters[character].skeleton;
    for (const Track& track : clip.tracks) {
      live_track_view view{};
      const std::string& name = clip.bone_names[track.bone];
      const auto bone = skeleton.find_bone(name);
      view.bone = bone ? *bone : LIVE_NO_BONE;
      view.bone_name = name.c_str();
      view.target = static_cast<uint32_t>(track.target);
      view.interpolation = static_cast<uint32_t>(track.interpolation);
      view.key_count = static_cast<uint32_t>(track.times.size());
      view.times = track.times.data();
      view.values = track.values.data();
      it->second.push_back(view);
    }
  }
  live_clip_view view{};
  view.name = clip.name.c_str();
  view.start_time = clip.start_time();
  view.end_time = clip.end_time();
  view.frame_rate = clip.frame_rate;
  view.track_count = static_cast<uint32_t>(it->second.size());
  view.tracks = it->second.data();
  *out = view;
  return LIVE_OK;
}

void Session::host_log(const live_host* host, uint32_t level, const char* message) {
  if (host == nullptr || message == nullptr) return;
  const uint32_t clamped = level > LIVE_LOG_ERROR ? static_cast<uint32_t>(LIVE_LOG_ERROR) : level;
  self(host).log(static_cast<live_log_level>(clamped), message);
}

const live_skeleton* Session::host_get_skeleton(const live_host* host, uint32_t character) {
  if (host == nullptr) return nullptr;
  Session& session = self(host);
  if (character >= session.characters_.size()) return nullptr;
  return session.characters_[character].skeleton;
}

live_status Session::host_get_previous_pose(const live_host* host, uint32_t character,
                                            live_pose_snapshot* out) {
  if (host == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  Session& session = self(host);
  if (character >= session.schedulers_.size()) return LIVE_ERROR_NOT_FOUND;
  // During a step, the scheduler's latest pose is the previous frame's.
  *out = session.schedulers_[character]->pose().snapshot();
  return LIVE_OK;
}

uint32_t Session::host_object_count(const live_host* host) {
  return host == nullptr ? 0 : static_cast<uint32_t>(self(host).scene_.objects.size());
}

static void fill_object(const SceneObject& o, double time, live_scene_object* out) {
  out->name = o.name.c_str();
  out->shape = o.shape;
  out->size = to_live(o.size);
  for (int i = 0; i < 4; ++i)
    out->color[i] = o.color[i];
  out->position = to_live(o.position_at(time));
  out->rotation = to_live(o.rotation);
}

live_status Session::host_get_object(const live_host* host, uint32_t index,
                                     live_scene_object* out) {
  if (host == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const Scene& scene = self(host).scene_;
  if (index >= scene.objects.size()) return LIVE_ERROR_NOT_FOUND;
  fill_object(scene.objects[index], self(host).clock_time(), out);
  return LIVE_OK;
}

live_status Session::host_find_object(const live_host* host, const char* name,
                                      live_scene_object* out) {
  if (host == nullptr || name == nullptr || out == nullptr) return LIVE_ERROR_INVALID_ARGUMENT;
  const SceneObject* o = self(host).scene_.find_object(name);
  if (o == nullptr) return LIVE_ERROR_NOT_FOUND;
  fill_object(*o, self(host).clock_time(), out);
  return LIVE_OK;
}

void Session::host_get_clock(const live_host* host, live_clock* out) {
  if (host == nullptr || out == nullptr) return;
  const Session& session = self(host);
  out->frame = session.clock_frame_;
  out->fps = session.settings_.fps;
  out->time = static_cast<double>(session.clock_frame_) / session.settings_.fps;
}

}  // namespace live
