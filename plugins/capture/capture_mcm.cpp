// The capture MCM: real-time motion capture. A source of device input (a 3D mouse read through
// hidapi, or a replay file of one, or of a tracker) drives bones: each sensor of the source is
// mapped to a bone by the `sensors` parameter. A 3D mouse is rate control (its axes are
// velocities, integrated into the bone's rotation and the root's position); a tracker is absolute
// (each reading relative to the one at calibration, applied to the bone's pose of then). The task
// may record its bones into a clip of the character's library through the host's recording
// service (live.host.recording/1).
//
// The plugin also offers live.device-factory/1, so that `live devices` lists what hidapi sees and
// records a device's raw reports into a replay file.
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hid_devices.hpp"
#include "motion.hpp"
#include "replay.hpp"
#include "spacemouse.hpp"

namespace {

namespace capture = live::capture;

constexpr double kPi = 3.14159265358979323846;
constexpr double kOnes6[6] = {1, 1, 1, 1, 1, 1};
constexpr const char* kAxesChoices[] = {"world", "parent", "bone"};

constexpr live_param_info kParams[] = {
    live::sdk::param::text("device", "Device",
                           "The 3D mouse to read: empty for the first one found, a path "
                           "(\"/dev/hidraw3\") or vendor:product in hex (\"256f:c635\"), as "
                           "`live devices` lists them.",
                           ""),
    live::sdk::param::text("replay", "Replay",
                           "A replay file (from `live devices record`, or written by hand) played "
                           "instead of a live device, its times counted from the task's start.",
                           "", LIVE_PARAM_HINT_FILE),
    live::sdk::param::texts("sensors", "Sensors",
                            "The bone each sensor drives, in the source's sensor order (a 3D mouse "
                            "has one; a tracker one per sensor); an empty entry leaves a sensor "
                            "unused. Empty: sensor 0 drives the task's first bone.",
                            0, capture::kMaxSensors, LIVE_PARAM_HINT_BONE),
    live::sdk::param::choice("axes", "Axes",
                             "The frame the device's axes act in: world, the bone's parent, or "
                             "the bone itself.",
                             kAxesChoices, 3, "world"),
    live::sdk::param::number("rotation_speed", "Rotation speed",
                             "3D mouse: the turning speed at full deflection.", 0, 3600, 90,
                             "deg/s"),
    live::sdk::param::number("translation_speed", "Translation speed",
                             "3D mouse: the root's speed at full deflection (a bone other than the "
                             "root only turns).",
                             0, 100, 0.5, "m/s"),
    live::sdk::param::number("dead_zone", "Dead zone",
                             "3D mouse: the fraction of full deflection read as no motion, so that "
                             "a resting hand does not drift.",
                             0, 0.99, 0.05, ""),
    live::sdk::param::number("full_scale", "Full scale",
                             "3D mouse: the raw axis value of full deflection.", 1, 32767, 350,
                             "counts"),
    live::sdk::param::numbers("axis_scale", "Axis scale",
                              "3D mouse: a factor per LIVE axis [tx, ty, tz, rx, ry, rz]; -1 "
                              "flips an axis, 0 locks it.",
                              6, 1, 1, -10, 10, kOnes6, 6, ""),
    live::sdk::param::number("position_scale", "Position scale",
                             "Tracker: metres per unit of the tracker's positions (0.01 for "
                             "centimetres).",
                             0, 1000, 1, ""),
    live::sdk::param::text("record", "Record",
                           "A clip name: the task's bones are recorded from its start to its end "
                           "into this new clip of the character's library.",
                           "", LIVE_PARAM_HINT_NEW_CLIP),
    live::sdk::param::integer("record_button", "Record button",
                              "3D mouse: a button (0 = the first) that starts and stops a "
                              "recording instead, one clip per take (record, record_2, ...; the "
                              "task's id when record is empty); -1 for none.",
                              -1, 31, -1),
    live::sdk::param::text("save", "Save",
                           "With record: also write the clip to this .glb or .bvh file when the "
                           "run is done.",
                           "", LIVE_PARAM_HINT_FILE),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.capture", "Motion capture", "LIVE", "1.0.0",
    "Drives bones from input devices (3D mice through hidapi, trackers, replay files) and "
    "records them into clips."};

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

bool ends_with(const std::string& text, const char* suffix) {
  const size_t n = std::strlen(suffix);
  return text.size() > n && text.compare(text.size() - n, n, suffix) == 0;
}

using live::sdk::find_bone;

using live::sdk::task_slot;

capture::Axes axes_of(const char* text) {
  if (std::strcmp(text, "parent") == 0) return capture::Axes::parent;
  if (std::strcmp(text, "bone") == 0) return capture::Axes::bone;
  return capture::Axes::world;
}

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

glm::dquat rotation_of(const live_mat4& m) {
  const glm::dmat3 r(m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]);
  return glm::normalize(glm::quat_cast(r));
}

