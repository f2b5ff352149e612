// The ik MCM: inverse kinematics on a chain of bones towards a goal.
//
// Each frame starts from the previous frame's blended pose (what the pose view holds on entry),
// so the chain adapts what the other tasks are doing and moves coherently from frame to frame.
// The goal is a point, a scene object (read every frame, it may move) or a path of points
// followed over the task's normalised time; the solvers are in ik_solver.hpp. Joint limits come
// from the host's character extension when it has one. Only the chain's bones are written; any
// other bone of the task keeps the pose it was given.
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "ik_path.hpp"
#include "ik_solver.hpp"
#include "plant_mcm.hpp"

namespace {

using live::ik::kPi;

constexpr double kZero3[3] = {0, 0, 0};
constexpr const char* kSolvers[] = {"ccd", "two_bone"};

// The chain comes last: the SDK checks values in this order, and a check of any other parameter
// must not stop first at a chain that a caller left empty.
constexpr live_param_info kParams[] = {
    live::sdk::param::numbers("goal", "Goal",
                              "The point the effector reaches, [x, y, z] in world metres.", 3, 0, 1,
                              -1000, 1000, nullptr, 0, "m"),
    live::sdk::param::text("goal_object", "Goal object",
                           "A scene object whose position (plus goal_offset) is the goal, read "
                           "every frame.",
                           "", LIVE_PARAM_HINT_OBJECT),
    live::sdk::param::numbers("goal_offset", "Goal offset",
                              "With goal_object: the goal in the object's frame.", 3, 1, 1, -100,
                              100, kZero3, 3, "m"),
    live::sdk::param::numbers("path", "Path",
                              "Points [x, y, z] in world metres that the effector follows over "
                              "the task's normalised time, on a Catmull-Rom curve through them.",
                              3, 0, 256, -1000, 1000, nullptr, 0, "m"),
    live::sdk::param::numbers("goal_rotation", "Goal rotation",
                              "The end bone's orientation, Euler angles (x, y, z) in degrees, XYZ "
                              "order, in world axes (in the object's axes with goal_object).",
                              3, 0, 1, -360, 360, nullptr, 0, "deg"),
    live::sdk::param::numbers("effector_offset", "Effector offset",
                              "The effector in the end bone's frame (the palm from the wrist).", 3,
                              1, 1, -100, 100, kZero3, 3, "m"),
    live::sdk::param::choice("solver", "Solver",
                             "ccd (cyclic coordinate descent) or two_bone (analytic, for an arm or "
                             "a leg).",
                             kSolvers, 2, "ccd"),
    live::sdk::param::numbers("pole", "Pole",
                              "two_bone: the world direction the middle joint (elbow, knee) goes "
                              "to; without one, it stays on the side where it is.",
                              3, 0, 1, -1000, 1000, nullptr, 0, ""),
    live::sdk::param::number("threshold", "Threshold",
                             "The solve stops when the effector is this close to the goal.", 0, 10,
                             0.001, "m"),
    live::sdk::param::integer("max_iterations", "Iteration cap",
                              "The most CCD sweeps (end to root) per frame.", 1, 1000, 20),
    live::sdk::param::required(live::sdk::param::texts(
        "chain", "Chain",
        "The bones from the chain's root to its end effector, parent to child, or one group "
        "whose bones form such a line (\"right_arm\"). The task's bones must include them.",
        1, 64, LIVE_PARAM_HINT_BONE)),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.ik", "Inverse kinematics", "LIVE", "1.0.0",
    "Moves a chain of bones so that its end reaches a goal: CCD or two-bone IK, joint limits, "
    "paths."};

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

using live::sdk::find_bone;
using live::sdk::task_slot;

const live_bone_group* find_group(const live_skeleton& skeleton, const char* name) {
  for (uint32_t g = 0; g < skeleton.group_count; ++g) {
    if (std::strcmp(skeleton.groups[g].name, name) == 0) return &skeleton.groups[g];
  }
  return nullptr;
}

// The chain's bones, root first, from the `chain` value: bone names, or one group. Returns an
// empty text on success, else why not.
std::string resolve_chain(const live_skeleton& skeleton, const live_param_value& chain,
                          std::vector<uint32_t>& bones) {
  bones.clear();
  if (chain.text_count == 1 && find_bone(skeleton, chain.texts[0]) < 0) {
    if (const live_bone_group* group = find_group(skeleton, chain.texts[0])) {
      bones.assign(group->bones, group->bones + group->bone_count);
      if (bones.empty()) return "the group " + quoted(chain.texts[0]) + " has no bones";
    }
  }
  if (bones.empty()) {
    for (uint32_t i = 0; i < chain.text_count; ++i) {
      const int bone = find_bone(skeleton, chain.texts[i]);
      const std::string where = "chain[" + std::to_string(i) + "]: ";
      if (bone >= 0) {
        bones.push_back(static_cast<uint32_t>(bone));
      } else if (find_group(skeleton, chain.texts[i]) != nullptr) {
        return where + "the group " + quoted(chain.texts[i]) +
               " can only stand alone; a chain is one group or a list of bones";
      } else {
        return where + "expected a bone of the character, found \"" + chain.texts[i] + "\"";
      }
    }
  }
  const bool from_group = bones.size() > chain.text_count;
  for (size_t k = 1; k < bones.size(); ++k) {
    if (skeleton.parents[bones[k]] != static_cast<int32_t>(bones[k - 1])) {
      return (from_group ? "the group " + quoted(chain.texts[0]) + ": " : std::string()) +
             "expected a parent-child line from the root to the effector, but " +
             quoted(skeleton.bone_names[bones[k]]) + " (entry " + std::to_string(k) +
             ") is not a child of " + quoted(skeleton.bone_names[bones[k - 1]]) + " (entry " +
             std::to_string(k - 1) + ")";
    }
  }
  return "";
}

glm::dvec3 vec3_of(const double* numbers) {
  return glm::dvec3(numbers[0], numbers[1], numbers[2]);
}

glm::dquat rotation_of_degrees(const double* degrees) {
  const double r = kPi / 180.0;
  return live::ik::from_euler(glm::dvec3(degrees[0] * r, degrees[1] * r, degrees[2] * r),
                              live::sdk::EulerOrder::XYZ);
}

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

// The rotation of a rigid bone-to-world matrix.
glm::dquat rotation_of(const live_mat4& m) {
  const glm::dmat3 r(m.m[0], m.m[1], m.m[2], m.m[4], m.m[5], m.m[6], m.m[8], m.m[9], m.m[10]);
  return glm::normalize(glm::quat_cast(r));
}

enum class GoalKind { point, object, path };

struct TaskSetup {
  std::string id;
  uint32_t character = 0;
  std::vector<uint32_t> chain;       // skeleton bones, root first
  std::vector<uint32_t> view_slots;  // where each chain bone is in the task's pose view
  uint32_t view_bone_count = 0;
  int32_t base_parent = -1;       // the chain root's parent bone
  live::ik::ChainBase rest_base;  // where the chain hangs at rest, if the host has no pose
  live::ik::ChainSettings chain_settings;
  live::ik::SolveSettings solve;
  GoalKind goal_kind = GoalKind::point;
  glm::dvec3 goal{0.0};
  std::string goal_object;
  glm::dvec3 goal_offset{0.0};
  live::ik::HermitePath path;
  bool has_goal_rotation = false;
  glm::dquat goal_rotation{1.0, 0.0, 0.0, 0.0};
};

class IkTask final : public live::sdk::Task {
 public:
  IkTask(const live::sdk::Host& host, TaskSetup setup)
      : host_(host),
        setup_(std::move(setup)),
        solver_(setup_.chain_settings),
        locals_(setup_.chain.size()) {
    last_goal_.position = setup_.goal;
  }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       live::sdk::Error& error) override {
    if (pose.bone_count != setup_.view_bone_count || pose.rotations == nullptr) {
      return error.failed("the pose view does not hold the task's bones");
    }
    const live::ik::ChainBase base = chain_base();
    for (size_t k = 0; k < locals_.size(); ++k)
      locals_[k] = to_dquat(pose.rotations[setup_.view_slots[k]]);
    update_goal(context);
    last_ = solver_.solve(base, last_goal_, setup_.solve, locals_);
    for (size_t k = 0; k < locals_.size(); ++k) {
      const glm::quat q = glm::normalize(glm::quat(locals_[k]));
      pose.rotations[setup_.view_slots[k]] = live_quat{q.x, q.y, q.z, q.w};
    }
    report(context);
    return LIVE_OK;
  }

