// The playback MCM: plays a keyframe sequence of the character's library on the task's bones
// (the paper's "play back motion capture"). The sampling, the cycle and root-motion rules are in
// playback_player.hpp; this file is the SDK face: declared parameters, their checks, the task's
// start (the current pose for the init-time transition and the closest entry, the heading) and
// its evaluate().
#include <live/cpp/plugin.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "playback_player.hpp"

namespace {

using live::playback::ClipPlayer;

constexpr const char* kEntries[] = {"start", "closest"};

constexpr live_param_info kParams[] = {
    live::sdk::param::required(live::sdk::param::text(
        "clip", "Clip", "The clip of the character's library to play.", "", LIVE_PARAM_HINT_CLIP)),
    live::sdk::param::boolean("cyclic", "Cyclic",
                              "Play the clip in a loop over its keys, closing the cycle smoothly.",
                              false),
    live::sdk::param::number(
        "speed", "Speed", "Clip seconds per task second; negative plays backwards, 0 is refused.",
        -10, 10, 1, ""),
    live::sdk::param::number("offset", "Offset", "The clip time at the task's start.", -3600, 3600,
                             0, "s"),
    live::sdk::param::number("init_time", "Initialisation time",
                             "Moves smoothly from the current pose to the clip's over this time.",
                             0, 60, 0, "s"),
    live::sdk::param::choice("entry", "Entry",
                             "start: begin at the offset; closest: begin at the clip frame whose "
                             "pose is closest to the current pose (the offset is then not used).",
                             kEntries, 2, "start"),
    live::sdk::param::boolean("root_motion", "Root motion",
                              "Move the character by the clip's root displacement, turned to the "
                              "heading, accumulating over cycles.",
                              false),
    live::sdk::param::number("heading_deg", "Heading",
                             "The direction of travel with root motion, about +Y; 0 is +Z, 90 +X.",
                             -360, 360, 0, "deg"),
    live::sdk::param::text("heading_object", "Heading object",
                           "Walk towards this scene object (from where the character stands at "
                           "the start) instead of heading_deg.",
                           "", LIVE_PARAM_HINT_OBJECT),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.playback", "Playback", "LIVE", "1.0.0",
    "Plays keyframe sequences of the character's library: slerp, cycles, smooth entry, root "
    "motion."};

constexpr double kDegreesToRadians = 3.14159265358979323846 / 180.0;

glm::quat to_glm(const live_quat& q) {
  return glm::quat(q.w, q.x, q.y, q.z);
}
live_quat to_live(const glm::quat& q) {
  return live_quat{q.x, q.y, q.z, q.w};
}
glm::vec3 to_glm(const live_vec3& v) {
  return glm::vec3(v.x, v.y, v.z);
}

std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

class PlaybackTask final : public live::sdk::Task {
 public:
  struct Settings {
    float init_time = 0.0f;
    bool root_motion = false;
    bool drives_root = false;
    glm::quat yaw{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 root_start{0.0f};
    double root_origin_time = 0.0;  // the clip time the root displacement counts from
  };

  PlaybackTask(std::unique_ptr<ClipPlayer> player, std::vector<glm::quat> start_pose,
               const Settings& settings)
      : settings_(settings),
        player_(std::move(*player)),
        start_pose_(std::move(start_pose)),
        sampled_(player_.bone_count()) {
    root_origin_ = player_.root_position(settings_.root_origin_time);
  }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override {
    if (pose.bone_count != player_.bone_count()) {
      return error.failed("the pose view has " + std::to_string(pose.bone_count) +
                          " bones, the task " + std::to_string(player_.bone_count()));
    }
    const double clip_time = player_.clip_time(context.task_time);
    const bool turn_root = settings_.root_motion && settings_.drives_root;
    const double init = settings_.init_time;
    if (init > 0.0 && context.task_time < init) {
      player_.sample(clip_time, sampled_.data());
      if (turn_root) sampled_[0] = settings_.yaw * sampled_[0];
      const float w = live::playback::smooth_ramp(static_cast<float>(context.task_time / init));
      for (uint32_t i = 0; i < pose.bone_count; ++i)
        pose.rotations[i] = to_live(live::playback::slerp(start_pose_[i], sampled_[i], w));
    } else {
      // Straight into the view: no copy of the pose on the way.
      player_.sample(clip_time, pose.rotations);
      if (turn_root) pose.rotations[0] = to_live(settings_.yaw * to_glm(pose.rotations[0]));
    }
    if (turn_root && pose.root_translation != nullptr && player_.has_root_translation()) {
      const glm::vec3 moved =
          settings_.root_start + settings_.yaw * (player_.root_position(clip_time) - root_origin_);
      *pose.root_translation = live_vec3{moved.x, moved.y, moved.z};
    }
    return LIVE_OK;
  }

  // Both branches of evaluate() write every bone of the view (sample() covers bones without a
  // track with their rest rotation), so the host need not fill it first.
  bool writes_every_rotation() const override { return true; }

