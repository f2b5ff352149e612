// The ik MCM: inverse kinematics on a chain of bones towards a goal, or aiming one of its axes.
//
// The goal is a point, a scene object (read every frame, it may move; its surface with contact
// "surface") or a path of points followed over the task's normalised time; the solvers are in
// ik_solver.hpp, the running task in ik_task.hpp. Joint limits come from the host's character
// extension when it has one. Only the chain's bones are written; any other bone of the task keeps
// the pose it was given.
#include <live/cpp/plugin.hpp>
#include <live/cpp/skeleton.hpp>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "ik_task.hpp"
#include "plant_mcm.hpp"

namespace {

using live::ik::kPi;

constexpr double kZero3[3] = {0, 0, 0};
constexpr double kPalmDown[3] = {0, -1, 0};
constexpr const char* kSolvers[] = {"dls", "ccd", "two_bone"};
constexpr const char* kContacts[] = {"point", "surface"};

// The chain comes last: the SDK checks values in this order, and a check of any other parameter
// must not stop first at a chain that a caller left empty.
constexpr live_param_info kParams[] = {
    live::sdk::param::numbers("goal", "Goal",
                              "The point the effector reaches (or an aim looks at), [x, y, z] in "
                              "world metres.",
                              3, 0, 1, -1000, 1000, nullptr, 0, "m"),
    live::sdk::param::text("goal_object", "Goal object",
                           "A scene object whose position (plus goal_offset) is the goal, read "
                           "every frame; with contact \"surface\", its surface.",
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
                              "The effector in the end bone's frame (the palm from the wrist; "
                              "the eyes, for an aim).",
                              3, 1, 1, -100, 100, kZero3, 3, "m"),
    live::sdk::param::numbers("aim_axis", "Aim axis",
                              "Aim instead of reach: this axis of the end bone (its frame), from "
                              "the effector, points at the goal.",
                              3, 0, 1, -1, 1, nullptr, 0, ""),
    live::sdk::param::choice("contact", "Contact",
                             "point (the goal is the object's position) or surface (the palm on "
                             "the face of goal_object that looks at the chain's root).",
                             kContacts, 2, "point"),
    live::sdk::param::numbers("surface_offset", "Surface offset",
                              "contact surface: the effector this far off the surface (default: "
                              "the end bone's solid's half thickness along palm_normal).",
                              1, 0, 1, 0, 1, nullptr, 0, "m"),
    live::sdk::param::numbers("palm_normal", "Palm normal",
                              "contact surface: the direction the palm faces, in the end bone's "
                              "frame (the built-in humanoid's right hand: -Y).",
                              3, 1, 1, -1, 1, kPalmDown, 3, ""),
    live::sdk::param::choice("solver", "Solver",
                             "dls (damped least squares, within the limits), ccd (cyclic "
                             "coordinate descent) or two_bone (analytic, for an arm or a leg).",
                             kSolvers, 3, "dls"),
    live::sdk::param::numbers("pole", "Pole",
                              "two_bone: a world point the middle joint (elbow, knee) points "
                              "towards; without one, the side the pose and the limits prefer. "
                              "Other solvers ignore it.",
                              3, 0, 1, -1000, 1000, nullptr, 0, "m"),
    live::sdk::param::text("pole_object", "Pole object",
                           "two_bone: a scene object the middle joint points towards.", "",
                           LIVE_PARAM_HINT_OBJECT),
    live::sdk::param::numbers("joint_weights", "Joint weights",
                              "One per chain bone, root first: how readily each moves (0 holds "
                              "it; a stiff spine 0.2 against an arm's 1). Default: all 1.",
                              1, 0, 64, 0, 10, nullptr, 0, ""),
    live::sdk::param::number("threshold", "Threshold",
                             "The solve stops when the effector is this close to the goal.", 0, 10,
                             0.001, "m"),
    live::sdk::param::number("angle_threshold", "Angle threshold",
                             "An orientation or an aim is met within this angle.", 0, 90, 0.5,
                             "deg"),
    live::sdk::param::integer("max_iterations", "Iteration cap",
                              "The most solver steps per frame (CCD sweeps, DLS steps over every "
                              "start); a reachable goal mostly takes 5 to 20.",
                              1, 1000, 150),
    live::sdk::param::integer("restarts", "Restarts",
                              "dls: other starts tried on a frame that ends short of the goal.", 0,
                              64, 8),
    live::sdk::param::required(live::sdk::param::texts(
        "chain", "Chain",
        "The bones from the chain's root to its end, parent to child; two names are the chain's "
        "ends (\"RightArm\", \"RightHand\": the bones between are filled in); or one group whose "
        "bones form such a line (\"right_arm\"). The task's bones must include them.",
        1, 64, LIVE_PARAM_HINT_BONE)),
};

constexpr live_plugin_descriptor kPluginDescriptor = {
    "org.live.ik", "Inverse kinematics", "LIVE", "1.0.0",
    "Moves a chain of bones so that its end reaches or aims at a goal: damped least squares, CCD "
    "or two-bone IK, within the joint limits; points, objects, surfaces, paths."};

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

// The bones from `top` down to `bottom`, root first, when bottom is below top; else empty.
std::vector<uint32_t> line_between(const live_skeleton& skeleton, uint32_t top, uint32_t bottom) {
  std::vector<uint32_t> line;
  for (int32_t b = static_cast<int32_t>(bottom); b >= 0; b = skeleton.parents[b]) {
    line.insert(line.begin(), static_cast<uint32_t>(b));
    if (static_cast<uint32_t>(b) == top) return line;
  }
  return {};
}

// The chain's bones, root first, from the `chain` value: bone names (two: the chain's ends), or
// one group. Returns an empty text on success, else why not.
std::string resolve_chain(const live_skeleton& skeleton, const live_param_value& chain,
                          std::vector<uint32_t>& bones) {
  bones.clear();
  if (chain.text_count == 1 && find_bone(skeleton, chain.texts[0]) < 0) {
    if (const live_bone_group* group = find_group(skeleton, chain.texts[0])) {
      bones.assign(group->bones, group->bones + group->bone_count);
      if (bones.empty()) return "the group " + quoted(chain.texts[0]) + " has no bones";
    }
  }
  const bool from_group = !bones.empty();
  if (!from_group) {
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
  if (!from_group && bones.size() == 2) {
    // The chain's two ends: the line from the first down to the second.
    const std::vector<uint32_t> line = line_between(skeleton, bones[0], bones[1]);
    if (line.empty() || bones[0] == bones[1]) {
      return "two bones name the chain's ends, the second below the first, but " +
             quoted(skeleton.bone_names[bones[1]]) + " is not below " +
             quoted(skeleton.bone_names[bones[0]]);
    }
    bones = line;
    return "";
  }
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

bool has_value(const live::sdk::Params& params, const char* id) {
  const live_param_value& value = params.value(id);
  return value.number_count > 0 || (value.text != nullptr && value.text[0] != '\0');
}

bool is_zero(const live::sdk::Params& params, const char* id) {
  const live_param_value& value = params.value(id);
  return value.number_count >= 3 && !(glm::length(vec3_of(value.numbers)) > 0);
}

class IkMcm final : public live::sdk::Mcm {
 public:
  static const live_mcm_descriptor& descriptor() {
    static constexpr live_mcm_descriptor kDescriptor = live::sdk::mcm_descriptor(
        "ik", "Inverse kinematics", "LIVE", "1.0.0",
        "Moves a chain of bones so that its end effector reaches a point, a scene object, its "
        "surface or a path, or aims an axis at one (damped least squares, CCD or two-bone IK, "
        "within the joint limits).",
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
    if (!(params.number("angle_threshold") > 0)) {
      return error.invalid_parameter("angle_threshold", "expected an angle above 0 deg, found 0");
    }
    if (live_status s = validate_goal(task, params, error); s != LIVE_OK) return s;
    if (live_status s = validate_solver(chain, params, error); s != LIVE_OK) return s;
    const live_param_value& weights = params.value("joint_weights");
    if (weights.number_count > 0 && weights.number_count != chain.size()) {
      return error.invalid_parameter("joint_weights", "expected one weight per chain bone (" +
                                                          std::to_string(chain.size()) + ": " +
                                                          bone_list(chain) + "), found " +
                                                          std::to_string(weights.number_count));
    }
    return LIVE_OK;
  }

  std::unique_ptr<live::sdk::Task> start(const live_task_info& task,
                                         const live::sdk::Params& params, const live_eval_context&,
                                         live::sdk::Error& error) override {
    live::ik::TaskSetup setup;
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
    setup_chain(params, setup);
    setup_solve(params, setup);
    setup_goal(params, setup);
    return std::make_unique<live::ik::IkTask>(host_, std::move(setup));
  }

 private:
  std::string bone_list(const std::vector<uint32_t>& chain) const {
    std::string names;
    for (uint32_t bone : chain)
      names += (names.empty() ? "" : ", ") + std::string(skeleton_.bone_names[bone]);
    return names;
  }

  // Exactly one goal, and the goal kinds that go together.
  live_status validate_goal(const live_task_info& task, const live::sdk::Params& params,
                            live::sdk::Error& error) const {
    const bool has_point = params.value("goal").number_count > 0;
    const bool has_object = has_value(params, "goal_object");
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
    for (const char* id : {"goal_object", "pole_object"}) {
      live_scene_object object{};
      const char* name = params.value(id).text;
      if (has_value(params, id) && !host_.find_object(name, object)) {
        return error.invalid_parameter(
            id, "expected an object of the scene, found \"" + std::string(name) + "\"");
      }
    }
    const bool has_rotation = params.value("goal_rotation").number_count > 0;
    const bool aim = params.value("aim_axis").number_count > 0;
    const bool surface = std::strcmp(params.value("contact").text, "surface") == 0;
    if (aim && is_zero(params, "aim_axis"))
      return error.invalid_parameter("aim_axis", "expected a direction, found the zero vector");
    if (aim && has_rotation) {
      return error.invalid_parameter("goal_rotation",
                                     "an aim sets the direction of aim_axis; give aim_axis or "
                                     "goal_rotation, not both");
    }
    if (surface && !has_object) {
      return error.invalid_parameter("contact",
                                     "contact \"surface\" puts the palm on goal_object's surface, "
                                     "so it needs a goal_object");
    }
    if (surface && (aim || has_rotation)) {
      return error.invalid_parameter(aim ? "aim_axis" : "goal_rotation",
                                     "contact \"surface\" turns the palm against the surface "
                                     "itself; it takes no aim_axis and no goal_rotation");
    }
    if (surface && !is_zero(params, "goal_offset")) {
      return error.invalid_parameter("goal_offset",
                                     "contact \"surface\" finds its point on the surface; "
                                     "goal_offset moves a point contact only");
    }
    if (surface && is_zero(params, "palm_normal"))
      return error.invalid_parameter("palm_normal", "expected a direction, found the zero vector");
    return LIVE_OK;
  }

  live_status validate_solver(const std::vector<uint32_t>& chain, const live::sdk::Params& params,
                              live::sdk::Error& error) const {
    const bool two_bone = std::strcmp(params.value("solver").text, "two_bone") == 0;
    const bool has_rotation = params.value("goal_rotation").number_count > 0 ||
                              std::strcmp(params.value("contact").text, "surface") == 0;
    if (two_bone && (chain.size() < 2 || chain.size() > 3)) {
      return error.invalid_parameter(
          "chain",
          "the two_bone solver takes 2 or 3 bones (upper, lower, and an optional end), found " +
              std::to_string(chain.size()));
    }
    if (two_bone && has_rotation && chain.size() != 3) {
      return error.invalid_parameter(
          "goal_rotation",
          "with the two_bone solver, a goal rotation needs a third, end bone in the chain "
          "(upper, lower, end)");
    }
    if (two_bone && params.value("aim_axis").number_count > 0) {
      return error.invalid_parameter("aim_axis",
                                     "the two_bone solver reaches, it does not aim: use dls or "
                                     "ccd for an aim");
    }
    const bool pole = params.value("pole").number_count > 0;
    const bool pole_object = has_value(params, "pole_object");
    if (pole && pole_object) {
      return error.invalid_parameter("pole_object",
                                     "expected one pole: give pole or pole_object, not both");
    }
    return LIVE_OK;
  }

  // The chain's joints: offsets, rest rotations, limits and weights.
  void setup_chain(const live::sdk::Params& params, live::ik::TaskSetup& setup) const {
    const live_param_value& weights = params.value("joint_weights");
    for (size_t k = 0; k < setup.chain.size(); ++k) {
      const uint32_t bone = setup.chain[k];
      live::ik::ChainJoint joint;
      const live_vec3& offset = skeleton_.rest_offsets[bone];
      joint.offset = glm::dvec3(offset.x, offset.y, offset.z);
      joint.rest_rotation = to_dquat(skeleton_.rest_rotations[bone]);
      live_bone_properties properties{};
      if (bone_properties(bone, properties)) joint.limit = live::ik::limit_from(properties);
      if (weights.number_count == setup.chain.size()) joint.weight = weights.numbers[k];
      setup.chain_settings.joints.push_back(joint);
    }
    setup.chain_settings.effector_offset = vec3_of(params.value("effector_offset").numbers);
  }

  void setup_solve(const live::sdk::Params& params, live::ik::TaskSetup& setup) const {
    const char* solver = params.value("solver").text;
    setup.solve.solver = std::strcmp(solver, "two_bone") == 0 ? live::ik::SolverKind::two_bone
                         : std::strcmp(solver, "ccd") == 0    ? live::ik::SolverKind::ccd
                                                              : live::ik::SolverKind::dls;
    setup.solve.threshold = params.number("threshold");
    setup.solve.angle_threshold = params.number("angle_threshold") * kPi / 180.0;
    setup.solve.max_iterations = static_cast<uint32_t>(params.number("max_iterations"));
    setup.solve.restarts = static_cast<uint32_t>(params.number("restarts"));
    const live_param_value& pole = params.value("pole");
    setup.has_pole_point = pole.number_count > 0;
    setup.solve.has_pole = setup.has_pole_point;
    if (setup.has_pole_point) setup.pole_point = vec3_of(pole.numbers);
    setup.pole_object = params.value("pole_object").text;
  }

  void setup_goal(const live::sdk::Params& params, live::ik::TaskSetup& setup) const {
    const live_param_value& rotation = params.value("goal_rotation");
    setup.has_goal_rotation = rotation.number_count > 0;
    if (setup.has_goal_rotation) setup.goal_rotation = rotation_of_degrees(rotation.numbers);
    const live_param_value& aim = params.value("aim_axis");
    setup.aim = aim.number_count > 0;
    if (setup.aim) setup.aim_axis = glm::normalize(vec3_of(aim.numbers));
    setup.surface = std::strcmp(params.value("contact").text, "surface") == 0;
    if (setup.surface) {
      setup.palm_normal = glm::normalize(vec3_of(params.value("palm_normal").numbers));
      const live_param_value& offset = params.value("surface_offset");
      setup.surface_offset =
          offset.number_count > 0 ? offset.numbers[0] : solid_half_thickness(setup);
    }

    const live_param_value& path = params.value("path");
    const std::string object = params.value("goal_object").text;
    if (path.number_count > 0) {
      setup.goal_kind = live::ik::GoalKind::path;
      std::vector<glm::dvec3> points;
      for (uint32_t k = 0; k + 2 < path.number_count; k += 3)
        points.push_back(vec3_of(path.numbers + k));
      setup.path = live::ik::HermitePath(std::move(points));
      setup.goal = setup.path.at(0.0);
    } else if (!object.empty()) {
      setup.goal_kind = live::ik::GoalKind::object;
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
  }

  // How far the end bone's solid reaches from its axis along the palm normal: a capsule's
  // radius, a box's half extent that way; 2 cm when the host describes no solid.
  double solid_half_thickness(const live::ik::TaskSetup& setup) const {
    live_bone_properties properties{};
    if (!bone_properties(setup.chain.back(), properties)) return 0.02;
    if (properties.shape == LIVE_SHAPE_CAPSULE) return properties.shape_size.x;
    const glm::dvec3 half =
        0.5 * glm::dvec3(properties.shape_size.x, properties.shape_size.y, properties.shape_size.z);
    return glm::dot(glm::abs(setup.palm_normal), half);
  }

  bool bone_properties(uint32_t bone, live_bone_properties& properties) const {
    const live_host* host = host_.c_host();
    if (host == nullptr || host->get_extension == nullptr) return false;
    const auto* character =
        static_cast<const live_host_character*>(host->get_extension(host, LIVE_HOST_CHARACTER_ID));
    return character != nullptr && character->get_bone_properties != nullptr &&
           character->get_bone_properties(host, character_.index, bone, &properties) == LIVE_OK;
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