  void end(live_end_reason, const live_eval_context& context) override {
    if (evaluated_ && !last_.reached) {
      log(LIVE_LOG_WARNING,
          "ik task '%s' ended %.3f m from its goal (the goal is out of reach), at %.3f s",
          context.time);
      std::snprintf(message_, sizeof message_, "ended %.3f m from its goal", last_.distance);
      set_status(message_);
    }
  }

 private:
  // Where the chain hangs this frame: from the previous frame's blended pose.
  live::ik::ChainBase chain_base() const {
    live_pose_snapshot snapshot{};
    const uint32_t root = setup_.chain.front();
    if (!host_.previous_pose(setup_.character, snapshot) || snapshot.world_matrices == nullptr ||
        snapshot.bone_count <= root) {
      return setup_.rest_base;
    }
    live::ik::ChainBase base;
    const live_mat4& m = snapshot.world_matrices[root];
    base.position = glm::dvec3(m.m[12], m.m[13], m.m[14]);
    if (setup_.base_parent >= 0) {
      base.parent_rotation = rotation_of(snapshot.world_matrices[setup_.base_parent]);
    }
    return base;
  }

  void update_goal(const live_eval_context& context) {
    switch (setup_.goal_kind) {
      case GoalKind::point:
        last_goal_.position = setup_.goal;
        last_goal_.rotation = setup_.goal_rotation;
        break;
      case GoalKind::path:
        last_goal_.position = setup_.path.at(context.u);
        last_goal_.rotation = setup_.goal_rotation;
        break;
      case GoalKind::object: {
        // The object may move, or go: without it the last goal it gave stays.
        live_scene_object object{};
        if (host_.find_object(setup_.goal_object.c_str(), object)) {
          const glm::dquat rotation = glm::normalize(to_dquat(object.rotation));
          last_goal_.position =
              glm::dvec3(object.position.x, object.position.y, object.position.z) +
              rotation * setup_.goal_offset;
          last_goal_.rotation = rotation * setup_.goal_rotation;
        }
        break;
      }
    }
    last_goal_.has_rotation = setup_.has_goal_rotation;
  }