// One sensor driving one bone.
struct Slot {
  uint32_t sensor = 0;
  uint32_t bone = 0;
  uint32_t view = 0;  // the bone's place in the task's pose view
  int32_t parent = -1;
};

// The slots the `sensors` value asks for, or why not.
std::string resolve_slots(const live_skeleton& skeleton, const live_task_info& task,
                          const live_param_value& sensors, uint32_t source_sensors,
                          std::vector<Slot>& slots) {
  slots.clear();
  if (sensors.text_count == 0) {
    if (task.bone_count > 0) {
      slots.push_back(Slot{0, task.bones[0], 0, skeleton.parents[task.bones[0]]});
    }
    return "";
  }
  if (sensors.text_count > source_sensors) {
    return "expected at most " + std::to_string(source_sensors) + " entries (the source has " +
           std::to_string(source_sensors) + (source_sensors == 1 ? " sensor" : " sensors") +
           "), found " + std::to_string(sensors.text_count);
  }
  for (uint32_t i = 0; i < sensors.text_count; ++i) {
    const std::string name = sensors.texts[i];
    if (name.empty()) continue;
    const std::string where = "sensors[" + std::to_string(i) + "]: ";
    const int bone = find_bone(skeleton, name.c_str());
    if (bone < 0) return where + "expected a bone of the character, found \"" + name + "\"";
    const int view = task_slot(task, static_cast<uint32_t>(bone));
    if (view < 0) {
      return where + "the bone " + quoted(name) +
             " is not among the task's bones; the task's bones must include every mapped bone";
    }
    for (const Slot& other : slots) {
      if (other.bone == static_cast<uint32_t>(bone)) {
        return where + "the bone " + quoted(name) + " is already driven by sensor " +
               std::to_string(other.sensor);
      }
    }
    slots.push_back(
        Slot{i, static_cast<uint32_t>(bone), static_cast<uint32_t>(view), skeleton.parents[bone]});
  }
  return "";
}

// Everything a task needs, checked and read at its start.
struct TaskSetup {
  std::string id;
  uint32_t character = 0;
  capture::DeviceKind kind = capture::DeviceKind::spacemouse;
  std::unique_ptr<capture::Replay> replay;     // a replay source, or
  std::unique_ptr<capture::HidReader> reader;  // a live one
  std::string device_name;
  uint32_t sensor_count = 1;
  std::vector<Slot> slots;
  uint32_t view_bone_count = 0;
  std::vector<uint32_t> task_bones;
  capture::Axes axes = capture::Axes::world;
  capture::RateSettings rate;
  double position_scale = 1.0;
  std::string record;
  int record_button = -1;
  const live_host_recording* recording = nullptr;
};

class CaptureTask final : public live::sdk::Task {
 public:
  CaptureTask(const live::sdk::Host& host, TaskSetup setup)
      : host_(host),
        setup_(std::move(setup)),
        locals_(setup_.slots.size()),
        parent_world_(setup_.slots.size()),
        calibrations_(setup_.slots.size()),
        calibrated_(setup_.slots.size(), false),
        sensor_rotations_(setup_.sensor_count),
        sensor_positions_(setup_.sensor_count),
        has_reading_(setup_.sensor_count, false) {
    for (size_t k = 0; k < setup_.slots.size(); ++k) {
      if (setup_.slots[k].bone == 0) root_slot_ = static_cast<int>(k);
    }
  }

  // Begins the whole-task recording, if asked; false with the reason when the host refuses.
  bool begin_task_recording(const live_task_info& task, const live_eval_context& context,
                            const std::string& save, std::string& why) {
    if (setup_.record.empty() || setup_.record_button >= 0) return true;
    return begin_recording(setup_.record, context.time, task.end, save, why);
  }

