// The locomotion MCM: walks a character to a goal with its captured clips (a start step, a
// walking loop, stops), steering on the way, and stops there facing the goal, a heading, or with
// its back to it; then it ends its own task (live.host.task-control/1), which fades out into
// whatever runs under it. The database and the graph are in locomotion_database.hpp, the walk
// in locomotion_walker.hpp; this file is the SDK face: the parameters and their checks, the
// database shared by the instance's tasks, the start from the current pose, the report.
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "locomotion_database.hpp"
#include "locomotion_walker.hpp"

namespace {

using live::locomotion::Database;
using live::locomotion::Ground;
using live::locomotion::Walker;
using live::locomotion::WalkGoal;
using live::locomotion::WalkPhase;

constexpr double kPi = 3.14159265358979323846;
constexpr double kOrigin[3] = {0, 0, 0};
constexpr const char* kFacings[] = {"goal", "heading", "away"};
// The humanoid's stops, in the order they are tried; those the library lacks are left out.
constexpr const char* kDefaultStart = "stand_to_walk";
constexpr const char* kDefaultStops[] = {
    "walk_to_stand",      "walk_long",          "walk_turn_left_45",  "walk_turn_left_90",
    "walk_turn_left_135", "walk_turn_right_45", "walk_turn_right_90", "walk_turn_right_135",
    "walk_turn_around",   "walk_turn_change"};

constexpr live_param_info kParams[] = {
    live::sdk::param::text("goal_object", "Goal object",
                           "Walk to this scene object (its centre, less stop_distance).", "",
                           LIVE_PARAM_HINT_OBJECT),
    live::sdk::param::numbers("goal", "Goal point",
                              "Walk to this point (x, y, z; y is ignored) when no goal_object "
                              "is given.",
                              3, 1, 1, -10000, 10000, kOrigin, 3, "m"),
    live::sdk::param::number("stop_distance", "Stop distance",
                             "Stop this far (horizontally) short of the goal, on the line from "
                             "where the walk starts.",
                             0, 20, 0, "m"),
    live::sdk::param::choice("facing", "Facing",
                             "At the end: face the goal, face facing_deg, or turn the back to the "
                             "goal (to sit).",
                             kFacings, 3, "goal"),
    live::sdk::param::number("facing_deg", "Facing heading",
                             "The heading to end facing with facing \"heading\", about +Y; 0 is "
                             "+Z, 90 is +X.",
                             -360, 360, 0, "deg"),
    live::sdk::param::number("turn_rate_deg", "Turn rate",
                             "The most the walk turns at full speed (it turns faster at low "
                             "speed, in its start step).",
                             10, 360, 60, "deg/s"),
    live::sdk::param::text("start_clip", "Start clip", "A clip that starts walking from standing.",
                           "stand_to_walk", LIVE_PARAM_HINT_CLIP),
    live::sdk::param::text("walk_clip", "Walk clip",
                           "A walk: a closed cycle, or a take with a steady stretch to loop.",
                           "walk", LIVE_PARAM_HINT_CLIP),
    live::sdk::param::texts("stop_clips", "Stop clips",
                            "Clips that walk straight, then stop and stand (empty: the "
                            "humanoid's walk_to_stand, walk_long and walking turns the library "
                            "has).",
                            0, 32, LIVE_PARAM_HINT_CLIP),
    live::sdk::param::texts("feet", "Feet",
                            "The feet's joints: left heel (ankle), left toe, right heel, right "
                            "toe (empty: the groups left_foot and right_foot, else by name).",
                            0, 4, LIVE_PARAM_HINT_BONE),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.locomotion", "Locomotion", "LIVE", "1.0.0",
    "Walks a character to a goal with its captured clips and stops there."};

glm::quat to_glm(const live_quat& q) {
  return glm::quat(q.w, q.x, q.y, q.z);
}
live_quat to_live(const glm::quat& q) {
  return live_quat{q.x, q.y, q.z, q.w};
}

std::string quoted(const std::string& text) {
  return "\"" + text + "\"";
}

std::string lower(std::string text) {
  for (char& c : text)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string format(double value, const char* spec) {
  char text[32];
  std::snprintf(text, sizeof text, spec, value);
  return text;
}

// What a task asked for, resolved against the character.
struct Request {
  std::vector<live_clip_view> clips;  // the start (if any), the walk, the stops, the stand (if any)
  bool has_start = false, has_stand = false;
  live::locomotion::DatabaseSettings settings;
  std::string key;  // the clips and bones, to share one database between tasks
};

class LocomotionTask final : public live::sdk::Task {
 public:
  LocomotionTask(std::shared_ptr<const Database> database,
                 const live::locomotion::WalkerSettings& settings, const live::sdk::Host& host,
                 std::string id, std::vector<uint32_t> bones)
      : database_(std::move(database)),
        walker_(*database_, settings),
        host_(host),
        id_(std::move(id)),
        bones_(std::move(bones)),
        rotations_(database_->bone_count()) {
    const live_host* c_host = host_.c_host();
    if (c_host != nullptr && c_host->get_extension != nullptr) {
      control_ = static_cast<const live_host_task_control*>(
          c_host->get_extension(c_host, LIVE_HOST_TASK_CONTROL_ID));
      metric_ = static_cast<const live_host_task_metric*>(
          c_host->get_extension(c_host, LIVE_HOST_TASK_METRIC_ID));
      status_ = static_cast<const live_host_task_status*>(
          c_host->get_extension(c_host, LIVE_HOST_TASK_STATUS_ID));
    }
  }

  Walker& walker() { return walker_; }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override {
    if (pose.bone_count != bones_.size()) {
      return error.failed("the pose view has " + std::to_string(pose.bone_count) +
                          " bones, the task " + std::to_string(bones_.size()));
    }
    if (context.task_time > 0.0) walker_.step(static_cast<float>(context.dt));
    glm::vec3 root(0.0f);
    walker_.pose(rotations_.data(), &root);
    for (uint32_t i = 0; i < pose.bone_count; ++i)
      pose.rotations[i] = to_live(rotations_[bones_[i]]);
    if (pose.root_translation != nullptr)
      *pose.root_translation = live_vec3{root.x, root.y, root.z};
    report();
    return LIVE_OK;
  }

  bool writes_every_rotation() const override { return true; }

 private:
  void report() {
    const live_host* c_host = host_.c_host();
    const double facing_deg = walker_.facing_error() * 180.0 / kPi;
    if (metric_ != nullptr) {
      metric_->set_task_metric(c_host, id_.c_str(), "stop_error_m", walker_.stop_error());
      metric_->set_task_metric(c_host, id_.c_str(), "facing_error_deg", facing_deg);
      metric_->set_task_metric(c_host, id_.c_str(), "arrived",
                               walker_.phase() == WalkPhase::arrived ? 1.0 : 0.0);
    }
    if (walker_.phase() != WalkPhase::arrived || ended_) return;
    // Once: the walk is over, so the task ends, fading into what runs under it.
    ended_ = true;
    if (status_ != nullptr) {
      const std::string text = "arrived " + format(walker_.stop_error(), "%.3f") +
                               " m from the stop point, facing within " +
                               format(facing_deg, "%.1f") + " deg";
      status_->set_task_status(c_host, id_.c_str(), text.c_str());
    }
    if (control_ != nullptr) control_->kill_task(c_host, id_.c_str());
  }

  std::shared_ptr<const Database> database_;
  Walker walker_;
  live::sdk::Host host_;
  std::string id_;
  std::vector<uint32_t> bones_;
  std::vector<glm::quat> rotations_;  // every bone's, as the walker gives them
  const live_host_task_control* control_ = nullptr;
  const live_host_task_metric* metric_ = nullptr;
  const live_host_task_status* status_ = nullptr;
  bool ended_ = false;
};

class LocomotionMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "locomotion", "Locomotion", "LIVE", "1.0.0",
        "Walks the character to a goal with captured clips (start step, walking loop, stop), "
        "steering on the way, stops facing the goal and ends its task.",
        kParams);
    return kDescriptor;
  }

  LocomotionMcm(const live::sdk::Host& host, const live_character& character)
      : host_(host), character_(character) {
    const live_host* c_host = host.c_host();
    if (c_host != nullptr && c_host->get_extension != nullptr) {
      library_ = static_cast<const live_host_character*>(
          c_host->get_extension(c_host, LIVE_HOST_CHARACTER_ID));
    }
  }

  live_status validate(const live_task_info&, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    live_scene_object object{};
    const std::string name = params.text("goal_object");
    if (!name.empty() && !host_.find_object(name.c_str(), object)) {
      return error.invalid_parameter(
          "goal_object",
          "expected an object of the scene (" + host_.quoted_object_names() + "), found " + quoted(name));
    }
    Request request;
    return resolve(params, request, error);
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params, const live_eval_context&,
                                         live::sdk::Error& error) override {
    Request request;
    if (resolve(params, request, error) != LIVE_OK) return nullptr;
    std::shared_ptr<const Database> database = database_for(request, error);
    if (!database) return nullptr;
    const live_skeleton& skeleton = *character_.skeleton;
    std::vector<glm::quat> current(skeleton.bone_count);
    live_pose_snapshot previous{};
    const bool have_previous = host_.previous_pose(character_.index, previous) &&
                               previous.bone_count == skeleton.bone_count;
    for (uint32_t b = 0; b < skeleton.bone_count; ++b)
      current[b] = to_glm(have_previous ? previous.local_rotations[b] : skeleton.rest_rotations[b]);
    const live_vec3 root =
        have_previous ? previous.root_translation : character_.rest_root_translation;
    const Ground ground = standing_ground(request.settings, current, root);

    WalkGoal goal;
    if (!goal_of(params, ground, goal, error)) return nullptr;
    live::locomotion::WalkerSettings walker_settings;
    walker_settings.turn_rate = static_cast<float>(params.number("turn_rate_deg") * kPi / 180.0);
    if (task.bone_count == 0 || task.bones[0] != 0) {
      host_.log(LIVE_LOG_WARNING, "locomotion task " + quoted(task.id) +
                                      ": its bones leave out the root (" +
                                      quoted(character_.skeleton->bone_names[0]) +
                                      "), so the walk's steps play where the character stands");
    }
    std::vector<uint32_t> bones(task.bones, task.bones + task.bone_count);
    auto started = std::make_unique<LocomotionTask>(database, walker_settings, host_, task.id,
                                                    std::move(bones));
    started->walker().start(current.data(), glm::vec3(root.x, root.y, root.z), ground, goal);
    return started;
  }

 private:
  // The clips and feet a task names, checked.
  live_status resolve(const live::sdk::Params& params, Request& request,
                      live::sdk::Error& error) const {
    if (library_ == nullptr || library_->find_clip == nullptr) {
      return error.invalid_parameter("walk_clip", "this host offers no clip library (" +
                                                      std::string(LIVE_HOST_CHARACTER_ID) + ")");
    }
    live_clip_view view{};
    // The default start step may be missing (a library with a walk cycle only): the walk then
    // starts in its loop. A start clip named otherwise must be there.
    const std::string start = params.text("start_clip");
    if (find_clip(start, view)) {
      request.clips.push_back(view);
      request.has_start = true;
      request.key += start + "|";
    } else if (start != kDefaultStart) {
      return refuse_clip("start_clip", start, error);
    }
    const std::string walk = params.text("walk_clip");
    if (!find_clip(walk, view)) return refuse_clip("walk_clip", walk, error);
    request.clips.push_back(view);
    request.key += walk + "|";
    const live_param_value& stops = params.value("stop_clips");
    for (uint32_t s = 0; s < stops.text_count; ++s) {
      if (!find_clip(stops.texts[s], view)) {
        return refuse_clip("stop_clips", stops.texts[s], error,
                           "entry " + std::to_string(s) + ": ");
      }
      request.clips.push_back(view);
      request.key += std::string(stops.texts[s]) + "|";
    }
    for (const char* name : kDefaultStops) {
      if (stops.text_count > 0 || !find_clip(name, view)) continue;
      request.clips.push_back(view);
      request.key += std::string(name) + "|";
    }
    // A standing pose to stop into when no clip stops (a library with hand-keyed clips).
    for (const char* name : {"idle", "stand"}) {
      if (!find_clip(name, view)) continue;
      request.clips.push_back(view);
      request.has_stand = true;
      request.key += std::string("stand:") + name + "|";
      break;
    }
    const size_t walks = request.has_start ? 2 : 1;
    if (request.clips.size() == walks) {
      return error.invalid_parameter(
          "stop_clips", "character " + quoted(character_.name) +
                            " has none of the default stop clips (walk_to_stand, ...) and no "
                            "\"idle\" or \"stand\" to stop into: name the clips that stop, of " +
                            host_.quoted_clip_names(character_.index));
    }
    return resolve_feet(params, request, error);
  }

  live_status resolve_feet(const live::sdk::Params& params, Request& request,
                           live::sdk::Error& error) const {
    const live_skeleton& skeleton = *character_.skeleton;
    const live_param_value& feet = params.value("feet");
    uint32_t joints[4] = {};
    if (feet.text_count != 0 && feet.text_count != 4) {
      return error.invalid_parameter(
          "feet", "expected 4 bones (left heel, left toe, right heel, right toe), found " +
                      std::to_string(feet.text_count));
    }
    for (uint32_t j = 0; j < feet.text_count; ++j) {
      const int found = live::sdk::find_bone(*character_.skeleton, feet.texts[j]);
      joints[j] = found >= 0 ? static_cast<uint32_t>(found) : 0;
      if (found < 0) {
        return error.invalid_parameter(
            "feet", "entry " + std::to_string(j) + ": expected a bone of character " +
                        quoted(character_.name) + ", found " + quoted(feet.texts[j]));
      }
    }
    if (feet.text_count == 0 &&
        !(foot_group("left_foot", joints[0], joints[1]) &&
          foot_group("right_foot", joints[2], joints[3])) &&
        !(guess_foot("left", joints[0], joints[1]) && guess_foot("right", joints[2], joints[3]))) {
      return error.invalid_parameter(
          "feet", "character " + quoted(character_.name) +
                      " has no bones named like LeftFoot/LeftToe and RightFoot/RightToe: name "
                      "them (left heel, left toe, right heel, right toe)");
    }
    // The hip joints: the heel's grandparents (ankle <- knee <- hip).
    uint32_t hips[2];
    for (uint32_t side = 0; side < 2; ++side) {
      const int32_t knee = skeleton.parents[joints[2 * side]];
      const int32_t hip = knee >= 0 ? skeleton.parents[knee] : -1;
      if (hip <= 0) {
        return error.invalid_parameter("feet", "the heel " +
                                                   quoted(skeleton.bone_names[joints[2 * side]]) +
                                                   " has no knee and hip above it");
      }
      hips[side] = static_cast<uint32_t>(hip);
    }
    request.settings.skeleton = &skeleton;
    request.settings.feet[0] = {joints[0], joints[1]};
    request.settings.feet[1] = {joints[2], joints[3]};
    request.settings.left_hip = hips[0];
    request.settings.right_hip = hips[1];
    for (uint32_t j : joints)
      request.key += std::to_string(j) + ",";
    return LIVE_OK;
  }

  // The character's foot group `name` ([heel, toe], the convention of the host's characters),
  // when it has one of two bones.
  bool foot_group(const char* name, uint32_t& heel, uint32_t& toe) const {
    const live_skeleton& skeleton = *character_.skeleton;
    for (uint32_t g = 0; g < skeleton.group_count; ++g) {
      const live_bone_group& group = skeleton.groups[g];
      if (std::string(group.name) != name || group.bone_count != 2) continue;
      heel = group.bones[0];
      toe = group.bones[1];
      return true;
    }
    return false;
  }

  // A foot of this side: the heel a bone named "<side>...foot", the toe its child named "toe".
  bool guess_foot(const std::string& side, uint32_t& heel, uint32_t& toe) const {
    const live_skeleton& skeleton = *character_.skeleton;
    for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
      const std::string name = lower(skeleton.bone_names[b]);
      if (name.find(side) == std::string::npos || name.size() < 4 ||
          name.compare(name.size() - 4, 4, "foot") != 0)
        continue;
      for (uint32_t c = b + 1; c < skeleton.bone_count; ++c) {
        if (skeleton.parents[c] != static_cast<int32_t>(b)) continue;
        if (lower(skeleton.bone_names[c]).find("toe") == std::string::npos) continue;
        heel = b;
        toe = c;
        return true;
      }
    }
    return false;
  }

  std::shared_ptr<const Database> database_for(Request& request, live::sdk::Error& error) {
    for (const auto& [key, database] : databases_)
      if (key == request.key) return database;
    const size_t walk = request.has_start ? 1 : 0;
    const size_t stand = request.has_stand ? request.clips.size() - 1 : request.clips.size();
    request.settings.start_clip = request.has_start ? &request.clips[0] : nullptr;
    request.settings.walk_clip = &request.clips[walk];
    for (size_t c = walk + 1; c < stand; ++c)
      request.settings.stop_clips.push_back(&request.clips[c]);
    request.settings.stand_clip = request.has_stand ? &request.clips[stand] : nullptr;
    auto database = std::make_shared<Database>();
    std::string why;
    if (!Database::build(request.settings, *database, why)) {
      error.invalid_parameter("walk_clip", why);
      return nullptr;
    }
    for (const std::string& name : database->lifted_clips()) {
      host_.log(LIVE_LOG_WARNING,
                "locomotion: clip " + quoted(name) + " of character " + quoted(character_.name) +
                    " never brings a foot near the ground; it is lowered onto it");
    }
    if (!request.has_start) {
      host_.log(LIVE_LOG_INFO, "locomotion: character " + quoted(character_.name) + " has no \"" +
                                   kDefaultStart + "\" clip, so walks start in the walk's loop");
    }
    for (const std::string& why : database->skipped_stops())
      host_.log(LIVE_LOG_INFO, "locomotion: " + why + ", so it is not used as a stop");
    databases_.emplace_back(request.key, database);
    return database;
  }

  // Where the character stands (its hips on the ground) and faces (its hips' left-right axis).
  Ground standing_ground(const live::locomotion::DatabaseSettings& settings,
                         const std::vector<glm::quat>& local, const live_vec3& root) const {
    const live_skeleton& skeleton = *character_.skeleton;
    std::vector<glm::quat> world_rotations(skeleton.bone_count);
    std::vector<glm::vec3> world(skeleton.bone_count);
    for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
      const int32_t parent = skeleton.parents[b];
      const live_vec3& offset = skeleton.rest_offsets[b];
      if (parent < 0) {
        world_rotations[b] = local[b];
        world[b] = glm::vec3(root.x, root.y, root.z);
        continue;
      }
      world_rotations[b] = world_rotations[parent] * local[b];
      world[b] = world[parent] + world_rotations[parent] * glm::vec3(offset.x, offset.y, offset.z);
    }
    const glm::vec3 left = world[settings.left_hip] - world[settings.right_hip];
    return Ground{glm::vec2(root.x, root.z), std::atan2(-left.z, left.x)};
  }

  bool goal_of(const live::sdk::Params& params, const Ground& ground, WalkGoal& goal,
               live::sdk::Error& error) const {
    glm::vec2 target(0.0f);
    const std::string name = params.text("goal_object");
    if (!name.empty()) {
      live_scene_object object{};
      if (!host_.find_object(name.c_str(), object)) {
        error.invalid_parameter("goal_object", "expected an object of the scene (" +
                                                   host_.quoted_object_names() + "), found " +
                                                   quoted(name));
        return false;
      }
      target = glm::vec2(object.position.x, object.position.z);
    } else {
      const live_param_value& point = params.value("goal");
      target =
          glm::vec2(static_cast<float>(point.numbers[0]), static_cast<float>(point.numbers[2]));
    }
    const glm::vec2 to = target - ground.position;
    const float distance = glm::length(to);
    const float stop_distance = static_cast<float>(params.number("stop_distance"));
    const glm::vec2 direction =
        distance > 1e-4f ? to / distance : glm::vec2(std::sin(ground.yaw), std::cos(ground.yaw));
    goal.stop_point =
        distance > stop_distance ? target - direction * stop_distance : ground.position;
    const float towards = std::atan2(direction.x, direction.y);
    const std::string facing = params.text("facing");
    goal.facing = facing == "heading"
                      ? static_cast<float>(params.number("facing_deg") * kPi / 180.0)
                  : facing == "away" ? towards + static_cast<float>(kPi)
                                     : towards;
    return true;
  }

  live_status refuse_clip(const char* id, const std::string& name, live::sdk::Error& error,
                          const std::string& where = "") const {
    return error.invalid_parameter(
        id, where + "expected a clip of character " + quoted(character_.name) + " (" +
                host_.quoted_clip_names(character_.index) + "), found " + quoted(name));
  }

  bool find_clip(const std::string& name, live_clip_view& view) const {
    return !name.empty() &&
           library_->find_clip(host_.c_host(), character_.index, name.c_str(), &view) == LIVE_OK;
  }

  live::sdk::Host host_;
  live_character character_;
  const live_host_character* library_ = nullptr;
  // Databases built so far, by the clips and feet they were built from: a task that names the
  // same ones shares the first one's.
  std::vector<std::pair<std::string, std::shared_ptr<const Database>>> databases_;
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, LocomotionMcm);