  // Says when the goal goes out of reach, and again only when the distance left has doubled
  // since it last said so: a few lines per task at most, never one per frame.
  // The timeline shows the same (live.host.task-status/1), and "reached" once it is.
  void report(const live_eval_context& context) {
    evaluated_ = true;
    if (last_.reached) {
      if (reported_distance_ > 0.0 || !said_reached_) set_status("goal reached");
      reported_distance_ = 0.0;
      said_reached_ = true;
      return;
    }
    if (last_.distance <= 2.0 * reported_distance_) return;
    reported_distance_ = last_.distance;
    said_reached_ = false;
    log(LIVE_LOG_WARNING,
        "ik task '%s': the goal is out of reach, %.3f m from the effector, at %.3f s",
        context.time);
    std::snprintf(message_, sizeof message_, "goal out of reach: %.3f m left", last_.distance);
    set_status(message_);
  }

  void set_status(const char* text) {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return;
    if (status_ == nullptr) {
      status_ = static_cast<const live_host_task_status*>(
          host->get_extension(host, LIVE_HOST_TASK_STATUS_ID));
    }
    if (status_ != nullptr && status_->set_task_status != nullptr)
      status_->set_task_status(host, setup_.id.c_str(), text);
  }

  // Writes into a fixed buffer: evaluate() allocates nothing.
  void log(live_log_level level, const char* format, double time) {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->log == nullptr) return;
    std::snprintf(message_, sizeof message_, format, setup_.id.c_str(), last_.distance, time);
    host->log(host, level, message_);
  }

  live::sdk::Host host_;
  TaskSetup setup_;
  live::ik::Solver solver_;
  std::vector<glm::dquat> locals_;
  live::ik::SolveGoal last_goal_;
  live::ik::SolveResult last_;
  bool evaluated_ = false;
  double reported_distance_ = 0;  // the distance last logged as out of reach
  bool said_reached_ = false;
  const live_host_task_status* status_ = nullptr;
  char message_[LIVE_ERROR_MESSAGE_CAPACITY] = {};
};

class IkMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "ik", "Inverse kinematics", "LIVE", "1.0.0",
        "Moves a chain of bones so that its end effector reaches a point, a scene object or a "
        "path (CCD or two-bone IK, within the joint limits).",
        kParams);
    return kDescriptor;
  }

  IkMcm(const live::sdk::Host& host, const live_character& character)
      : host_(host), character_(character), skeleton_(*character.skeleton) {}

  live_status validate(const live_task_info& task, const live::sdk::Params& params,
                       live::sdk::Error& error) override {
    std::vector<uint32_t> chain;
    const std::string chain_error = resolve_chain(skeleton_, params.value("chain"), chain);
    if (!chain_error.empty()) return error.invalid_parameter("chain", chain_error);
    for (size_t k = 0; k < chain.size(); ++k) {
      if (task_slot(task, chain[k]) < 0) {
        return error.invalid_parameter(
            "chain", "the bone " + quoted(skeleton_.bone_names[chain[k]]) +
                         " is not among the task's bones; the task's bones must include the "
                         "chain's");
      }
    }
    const double threshold = params.number("threshold");
    if (!(threshold > 0)) {
      return error.invalid_parameter("threshold", "expected a distance above 0 m, found " +
                                                      live::sdk::format_number(threshold));
    }
    const bool has_point = params.value("goal").number_count > 0;
    const bool has_object = params.value("goal_object").text[0] != '\0';
    const bool has_path = params.value("path").number_count > 0;
    if (!has_point && !has_object && !has_path) {
      return error.invalid_parameter(
          "goal",
          "expected a goal: a point in goal, a scene object in goal_object, or a path of at least "
          "one point in path; found none (an empty path is no path)");
    }
    if (has_point + has_object + has_path > 1) {
      return error.invalid_parameter(has_path ? "path" : "goal_object",
                                     "expected one goal, found more: give goal, goal_object or "
                                     "path, only one of them");
    }
    if (has_path && !std::isfinite(task.end)) {
      return error.invalid_parameter(
          "path", "a path is followed over the task's normalised time, so the task needs an end");
    }
    if (has_object) {
      live_scene_object object{};
      const char* name = params.value("goal_object").text;
      if (!host_.find_object(name, object)) {
        return error.invalid_parameter(
            "goal_object", "expected an object of the scene, found \"" + std::string(name) + "\"");
      }
    }
    const bool two_bone = std::strcmp(params.value("solver").text, "two_bone") == 0;
    const bool has_rotation = params.value("goal_rotation").number_count > 0;
    if (two_bone && (chain.size() < 2 || chain.size() > 3)) {
      return error.invalid_parameter(
          "chain",
          "the two_bone solver takes 2 or 3 bones (upper, lower, and an optional end), "
          "found " +
              std::to_string(chain.size()));
    }
    if (two_bone && has_rotation && chain.size() != 3) {
      return error.invalid_parameter(
          "goal_rotation",
          "with the two_bone solver, a goal rotation needs a third, end bone "
          "in the chain (upper, lower, end)");
    }
    const live_param_value& pole = params.value("pole");
    if (pole.number_count > 0 && !(glm::length(vec3_of(pole.numbers)) > 0)) {
      return error.invalid_parameter("pole", "expected a direction, found the zero vector");
    }
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params, const live_eval_context&,
                                         live::sdk::Error& error) override {
    TaskSetup setup;
    setup.id = task.id != nullptr ? task.id : "";
    setup.character = character_.index;
    const std::string chain_error = resolve_chain(skeleton_, params.value("chain"), setup.chain);
    if (!chain_error.empty()) {
      error.invalid_parameter("chain", chain_error);
      return nullptr;
    }
    setup.view_bone_count = task.bone_count;
    for (uint32_t bone : setup.chain)
      setup.view_slots.push_back(static_cast<uint32_t>(task_slot(task, bone)));
    setup.base_parent = skeleton_.parents[setup.chain.front()];
    setup.rest_base = rest_base(setup.chain.front());

    const live_host_character* character = character_extension();
    for (uint32_t bone : setup.chain) {
      live::ik::ChainJoint joint;
      const live_vec3& offset = skeleton_.rest_offsets[bone];
      joint.offset = glm::dvec3(offset.x, offset.y, offset.z);
      joint.rest_rotation = to_dquat(skeleton_.rest_rotations[bone]);
      live_bone_properties properties{};
      if (character != nullptr && character->get_bone_properties != nullptr &&
          character->get_bone_properties(host_.c_host(), character_.index, bone, &properties) ==
              LIVE_OK) {
        joint.limit = live::ik::limit_from(properties);
      }
      setup.chain_settings.joints.push_back(joint);
    }
    setup.chain_settings.effector_offset = vec3_of(params.value("effector_offset").numbers);

    setup.solve.solver = std::strcmp(params.value("solver").text, "two_bone") == 0
                             ? live::ik::SolverKind::two_bone
                             : live::ik::SolverKind::ccd;
    setup.solve.threshold = params.number("threshold");
    setup.solve.max_iterations = static_cast<uint32_t>(params.number("max_iterations"));
    const live_param_value& pole = params.value("pole");
    setup.solve.has_pole = pole.number_count > 0;
    if (setup.solve.has_pole) setup.solve.pole = vec3_of(pole.numbers);

    const live_param_value& rotation = params.value("goal_rotation");
    setup.has_goal_rotation = rotation.number_count > 0;
    if (setup.has_goal_rotation) setup.goal_rotation = rotation_of_degrees(rotation.numbers);

    const live_param_value& path = params.value("path");
    const std::string object = params.value("goal_object").text;
    if (path.number_count > 0) {
      setup.goal_kind = GoalKind::path;
      std::vector<glm::dvec3> points;
      for (uint32_t k = 0; k + 2 < path.number_count; k += 3)
        points.push_back(vec3_of(path.numbers + k));
      setup.path = live::ik::HermitePath(std::move(points));
      setup.goal = setup.path.at(0.0);
    } else if (!object.empty()) {
      setup.goal_kind = GoalKind::object;
      setup.goal_object = object;
      setup.goal_offset = vec3_of(params.value("goal_offset").numbers);
      live_scene_object found{};
      if (host_.find_object(object.c_str(), found)) {
        const glm::dquat r = glm::normalize(to_dquat(found.rotation));
        setup.goal = glm::dvec3(found.position.x, found.position.y, found.position.z) +
                     r * setup.goal_offset;
      }
    } else {
      setup.goal = vec3_of(params.value("goal").numbers);
    }
    return std::make_unique<IkTask>(host_, std::move(setup));
  }

 private:
  const live_host_character* character_extension() const {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return nullptr;
    return static_cast<const live_host_character*>(
        host->get_extension(host, LIVE_HOST_CHARACTER_ID));
  }

  // The chain's root joint and its parent's rotation in the rest pose, by forward kinematics.
  live::ik::ChainBase rest_base(uint32_t root) const {
    std::vector<uint32_t> ancestors;
    for (int32_t b = static_cast<int32_t>(root); b >= 0; b = skeleton_.parents[b])
      ancestors.push_back(static_cast<uint32_t>(b));
    const live_vec3& t = character_.rest_root_translation;
    glm::dvec3 position(t.x, t.y, t.z);
    glm::dquat parent(1.0, 0.0, 0.0, 0.0), world(1.0, 0.0, 0.0, 0.0);
    for (size_t i = ancestors.size(); i-- > 0;) {
      const uint32_t bone = ancestors[i];
      if (bone != ancestors.back()) {
        const live_vec3& o = skeleton_.rest_offsets[bone];
        position += world * glm::dvec3(o.x, o.y, o.z);
      }
      parent = world;
      world = world * to_dquat(skeleton_.rest_rotations[bone]);
    }
    return live::ik::ChainBase{position, glm::normalize(parent)};
  }

  live::sdk::Host host_;
  live_character character_;
  const live_skeleton& skeleton_;
};

}  // namespace

LIVE_SDK_PLUGIN(kPluginDescriptor, IkMcm, live::ik::PlantMcm);