  // Says where the input comes from, or why there is none yet (`said`: what the reader found).
  void announce(bool found, const std::string& said) {
    if (!found) {
      connected_ = false;
      ever_connected_ = false;
      log(LIVE_LOG_WARNING, "%s; the task holds its bones' pose until one is plugged in",
          said.c_str(), 0.0);
      return;
    }
    log(LIVE_LOG_INFO, setup_.replay ? "replaying %s" : "reading %s", setup_.device_name.c_str(),
        0.0);
  }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override {
    if (pose.bone_count != setup_.view_bone_count ||
        (pose.bone_count > 0 && pose.rotations == nullptr)) {
      return error.failed("the pose view does not hold the task's bones");
    }
    const double now = context.task_time;
    if (!started_) {
      // The bones start from the pose they have now: what the view holds on entry.
      for (size_t k = 0; k < setup_.slots.size(); ++k)
        locals_[k] = glm::normalize(to_dquat(pose.rotations[setup_.slots[k].view]));
      if (pose.root_translation != nullptr) {
        root_ = glm::dvec3(pose.root_translation->x, pose.root_translation->y,
                           pose.root_translation->z);
      }
      last_time_ = now;
      started_ = true;
    }
    update_parents();
    context_ = &context;
    if (setup_.replay) {
      const capture::Replay& replay = *setup_.replay;
      // A small slack: a report stamped at a frame's time belongs to that frame.
      while (cursor_ < replay.events.size() && replay.events[cursor_].time <= now + 1e-9) {
        const capture::ReplayEvent& event = replay.events[cursor_++];
        advance(event.time);
        switch (event.kind) {
          case capture::EventKind::report:
            apply_report(replay.report(event), event.size, event.time);
            break;
          case capture::EventKind::reading: {
            const double* v = replay.reading(event);
            if (connected_ && event.sensor < setup_.sensor_count) {
              sensor_positions_[event.sensor] = glm::dvec3(v[0], v[1], v[2]);
              sensor_rotations_[event.sensor] = glm::dquat(v[6], v[3], v[4], v[5]);
              has_reading_[event.sensor] = true;
            }
            break;
          }
          case capture::EventKind::unplug:
            unplugged(event.time);
            break;
          case capture::EventKind::replug:
            replugged(event.time, nullptr);
            break;
        }
      }
    } else if (setup_.reader) {
      // Live reports are taken at the frame that reads them.
      advance(now);
      setup_.reader->drain([&](const capture::LiveEvent& event) {
        switch (event.kind) {
          case capture::EventKind::report:
            apply_report(event.data, event.size, now);
            break;
          case capture::EventKind::unplug:
            unplugged(now);
            break;
          case capture::EventKind::replug:
            replugged(now, reinterpret_cast<const char*>(event.data));
            break;
          default:
            break;
        }
      });
    }
    advance(now);
    catching_up_ = false;
    if (setup_.kind == capture::DeviceKind::tracker) track();
    for (size_t k = 0; k < setup_.slots.size(); ++k) {
      const glm::dquat q = glm::normalize(locals_[k]);
      pose.rotations[setup_.slots[k].view] =
          live_quat{static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                    static_cast<float>(q.w)};
    }
    if (root_slot_ >= 0 && pose.root_translation != nullptr) {
      *pose.root_translation = live_vec3{static_cast<float>(root_.x), static_cast<float>(root_.y),
                                         static_cast<float>(root_.z)};
    }
    last_evaluated_ = context.time;
    evaluated_ = true;
    context_ = nullptr;
    return LIVE_OK;
  }

  // The bones do not move while others hold them; when the task comes back, what the device did
  // meanwhile is read (its axes, its buttons) but not integrated.
  void resume(const live_eval_context&) override { catching_up_ = true; }

  void end(live_end_reason, const live_eval_context& context) override {
    if (recording_active_) end_recording(evaluated_ ? last_evaluated_ : context.time - 1.0);
    if (setup_.reader && setup_.reader->dropped() > 0) {
      log(LIVE_LOG_WARNING, "%s", "reports were dropped while the task was held in STANDBY", 0.0);
    }
  }

