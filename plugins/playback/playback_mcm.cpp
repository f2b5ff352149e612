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
constexpr const char* kRootModes[] = {"anchored", "in_place"};
constexpr double kNoOffset[3] = {0.0, 0.0, 0.0};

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
    live::sdk::param::choice(
        "root_mode", "Root mode",
        "How root_motion moves the root: anchored (the clip's root path from where the task "
        "starts, turned to the heading) or in_place (the clip's steps and turns added to the "
        "root as the blend left it, on the character's own heading; height and tilt from the "
        "clip).",
        kRootModes, 2, "anchored"),
    live::sdk::param::numbers("root_goal", "Root goal",
                              "Where the root ends at the clip's end (anchored root motion of a "
                              "one-shot clip): the difference from the clip's own end is spread "
                              "over the clip.",
                              3, 0, 1, -1e4, 1e4, nullptr, 0, "m"),
    live::sdk::param::text("root_goal_object", "Root goal object",
                           "A scene object whose centre, plus root_goal_offset in its frame, is "
                           "the root goal (instead of root_goal).",
                           "", LIVE_PARAM_HINT_OBJECT),
    live::sdk::param::numbers("root_goal_offset", "Root goal offset",
                              "From root_goal_object's centre to the goal, in the object's frame.",
                              3, 1, 1, -1e4, 1e4, kNoOffset, 3, "m"),
    live::sdk::param::numbers("root_goal_heading", "Root goal heading",
                              "The root's heading at the clip's end, about +Y (0 is +Z, 90 +X); "
                              "without it the clip's own.",
                              1, 0, 1, -360, 360, nullptr, 0, "deg"),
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
    bool in_place = false;  // root_mode in_place (with root_motion)
    bool warp = false;      // a root goal (with anchored root motion)
    glm::quat yaw{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 root_start{0.0f};
    double root_origin_time = 0.0;  // the clip time the root displacement counts from
  };

  PlaybackTask(std::unique_ptr<ClipPlayer> player, std::vector<glm::quat> start_pose,
               const Settings& settings, const live::playback::RootWarp& warp,
               const live::sdk::Host& host, uint32_t character)
      : settings_(settings),
        player_(std::move(*player)),
        start_pose_(std::move(start_pose)),
        sampled_(player_.bone_count()),
        warp_(warp),
        host_(host),
        character_(character) {
    root_origin_ = player_.root_position(settings_.root_origin_time);
  }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override {
    if (pose.bone_count != player_.bone_count()) {
      return error.failed("the pose view has " + std::to_string(pose.bone_count) +
                          " bones, the task " + std::to_string(player_.bone_count()));
    }
    const double clip_time = player_.clip_time(context.task_time);
    const bool move_root = settings_.root_motion && settings_.drives_root;
    // The root modes and the warp go their own way (root_by_mode()); the common case, anchored
    // root motion or none, stays as small as it was (bench_playback).
    const bool by_mode = move_root && (settings_.in_place || settings_.warp);
    const bool turn_root = move_root && !by_mode;
    const double init = settings_.init_time;
    if (init > 0.0 && context.task_time < init) {
      player_.sample(clip_time, sampled_.data());
      if (turn_root) sampled_[0] = settings_.yaw * sampled_[0];
      if (by_mode) sampled_[0] = root_by_mode(context, clip_time, sampled_[0], pose);
      const float w = live::playback::smooth_ramp(static_cast<float>(context.task_time / init));
      for (uint32_t i = 0; i < pose.bone_count; ++i)
        pose.rotations[i] = to_live(live::playback::slerp(start_pose_[i], sampled_[i], w));
    } else {
      // Straight into the view: no copy of the pose on the way.
      player_.sample(clip_time, pose.rotations);
      if (turn_root) pose.rotations[0] = to_live(settings_.yaw * to_glm(pose.rotations[0]));
      if (by_mode)
        pose.rotations[0] =
            to_live(root_by_mode(context, clip_time, to_glm(pose.rotations[0]), pose));
    }
    // Anchored root motion: the clip's root path from where the task started, turned to the
    // heading (without a translation track, the root stays where it is).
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
  // The root under the in-place mode or a warp, from the clip's root rotation: returns the
  // root's rotation and writes its translation into the view.
  [[gnu::noinline]] glm::quat root_by_mode(const live_eval_context& context, double clip_time,
                                           const glm::quat& clip_root, live_pose_view& pose) {
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 root{0.0f};
    if (settings_.in_place) {
      rotation = in_place(context, clip_time, clip_root, pose, root);
    } else {
      // The warp of anchored root motion onto the root goal.
      root = settings_.root_start;
      if (player_.has_root_translation())
        root += settings_.yaw * (player_.root_position(clip_time) - root_origin_);
      rotation = warp_.rotation(settings_.yaw * clip_root, clip_time);
      root = warp_.translation(root, clip_time);
    }
    if (pose.root_translation != nullptr)
      *pose.root_translation = live_vec3{root.x, root.y, root.z};
    return rotation;
  }

  // The clip's steps on the root as the blend left it last frame (the view's root translation on
  // entry, and the previous pose's root rotation).
  glm::quat in_place(const live_eval_context& context, double clip_time, const glm::quat& clip_root,
                     const live_pose_view& pose, glm::vec3& root) {
    live::playback::InPlaceRoot::Frame frame;
    frame.clip_rotation = clip_root;
    glm::vec3 clip_position{0.0f};
    if (player_.has_root_translation()) {
      clip_position = player_.periodic_root_position(clip_time);
      frame.clip_position = &clip_position;
    }
    live_pose_snapshot previous{};
    frame.previous_rotation = host_.previous_pose(character_, previous) && previous.bone_count > 0
                                  ? glm::normalize(to_glm(previous.local_rotations[0]))
                                  : clip_root;
    frame.previous_translation =
        pose.root_translation != nullptr ? to_glm(*pose.root_translation) : glm::vec3(0.0f);
    // A frame it was not shown (STANDBY) takes no step: the root stays where the others left it.
    frame.continues = evaluated_ && context.frame == last_frame_ + 1;
    last_frame_ = context.frame;
    evaluated_ = true;
    const live::playback::InPlaceRoot::Result result = in_place_.step(frame);
    root = result.translation;
    return result.rotation;
  }

  // What evaluate() reads first, and the player in the task itself rather than behind a
  // pointer: with many characters each frame's first touch of a task's state is a cache miss,
  // and one object is one miss fewer than two. The root modes' state comes after the player:
  // only their tasks read it.
  Settings settings_;
  glm::vec3 root_origin_{0.0f};
  ClipPlayer player_;
  std::vector<glm::quat> start_pose_;  // the task's bones at START
  std::vector<glm::quat> sampled_;
  live::playback::RootWarp warp_;
  live::sdk::Host host_;
  uint32_t character_ = 0;
  live::playback::InPlaceRoot in_place_;
  uint64_t last_frame_ = 0;
  bool evaluated_ = false;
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

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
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
                                                           host_.quoted_object_names() +
                                                           "), found " + quoted(object));
    }
    if (const live_status refused = validate_root(task, params, error); refused != LIVE_OK)
      return refused;
    // Last: a clip that an earlier task of the run records is not in the library yet, and the
    // host accepts a refusal of this parameter alone for it (LIVE_PARAM_HINT_NEW_CLIP).
    live_clip_view clip{};
    return find_clip(params, clip, error);
  }

  // The root mode's and root goal's parameters, which only make sense together.
  live_status validate_root(const live_task_info& task, const live::sdk::Params& params,
                            live::sdk::Error& error) const {
    const bool goal_point = params.value("root_goal").number_count == 3;
    const std::string goal_object = params.text("root_goal_object");
    const bool goal = goal_point || !goal_object.empty();
    const bool in_place = std::string(params.text("root_mode")) == "in_place";
    if (goal_point && !goal_object.empty()) {
      return error.invalid_parameter("root_goal_object",
                                     "expected either root_goal or root_goal_object, found both");
    }
    if (params.value("root_goal_heading").number_count > 0 && !goal) {
      return error.invalid_parameter("root_goal_heading",
                                     "a heading belongs to a root goal: give root_goal or "
                                     "root_goal_object too");
    }
    if (!goal) return LIVE_OK;
    const char* which = goal_point ? "root_goal" : "root_goal_object";
    if (!params.boolean("root_motion")) {
      return error.invalid_parameter(
          which, "a root goal moves the root: it needs root_motion true, found false");
    }
    if (in_place) {
      return error.invalid_parameter(
          which,
          "a root goal is reached from where the task starts: it needs root_mode "
          "anchored, found \"in_place\"");
    }
    if (params.boolean("cyclic")) {
      return error.invalid_parameter(
          which, "a root goal is reached at the clip's end, which a cyclic clip does not have");
    }
    if (task.bone_count == 0 || task.bones[0] != 0) {
      return error.invalid_parameter(
          which, "a root goal moves the root: the task's bones must include the root bone");
    }
    live_scene_object found{};
    if (!goal_object.empty() && !host_.find_object(goal_object.c_str(), found)) {
      return error.invalid_parameter("root_goal_object", "expected an object of the scene (" +
                                                             host_.quoted_object_names() +
                                                             "), found " + quoted(goal_object));
    }
    return LIVE_OK;
  }

  // Where a validated root goal is, at this START.
  bool root_goal(const live::sdk::Params& params, glm::vec3& goal) const {
    const live_param_value& point = params.value("root_goal");
    if (point.number_count == 3) {
      goal = glm::vec3(static_cast<float>(point.numbers[0]), static_cast<float>(point.numbers[1]),
                       static_cast<float>(point.numbers[2]));
      return true;
    }
    const std::string object = params.text("root_goal_object");
    live_scene_object found{};
    if (object.empty() || !host_.find_object(object.c_str(), found)) return false;
    const double* offset = params.value("root_goal_offset").numbers;
    const glm::vec3 local(static_cast<float>(offset[0]), static_cast<float>(offset[1]),
                          static_cast<float>(offset[2]));
    goal = to_glm(found.position) + glm::normalize(to_glm(found.rotation)) * local;
    return true;
  }

  // The warp that takes the clip's own end (its root path from the task's start) onto the goal.
  live::playback::RootWarp root_warp(ClipPlayer& player, const PlaybackTask::Settings& settings,
                                     const glm::vec3& goal, const live::sdk::Params& params,
                                     uint32_t bone_count) const {
    live::playback::RootWarp warp;
    warp.from = settings.root_origin_time;
    warp.to = player.clip_time(0.0) <= player.clip_time(1.0) ? player.end() : player.start();
    glm::vec3 natural_end = settings.root_start;
    if (player.has_root_translation()) {
      natural_end += settings.yaw * (player.root_position(warp.to) -
                                     player.root_position(settings.root_origin_time));
    }
    warp.offset = goal - natural_end;
    const live_param_value& heading = params.value("root_goal_heading");
    if (heading.number_count > 0 && settings.drives_root) {
      std::vector<glm::quat> end_pose(bone_count);
      player.sample(warp.to, end_pose.data());
      const float natural_heading = live::playback::yaw_of(settings.yaw * end_pose[0]);
      warp.yaw = live::playback::angle_difference(
          static_cast<float>(heading.numbers[0] * kDegreesToRadians), natural_heading);
    }
    return warp;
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

    settings.in_place = settings.root_motion && std::string(params.text("root_mode")) == "in_place";
    if (settings.in_place) settings.yaw = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);

    if (std::string(params.text("entry")) == "closest") {
      double frame_time = 0.0;
      player->closest_frame(start_pose.data(), settings.root_motion ? settings.yaw : glm::quat(),
                            &frame_time, settings.in_place);
      // The chosen frame is where the clip stands at this START frame.
      player->set_base(frame_time - player_settings.speed * context.task_time);
    }
    settings.root_origin_time = player->clip_time(context.task_time);
    glm::vec3 goal{0.0f};
    live::playback::RootWarp warp;
    if (settings.root_motion && !settings.in_place && root_goal(params, goal)) {
      settings.warp = true;
      warp = root_warp(*player, settings, goal, params, task.bone_count);
    }
    return std::make_unique<PlaybackTask>(std::move(player), std::move(start_pose), settings, warp,
                                          host_, character_.index);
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