 private:
  // What evaluate() reads first, and the player in the task itself rather than behind a
  // pointer: with many characters each frame's first touch of a task's state is a cache miss,
  // and one object is one miss fewer than two.
  Settings settings_;
  glm::vec3 root_origin_{0.0f};
  ClipPlayer player_;
  std::vector<glm::quat> start_pose_;  // the task's bones at START
  std::vector<glm::quat> sampled_;
};

class PlaybackMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "playback", "Playback", "LIVE", "1.0.0",
        "Plays a clip of the character's library on the task's bones: slerp between keys, "
        "cycles, smooth entry, root motion.",
        kParams);
    return kDescriptor;
  }

  PlaybackMcm(const live::sdk::Host& host, const live_character& character)
      : host_(host), character_(character) {
    const live_host* c_host = host.c_host();
    if (c_host != nullptr && c_host->get_extension != nullptr) {
      library_ = static_cast<const live_host_character*>(
          c_host->get_extension(c_host, LIVE_HOST_CHARACTER_ID));
    }
  }

  live_status validate(const live_task_info&, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    if (params.number("speed") == 0.0) {
      return error.invalid_parameter("speed",
                                     "expected a speed other than 0 (negative plays "
                                     "backwards), found 0");
    }
    const std::string object = params.text("heading_object");
    live_scene_object found{};
    if (!object.empty() && !host_.find_object(object.c_str(), found)) {
      return error.invalid_parameter("heading_object", "expected an object of the scene (" +
                                                           host_.quoted_object_names() + "), found " +
                                                           quoted(object));
    }
    // Last: a clip that an earlier task of the run records is not in the library yet, and the
    // host accepts a refusal of this parameter alone for it (LIVE_PARAM_HINT_NEW_CLIP).
    live_clip_view clip{};
    return find_clip(params, clip, error);
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params,
                                         const live_eval_context& context,
                                         live::sdk::Error& error) override {
    live_clip_view clip{};
    if (find_clip(params, clip, error) != LIVE_OK) return nullptr;
    const live_skeleton& skeleton = *character_.skeleton;

    live::playback::PlayerSettings player_settings;
    player_settings.clip = &clip;  // the player keeps the track pointers, valid for the instance
    player_settings.skeleton = &skeleton;
    player_settings.bones = task.bones;
    player_settings.bone_count = task.bone_count;
    player_settings.cyclic = params.boolean("cyclic");
    player_settings.speed = params.number("speed");
    player_settings.offset = params.number("offset");
    auto player = std::make_unique<ClipPlayer>(player_settings);

    if (!player->unmatched_bones().empty()) {
      std::string names;
      for (const std::string& name : player->unmatched_bones())
        names += (names.empty() ? "" : ", ") + name;
      host_.log(LIVE_LOG_WARNING, std::string("playback task ") + quoted(task.id) + ": clip " +
                                      quoted(clip.name) + " animates bones that character " +
                                      quoted(character_.name) +
                                      " does not have, so they are not played: " + names);
    }

    // The current pose: the previous frame's blend (the rest pose before the first frame).
    live_pose_snapshot previous{};
    const bool have_previous = host_.previous_pose(character_.index, previous);
    std::vector<glm::quat> start_pose(task.bone_count);
    for (uint32_t i = 0; i < task.bone_count; ++i) {
      const uint32_t bone = task.bones[i];
      const live_quat& q = have_previous && bone < previous.bone_count
                               ? previous.local_rotations[bone]
                               : skeleton.rest_rotations[bone];
      start_pose[i] = glm::normalize(to_glm(q));
    }

    PlaybackTask::Settings settings;
    settings.init_time = static_cast<float>(params.number("init_time"));
    settings.root_motion = params.boolean("root_motion");
    settings.drives_root = task.bone_count > 0 && task.bones[0] == 0;
    settings.root_start =
        to_glm(have_previous ? previous.root_translation : character_.rest_root_translation);
    if (settings.root_motion) {
      float heading = static_cast<float>(params.number("heading_deg") * kDegreesToRadians);
      const std::string object = params.text("heading_object");
      live_scene_object target{};
      if (!object.empty()) {
        if (!host_.find_object(object.c_str(), target)) {
          error.invalid_parameter("heading_object", "expected an object of the scene (" +
                                                        host_.quoted_object_names() + "), found " +
                                                        quoted(object));
          return nullptr;
        }
        const glm::vec3 to = to_glm(target.position) - settings.root_start;
        // An object right above or below the character gives no direction: keep heading_deg.
        if (to.x * to.x + to.z * to.z > 1e-12f) heading = std::atan2(to.x, to.z);
      }
      settings.yaw = live::playback::yaw_rotation(
          live::playback::heading_yaw(player->cycle_displacement(), heading));
    }

    if (std::string(params.text("entry")) == "closest") {
      double frame_time = 0.0;
      player->closest_frame(start_pose.data(), settings.root_motion ? settings.yaw : glm::quat(),
                            &frame_time);
      // The chosen frame is where the clip stands at this START frame.
      player->set_base(frame_time - player_settings.speed * context.task_time);
    }
    settings.root_origin_time = player->clip_time(context.task_time);
    return std::make_unique<PlaybackTask>(std::move(player), std::move(start_pose), settings);
  }

 private:
  live_status find_clip(const live::sdk::Params& params, live_clip_view& clip,
                        live::sdk::Error& error) const {
    const std::string name = params.text("clip");
    if (library_ == nullptr || library_->find_clip == nullptr) {
      return error.invalid_parameter(
          "clip", "this host offers no clip library (" + std::string(LIVE_HOST_CHARACTER_ID) + ")");
    }
    if (name.empty()) {
      return error.invalid_parameter(
          "clip", "expected a clip of character " + quoted(character_.name) + " (" +
                      host_.quoted_clip_names(character_.index) + "), found none");
    }
    if (library_->find_clip(host_.c_host(), character_.index, name.c_str(), &clip) != LIVE_OK) {
      return error.invalid_parameter(
          "clip", "expected a clip of character " + quoted(character_.name) + " (" +
                      host_.quoted_clip_names(character_.index) + "), found " + quoted(name));
    }
    return LIVE_OK;
  }

  live::sdk::Host host_;
  live_character character_;
  const live_host_character* library_ = nullptr;
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, PlaybackMcm);