 private:
  // The parents' world rotations, from the previous frame's pose.
  void update_parents() {
    live_pose_snapshot snapshot{};
    const bool have =
        host_.previous_pose(setup_.character, snapshot) && snapshot.world_matrices != nullptr;
    for (size_t k = 0; k < setup_.slots.size(); ++k) {
      const int32_t parent = setup_.slots[k].parent;
      parent_world_[k] = have && parent >= 0 && static_cast<uint32_t>(parent) < snapshot.bone_count
                             ? rotation_of(snapshot.world_matrices[parent])
                             : glm::dquat(1.0, 0.0, 0.0, 0.0);
    }
  }

  // Integrates the 3D mouse's velocities from the last time to `time` (task seconds).
  void advance(double time) {
    const double dt = time - last_time_;
    if (!(dt > 0.0)) return;
    last_time_ = time;
    if (setup_.kind != capture::DeviceKind::spacemouse || !connected_ || catching_up_) return;
    const capture::Velocity velocity = capture::velocity_of(state_, setup_.rate);
    for (size_t k = 0; k < setup_.slots.size(); ++k) {
      locals_[k] = capture::integrate_rotation(locals_[k], velocity.angular, dt, setup_.axes,
                                               parent_world_[k]);
      if (static_cast<int>(k) == root_slot_) {
        root_ = capture::integrate_translation(root_, velocity.linear, dt, setup_.axes,
                                               parent_world_[k] * locals_[k]);
      }
    }
  }

  void apply_report(const uint8_t* data, size_t size, double time) {
    if (setup_.kind != capture::DeviceKind::spacemouse || !connected_) return;
    const uint32_t before = state_.buttons;
    capture::parse_spacemouse_report(data, size, state_);
    const uint32_t pressed = state_.buttons & ~before;
    if (setup_.record_button >= 0 && (pressed >> setup_.record_button & 1u) != 0) {
      toggle_take(time);
    }
  }

  void unplugged(double time) {
    if (!connected_) return;
    connected_ = false;
    state_ = capture::SpaceMouseState{};
    log(LIVE_LOG_WARNING,
        "%s was unplugged at %.3f s; the task holds its bones' pose until it "
        "returns",
        setup_.device_name.c_str(), host_time(time));
  }

  void replugged(double time, const char* name) {
    if (name != nullptr && name[0] != '\0') setup_.device_name = name;  // not per frame: on replug
    if (connected_ && ever_connected_) return;
    const bool back = ever_connected_;
    connected_ = true;
    ever_connected_ = true;
    state_ = capture::SpaceMouseState{};
    log(LIVE_LOG_INFO,
        back ? "%s is back at %.3f s; capture resumes"
             : "%s was plugged in at %.3f s; capture begins",
        setup_.device_name.c_str(), host_time(time));
  }

  // Trackers: every mapped sensor that has a reading sets its bone; the first reading calibrates.
  void track() {
    for (size_t k = 0; k < setup_.slots.size(); ++k) {
      const uint32_t sensor = setup_.slots[k].sensor;
      if (!has_reading_[sensor]) continue;
      capture::TrackerCalibration& calibration = calibrations_[k];
      if (!calibrated_[k]) {
        calibration.sensor_rotation = sensor_rotations_[sensor];
        calibration.sensor_position = sensor_positions_[sensor];
        calibration.local = locals_[k];
        calibration.world = parent_world_[k] * locals_[k];
        calibration.root = root_;
        calibrated_[k] = true;
      }
      locals_[k] = capture::tracked_rotation(calibration, sensor_rotations_[sensor], setup_.axes,
                                             parent_world_[k]);
      if (static_cast<int>(k) == root_slot_) {
        root_ = capture::tracked_root(calibration, sensor_positions_[sensor], setup_.position_scale,
                                      setup_.axes);
      }
    }
  }

  // A task time as the host clock's, for messages.
  double host_time(double task_time) const {
    return context_ != nullptr ? context_->time - (context_->task_time - task_time) : task_time;
  }

  bool begin_recording(const std::string& clip, double start, double end, const std::string& save,
                       std::string& why) {
    if (setup_.recording == nullptr) {
      why = "this host offers no recording service (" + std::string(LIVE_HOST_RECORDING_ID) + ")";
      return false;
    }
    live_recording_request request{};
    request.character = setup_.character;
    request.bone_count = static_cast<uint32_t>(setup_.task_bones.size());
    request.bones = setup_.task_bones.data();
    request.clip = clip.c_str();
    request.start = start;
    request.end = end;
    request.save = save.c_str();
    live_error error{};
    if (setup_.recording->begin(host_.c_host(), &request, &recording_, &error) != LIVE_OK) {
      why = error.message[0] != '\0' ? error.message : "the host refused without a reason";
      return false;
    }
    recording_active_ = true;
    return true;
  }

  void end_recording(double time) {
    live_error error{};
    setup_.recording->end(host_.c_host(), recording_, time, &error);
    recording_active_ = false;
  }

  // A record button press: the next take begins at this frame, or the current one ends.
  void toggle_take(double task_time) {
    const double time = host_time(task_time);
    if (recording_active_) {
      end_recording(time);
      log(LIVE_LOG_INFO, "take %s ends at %.3f s", take_name_.c_str(), time);
      return;
    }
    ++takes_;
    take_name_ = (setup_.record.empty() ? setup_.id : setup_.record) +
                 (takes_ == 1 ? std::string() : "_" + std::to_string(takes_));
    std::string why;
    if (!begin_recording(take_name_, time, HUGE_VAL, "", why)) {
      log(LIVE_LOG_WARNING, "take %s", (take_name_ + " could not begin: " + why).c_str(), time);
      return;
    }
    log(LIVE_LOG_INFO, "take %s begins at %.3f s", take_name_.c_str(), time);
  }

  // Writes into a fixed buffer: evaluate() allocates nothing for its messages.
  void log(live_log_level level, const char* format, const char* text, double number) {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->log == nullptr) return;
    int used = std::snprintf(message_, sizeof message_, "capture task '%s': ", setup_.id.c_str());
    if (used < 0 || static_cast<size_t>(used) >= sizeof message_) used = 0;
    std::snprintf(message_ + used, sizeof message_ - used, format, text, number);
    host->log(host, level, message_);
  }

  live::sdk::Host host_;
  TaskSetup setup_;
  std::vector<glm::dquat> locals_;        // per slot: the bone's local rotation
  std::vector<glm::dquat> parent_world_;  // per slot, this frame
  std::vector<capture::TrackerCalibration> calibrations_;
  std::vector<bool> calibrated_;
  std::vector<glm::dquat> sensor_rotations_;  // per sensor: the latest reading
  std::vector<glm::dvec3> sensor_positions_;
  std::vector<bool> has_reading_;
  int root_slot_ = -1;
  glm::dvec3 root_{0.0};
  capture::SpaceMouseState state_;
  size_t cursor_ = 0;       // the next replay event
  double last_time_ = 0.0;  // task time integrated up to
  bool started_ = false;
  bool connected_ = true;  // a replay starts plugged in; a live source says when it opens
  bool ever_connected_ = true;
  bool catching_up_ = false;
  const live_eval_context* context_ = nullptr;  // during evaluate()
  double last_evaluated_ = 0.0;
  bool evaluated_ = false;
  bool recording_active_ = false;
  uint32_t recording_ = 0;
  int takes_ = 0;
  std::string take_name_;
  char message_[LIVE_ERROR_MESSAGE_CAPACITY] = {};
};

class CaptureMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "capture", "Motion capture", "LIVE", "1.0.0",
        "Drives bones from a 3D mouse (rate control) or a tracker (absolute), live through hidapi "
        "or from a replay file, and can record them into a clip.",
        kParams);
    return kDescriptor;
  }

  CaptureMcm(const live::sdk::Host& host, const live_character& character)
      : host_(host), character_(character), skeleton_(*character.skeleton) {}

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    capture::Replay replay;
    std::string why;
    uint32_t sensors = 1;
    if (!check_source(params, replay, sensors, why, error)) return LIVE_ERROR_INVALID_PARAMETER;
    std::vector<Slot> slots;
    const std::string slot_error =
        resolve_slots(skeleton_, task, params.value("sensors"), sensors, slots);
    if (!slot_error.empty()) return error.invalid_parameter("sensors", slot_error);
    const std::string record = params.text("record");
    const std::string save = params.text("save");
    const int button = static_cast<int>(params.number("record_button"));
    if (!record.empty()) {
      const live_host_character* library = extension<live_host_character>(LIVE_HOST_CHARACTER_ID);
      live_clip_view clip{};
      if (library != nullptr && library->find_clip != nullptr &&
          library->find_clip(host_.c_host(), character_.index, record.c_str(), &clip) == LIVE_OK) {
        return error.invalid_parameter("record", "expected the name of a new clip, found " +
                                                     quoted(record) + ", which character " +
                                                     quoted(character_.name) + " already has");
      }
      if (extension<live_host_recording>(LIVE_HOST_RECORDING_ID) == nullptr) {
        return error.invalid_parameter("record", "this host offers no recording service (" +
                                                     std::string(LIVE_HOST_RECORDING_ID) + ")");
      }
    }
    if (!save.empty()) {
      if (record.empty()) {
        return error.invalid_parameter("save",
                                       "expected a clip name in record to save, found none");
      }
      if (button >= 0) {
        return error.invalid_parameter(
            "save",
            "with record_button each take is a clip of its own; save goes with a "
            "recording of the whole task (record_button -1)");
      }
      if (!ends_with(save, ".glb") && !ends_with(save, ".bvh")) {
        return error.invalid_parameter("save",
                                       "expected a .glb or .bvh file name, found \"" + save + "\"");
      }
    }
    if (replay.kind == capture::DeviceKind::tracker && button >= 0) {
      return error.invalid_parameter(
          "record_button",
          "a tracker has no buttons; expected -1, found " + std::to_string(button));
    }
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params,
                                         const live_eval_context& context,
                                         live::sdk::Error& error) override {
    TaskSetup setup;
    setup.id = task.id != nullptr ? task.id : "";
    setup.character = character_.index;
    auto replay = std::make_unique<capture::Replay>();
    std::string why;
    uint32_t sensors = 1;
    if (!check_source(params, *replay, sensors, why, error)) return nullptr;
    const std::string slot_error =
        resolve_slots(skeleton_, task, params.value("sensors"), sensors, setup.slots);
    if (!slot_error.empty()) {
      error.invalid_parameter("sensors", slot_error);
      return nullptr;
    }
    setup.sensor_count = sensors;
    setup.view_bone_count = task.bone_count;
    setup.task_bones.assign(task.bones, task.bones + task.bone_count);
    setup.axes = axes_of(params.value("axes").text);
    setup.rate.rotation_speed = params.number("rotation_speed") * kPi / 180.0;
    setup.rate.translation_speed = params.number("translation_speed");
    setup.rate.dead_zone = params.number("dead_zone");
    setup.rate.full_scale = params.number("full_scale");
    const live_param_value& scale = params.value("axis_scale");
    for (int axis = 0; axis < 6; ++axis)
      setup.rate.axis_scale[axis] = scale.numbers[axis];
    setup.position_scale = params.number("position_scale");
    setup.record = params.text("record");
    setup.record_button = static_cast<int>(params.number("record_button"));
    setup.recording = extension<live_host_recording>(LIVE_HOST_RECORDING_ID);

    const std::string replay_file = params.text("replay");
    std::string opened;
    bool found = true;
    if (!replay_file.empty()) {
      setup.kind = replay->kind;
      setup.device_name =
          replay->name.empty() ? replay_file : replay->name + " (" + replay_file + ")";
      setup.replay = std::move(replay);
    } else {
      setup.kind = capture::DeviceKind::spacemouse;
      setup.reader = std::make_unique<capture::HidReader>(params.text("device"));
      found = setup.reader->start(opened);
      setup.device_name = found ? opened : "the 3D mouse";
    }
    auto started = std::make_unique<CaptureTask>(host_, std::move(setup));
    started->announce(found, opened);
    if (!started->begin_task_recording(task, context, params.text("save"), why)) {
      error.invalid_parameter("record", why);
      return nullptr;
    }
    return started;
  }

 private:
  template <class T>
  const T* extension(const char* id) const {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return nullptr;
    return static_cast<const T*>(host->get_extension(host, id));
  }

  // Checks device and replay; reads the replay. False with the refusal written into `error`.
  bool check_source(const live::sdk::Params& params, capture::Replay& replay, uint32_t& sensors,
                    std::string& why, live::sdk::Error& error) {
    const std::string device = params.text("device");
    const std::string file = params.text("replay");
    if (!capture::selector_is_valid(device, why)) {
      error.invalid_parameter("device", why);
      return false;
    }
    sensors = 1;
    if (file.empty()) return true;
    if (!device.empty()) {
      error.invalid_parameter(
          "replay", "expected a device or a replay, found both (device \"" + device + "\")");
      return false;
    }
    if (!capture::load_replay(file, replay, why)) {
      error.invalid_parameter("replay", why);
      return false;
    }
    if (replay.kind == capture::DeviceKind::hid) {
      error.invalid_parameter("replay", file +
                                            ": the replay is of a device LIVE does not drive "
                                            "(kind hid); expected spacemouse or tracker");
      return false;
    }
    sensors = replay.kind == capture::DeviceKind::tracker ? replay.sensors : 1;
    return true;
  }

  live::sdk::Host host_;
  live_character character_;
  const live_skeleton& skeleton_;
};

// live.device-factory/1.
live_status enumerate_devices(const live_device_factory*, live_device_visitor visit,
                              void* user_data, live_error* error) {
  if (visit == nullptr) {
    return live::sdk::fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr, "no visitor was given");
  }
  try {
    std::vector<capture::HidDevice> devices;
    std::string why;
    if (!capture::enumerate_hid(devices, why)) {
      return live::sdk::fail(error, LIVE_ERROR_FAILED, nullptr, why);
    }
    for (const capture::HidDevice& device : devices) {
      live_device_info info{};
      info.vendor_id = device.vendor;
      info.product_id = device.product;
      info.usage_page = device.usage_page;
      info.usage = device.usage;
      info.path = device.path.c_str();
      info.manufacturer = device.manufacturer.c_str();
      info.product = device.product_name.c_str();
      info.serial = device.serial.c_str();
      info.supported = device.supported;
      info.kind = device.supported ? "3D mouse" : "";
      visit(user_data, &info);
    }
    return LIVE_OK;
  } catch (const std::exception& e) {
    return live::sdk::fail(error, LIVE_ERROR_INTERNAL, nullptr,
                           std::string("exception: ") + e.what());
  }
}

live_status record_device(const live_device_factory*, const char* device, const char* file,
                          double seconds, uint64_t* report_count, live_error* error) {
  if (device == nullptr || device[0] == '\0' || file == nullptr || file[0] == '\0') {
    return live::sdk::fail(error, LIVE_ERROR_INVALID_ARGUMENT, nullptr,
                           "expected a device and a file, found none");
  }
  if (!(std::isfinite(seconds) && seconds > 0.0)) {
    return live::sdk::fail(
        error, LIVE_ERROR_INVALID_ARGUMENT, nullptr,
        "expected a duration above 0 s, found " + live::sdk::format_number(seconds));
  }
  try {
    uint64_t reports = 0;
    std::string why;
    const live_status status = capture::record_hid(device, file, seconds, reports, why);
    if (report_count != nullptr) *report_count = reports;
    if (status != LIVE_OK) return live::sdk::fail(error, status, nullptr, why);
    return LIVE_OK;
  } catch (const std::exception& e) {
    return live::sdk::fail(error, LIVE_ERROR_INTERNAL, nullptr,
                           std::string("exception: ") + e.what());
  }
}

live_device_factory g_device_factory{"hidapi (hidraw)", &enumerate_devices, &record_device};
bool g_initialised = false;

bool plugin_init(const char*) {
  if (!capture::hid_layer_init()) return false;
  g_device_factory.backend = capture::hid_layer_name().c_str();
  g_initialised = true;
  return true;
}

void plugin_deinit() {
  if (!g_initialised) return;
  capture::hid_layer_exit();
  g_initialised = false;
}

const void* plugin_get_factory(const char* factory_id) {
  if (!g_initialised || factory_id == nullptr) return nullptr;
  if (std::strcmp(factory_id, LIVE_MCM_FACTORY_ID) == 0) {
    return &live::sdk::detail::McmFactory<CaptureMcm>::factory;
  }
  if (std::strcmp(factory_id, LIVE_DEVICE_FACTORY_ID) == 0) return &g_device_factory;
  return nullptr;
}

}  // namespace

LIVE_DEFINE_ENTRY = {LIVE_ABI_VERSION_INIT, &kPluginDescriptor, &plugin_init, &plugin_deinit,
                     &plugin_get_factory};
