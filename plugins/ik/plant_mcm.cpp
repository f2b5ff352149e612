#include "plant_mcm.hpp"

#include <live/status.h>
#include <live/cpp/skeleton.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "plant_leg.hpp"
#include "plant_underlying.hpp"

namespace live::ik {

namespace {

// The leg's contacts, as plant_leg.hpp describes them; the defaults are PlantSettings'.
constexpr PlantSettings kDefaults{};

constexpr live_param_info kParams[] = {
    sdk::param::texts("left_foot", "Left foot",
                      "The left foot's [heel, toe] joints: two bone names, or a group of two "
                      "bones. Empty: the character's group left_foot, else the bones LeftFoot "
                      "and LeftToe.",
                      0, 2, LIVE_PARAM_HINT_BONE),
    sdk::param::texts("right_foot", "Right foot",
                      "The right foot's [heel, toe] joints: two bone names, or a group of two "
                      "bones. Empty: the character's group right_foot, else the bones RightFoot "
                      "and RightToe.",
                      0, 2, LIVE_PARAM_HINT_BONE),
    sdk::param::number("contact_height", "Contact height",
                       "A heel or toe joint may plant within this height above its standing "
                       "height (its height in the rest pose).",
                       0, 0.5, kDefaults.contact_height, "m"),
    sdk::param::number("height_hysteresis", "Height hysteresis",
                       "A planted joint lets go when the motion under the task lifts it this much "
                       "above contact_height.",
                       0, 0.5, kDefaults.release_height - kDefaults.contact_height, "m"),
    sdk::param::number("contact_speed", "Contact speed",
                       "A heel or toe joint may plant when it moves (horizontally, in the motion "
                       "under the task) slower than this.",
                       0, 10, kDefaults.contact_speed, "m/s"),
    sdk::param::number("speed_hysteresis", "Speed hysteresis",
                       "A planted joint lets go when the motion under the task moves it this much "
                       "faster than contact_speed.",
                       0, 10, kDefaults.release_speed - kDefaults.contact_speed, "m/s"),
    sdk::param::number("release_time", "Release time",
                       "A lock that lets go eases back into the motion under the task over this "
                       "time.",
                       0.01, 5, kDefaults.release_time, "s"),
    sdk::param::number("release_error", "Release error",
                       "A lock that the leg holds worse than this (out of reach) lets go.", 0.001,
                       1, kDefaults.release_error, "m"),
    sdk::param::number("clearance", "Clearance",
                       "A heel or toe joint that is not planted and moves faster than "
                       "contact_speed is kept this far above its standing height.",
                       0, 0.5, kDefaults.clearance, "m"),
    sdk::param::number("lift_speed", "Lift speed", "How fast that clearance lift comes and goes.",
                       0.01, 10, kDefaults.lift_speed, "m/s"),
};

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

glm::dquat to_dquat(const live_quat& q) {
  return glm::dquat(q.w, q.x, q.y, q.z);
}

glm::dvec3 to_dvec3(const live_vec3& v) {
  return glm::dvec3(v.x, v.y, v.z);
}

// A leg: its hip, knee and ankle (heel) joints and the toe joint, skeleton bones.
struct Foot {
  uint32_t hip = 0, knee = 0, heel = 0, toe = 0;
};

// The foot's bones from a `left_foot` / `right_foot` value; an empty text, or why not.
std::string resolve_foot(const live_skeleton& skeleton, const live_param_value& value,
                         const char* group_name, const char* prefix, Foot& foot) {
  std::vector<std::string> names;
  for (uint32_t i = 0; i < value.text_count; ++i)
    names.push_back(value.texts[i]);
  const char* group = names.empty() ? group_name : names.size() == 1 ? names[0].c_str() : nullptr;
  int heel = -1, toe = -1;
  if (group != nullptr) {
    if (const live_bone_group* found = sdk::find_group(skeleton, group)) {
      if (found->bone_count != 2) {
        return "expected the group " + quoted(group) + " to hold two bones [heel, toe], found " +
               std::to_string(found->bone_count);
      }
      heel = static_cast<int>(found->bones[0]);
      toe = static_cast<int>(found->bones[1]);
    } else if (names.empty()) {
      // Until characters name their feet, the built-in humanoid's bones stand in.
      heel = sdk::find_bone(skeleton, (std::string(prefix) + "Foot").c_str());
      toe = sdk::find_bone(skeleton, (std::string(prefix) + "Toe").c_str());
      if (heel < 0 || toe < 0) {
        return "the character has no group " + quoted(group_name) + " ([heel, toe]) and no bones " +
               quoted(std::string(prefix) + "Foot") + " and " +
               quoted(std::string(prefix) + "Toe") + "; name the heel and toe bones";
      }
    } else {
      return "expected a group of two bones [heel, toe] or two bone names, found \"" + names[0] +
             "\", which is neither a group nor two bones";
    }
  } else {
    heel = sdk::find_bone(skeleton, names[0].c_str());
    toe = sdk::find_bone(skeleton, names[1].c_str());
    for (int k = 0; k < 2; ++k) {
      if ((k == 0 ? heel : toe) < 0) {
        return std::string(k == 0 ? "the heel" : "the toe") +
               ": expected a bone of the character, found \"" + names[k] + "\"";
      }
    }
  }
  if (skeleton.parents[toe] != heel) {
    return "the toe " + quoted(skeleton.bone_names[toe]) + " must be a child of the heel " +
           quoted(skeleton.bone_names[heel]);
  }
  const int knee = skeleton.parents[heel];
  const int hip = knee >= 0 ? skeleton.parents[knee] : -1;
  if (knee < 0 || hip < 0) {
    return "the heel " + quoted(skeleton.bone_names[heel]) +
           " needs a knee and a hip above it (its parent and grandparent)";
  }
  foot = Foot{static_cast<uint32_t>(hip), static_cast<uint32_t>(knee), static_cast<uint32_t>(heel),
              static_cast<uint32_t>(toe)};
  return "";
}

// Whether the task holds the whole leg (true), none of it (false), or refuses it: a text.
std::string leg_in_task(const live_skeleton& skeleton, const live_task_info& task, const Foot& foot,
                        bool& held) {
  const uint32_t bones[4] = {foot.hip, foot.knee, foot.heel, foot.toe};
  int in = 0, missing = -1, present = -1;
  for (int k = 0; k < 4; ++k) {
    if (sdk::task_slot(task, bones[k]) >= 0) {
      ++in;
      present = k;
    } else {
      missing = k;
    }
  }
  held = in == 4;
  if (in == 0 || in == 4) return "";
  return "the task holds " + quoted(skeleton.bone_names[bones[present]]) + " but not " +
         quoted(skeleton.bone_names[bones[missing]]) +
         ": a planted leg needs its hip, knee, ankle and toe bones (give the task the legs)";
}

// Where every joint is in the rest pose.
std::vector<glm::dvec3> rest_positions(const live_character& character,
                                       std::vector<glm::dquat>& rotations) {
  const live_skeleton& skeleton = *character.skeleton;
  std::vector<glm::dvec3> positions(skeleton.bone_count);
  rotations.assign(skeleton.bone_count, glm::dquat(1, 0, 0, 0));
  for (uint32_t b = 0; b < skeleton.bone_count; ++b) {
    const int32_t parent = skeleton.parents[b];
    const glm::dquat local = glm::normalize(to_dquat(skeleton.rest_rotations[b]));
    if (parent < 0) {
      positions[b] = to_dvec3(character.rest_root_translation);
      rotations[b] = local;
    } else {
      positions[b] = positions[parent] + rotations[parent] * to_dvec3(skeleton.rest_offsets[b]);
      rotations[b] = glm::normalize(rotations[parent] * local);
    }
  }
  return positions;
}

// Where the knee goes, in the thigh's frame: away from where the ankle goes when the knee bends
// (by the middle of its Euler range), or else the character's forward (+Z).
glm::dvec3 knee_side(const LegSettings& leg, const glm::dquat& thigh_rest_world) {
  const ChainJoint& knee = leg.joints[1];
  const glm::dvec3 straight = knee.offset + knee.rest_rotation * leg.joints[2].offset;
  if (knee.limit.kind == JointLimit::Kind::euler && glm::length(straight) > 1e-9) {
    const glm::dvec3 middle = 0.5 * (knee.limit.euler_min + knee.limit.euler_max);
    const glm::dquat bent = knee.rest_rotation * from_euler(middle, knee.limit.order);
    const glm::dvec3 moved = knee.offset + bent * leg.joints[2].offset - straight;
    const glm::dvec3 along = glm::normalize(straight);
    const glm::dvec3 side = -(moved - along * glm::dot(moved, along));
    if (glm::length(side) > 1e-6) return glm::normalize(side);
  }
  return glm::conjugate(thigh_rest_world) * glm::dvec3(0.0, 0.0, 1.0);
}

PlantSettings plant_settings(const sdk::Params& params) {
  PlantSettings s;
  s.contact_height = params.number("contact_height");
  s.release_height = s.contact_height + params.number("height_hysteresis");
  s.contact_speed = params.number("contact_speed");
  s.release_speed = s.contact_speed + params.number("speed_hysteresis");
  s.release_time = params.number("release_time");
  s.release_error = params.number("release_error");
  s.clearance = params.number("clearance");
  s.lift_speed = params.number("lift_speed");
  return s;
}

// One planted leg of a task: its bones, where they are in the task's pose view, its planter.
struct PlantedLeg {
  Foot foot;
  uint32_t base = 0;  // the hip's parent bone
  glm::dvec3 hip_offset{0.0};
  uint32_t slots[3] = {0, 0, 0};  // hip, knee, heel in the task's bones
  LegPlanter planter;
  bool stepping = false;  // as of its last frame
};

class PlantTask final : public sdk::Task {
 public:
  PlantTask(const sdk::Host& host, std::string id, uint32_t bone_count,
            std::vector<PlantedLeg> legs, UnderlyingPose underlying)
      : host_(host),
        id_(std::move(id)),
        bone_count_(bone_count),
        legs_(std::move(legs)),
        under_(std::move(underlying)) {
    const live_host* c_host = host_.c_host();
    if (c_host != nullptr && c_host->get_extension != nullptr) {
      metric_ = static_cast<const live_host_task_metric*>(
          c_host->get_extension(c_host, LIVE_HOST_TASK_METRIC_ID));
      status_ = static_cast<const live_host_task_status*>(
          c_host->get_extension(c_host, LIVE_HOST_TASK_STATUS_ID));
    }
  }

  bool track() { return under_.track(); }
  bool writes_every_rotation() const override { return true; }

  live_status evaluate(const live_eval_context& context, live_pose_view& pose,
                       sdk::Error& error) override {
    if (pose.bone_count != bone_count_ || (bone_count_ > 0 && pose.rotations == nullptr)) {
      return error.failed("the pose view does not hold the task's bones");
    }
    under_.read();
    const double dt = first_ ? 0.0 : context.time - last_time_;
    for (uint32_t k = 0; k < pose.bone_count; ++k) {
      const glm::dquat& q = under_.rotation(k);
      pose.rotations[k] = live_quat{static_cast<float>(q.x), static_cast<float>(q.y),
                                    static_cast<float>(q.z), static_cast<float>(q.w)};
    }
    if (pose.root_translation != nullptr) {
      const glm::dvec3& root = under_.root();
      *pose.root_translation = live_vec3{static_cast<float>(root.x), static_cast<float>(root.y),
                                         static_cast<float>(root.z)};
    }
    for (PlantedLeg& leg : legs_)
      plant(leg, dt, pose);
    first_ = false;
    last_time_ = context.time;
    report();
    return LIVE_OK;
  }

  void standby(const live_eval_context&) override { forget(); }
  void resume(const live_eval_context&) override { forget(); }

  void end(live_end_reason, const live_eval_context&) override {
    if (status_ == nullptr || status_->set_task_status == nullptr) return;
    char text[160];
    std::snprintf(text, sizeof text, "%u contacts, largest lock error %.1f mm", contacts_,
                  1000.0 * lock_error_);
    status_->set_task_status(host_.c_host(), id_.c_str(), text);
  }

 private:
  void forget() {
    for (PlantedLeg& leg : legs_) {
      leg.planter.reset();
      leg.stepping = false;
    }
    first_ = true;
  }

  void plant(PlantedLeg& leg, double dt, live_pose_view& pose) {
    const BoneWorld base = under_.world(leg.base);
    LegFrame frame;
    frame.base.position = base.position + base.rotation * leg.hip_offset;
    frame.base.parent_rotation = base.rotation;
    for (int j = 0; j < 3; ++j)
      frame.rotations[j] = under_.rotation(leg.slots[j]);
    // One foot steps at a time: a foot may leave its lock only while no other is stepping.
    bool other_stepping = false;
    for (const PlantedLeg& other : legs_)
      other_stepping = other_stepping || (&other != &leg && other.stepping);
    const LegStatus status = leg.planter.step(dt, frame, !other_stepping);
    leg.stepping = status.stepping;
    contacts_ += status.new_contacts;
    lock_error_ = std::max(lock_error_, status.lock_error);
    if (!status.solved) return;
    for (int j = 0; j < 3; ++j) {
      const glm::dquat q = glm::normalize(frame.rotations[j]);
      pose.rotations[leg.slots[j]] = live_quat{static_cast<float>(q.x), static_cast<float>(q.y),
                                               static_cast<float>(q.z), static_cast<float>(q.w)};
    }
  }

  // The figures for the motion report, every frame: the host allocates only for a name's first
  // report.
  void report() {
    if (metric_ == nullptr || metric_->set_task_metric == nullptr) return;
    metric_->set_task_metric(host_.c_host(), id_.c_str(), "lock_error_m", lock_error_);
    metric_->set_task_metric(host_.c_host(), id_.c_str(), "contacts", contacts_);
  }

  sdk::Host host_;
  std::string id_;
  uint32_t bone_count_ = 0;
  std::vector<PlantedLeg> legs_;
  UnderlyingPose under_;
  const live_host_task_metric* metric_ = nullptr;
  const live_host_task_status* status_ = nullptr;
  bool first_ = true;
  double last_time_ = 0.0;
  uint32_t contacts_ = 0;
  double lock_error_ = 0.0;
};

}  // namespace

const live_mcm_descriptor& PlantMcm::descriptor() {
  static constexpr live_mcm_descriptor kDescriptor = sdk::mcm_descriptor(
      "plant", "Foot planting", "LIVE", "1.0.0",
      "Holds the feet that the motion under the task plants (heel and toe contacts) in place "
      "with two-bone leg IK, eases them back when the motion lifts them, and keeps every foot "
      "out of the ground.",
      kParams);
  return kDescriptor;
}

PlantMcm::PlantMcm(const sdk::Host& host, const live_character& character)
    : host_(host), character_(character), skeleton_(*character.skeleton) {}

live_status PlantMcm::validate(const live_task_info& task, const sdk::Params& params,
                               sdk::Error& error) {
  Foot feet[2];
  const char* ids[2] = {"left_foot", "right_foot"};
  const char* prefixes[2] = {"Left", "Right"};
  for (int side = 0; side < 2; ++side) {
    const std::string why =
        resolve_foot(skeleton_, params.value(ids[side]), ids[side], prefixes[side], feet[side]);
    if (!why.empty()) return error.invalid_parameter(ids[side], why);
    bool held = false;
    const std::string partial = leg_in_task(skeleton_, task, feet[side], held);
    if (!partial.empty()) return error.invalid_parameter(ids[side], partial);
  }
  if (feet[0].heel == feet[1].heel || feet[0].heel == feet[1].toe || feet[0].toe == feet[1].heel ||
      feet[0].toe == feet[1].toe) {
    return error.invalid_parameter("right_foot", "expected another foot than left_foot's bones");
  }
  return LIVE_OK;
}

std::unique_ptr<sdk::Task> PlantMcm::start(const live_task_info& task, const sdk::Params& params,
                                           const live_eval_context&, sdk::Error& error) {
  const PlantSettings settings = plant_settings(params);
  std::vector<glm::dquat> rest_world;
  const std::vector<glm::dvec3> rest = rest_positions(character_, rest_world);
  const live_host* c_host = host_.c_host();
  const auto* character = c_host != nullptr && c_host->get_extension != nullptr
                              ? static_cast<const live_host_character*>(
                                    c_host->get_extension(c_host, LIVE_HOST_CHARACTER_ID))
                              : nullptr;
  auto joint_of = [&](uint32_t bone) {
    ChainJoint joint;
    joint.offset = to_dvec3(skeleton_.rest_offsets[bone]);
    joint.rest_rotation = glm::normalize(to_dquat(skeleton_.rest_rotations[bone]));
    live_bone_properties properties{};
    if (character != nullptr && character->get_bone_properties != nullptr &&
        character->get_bone_properties(c_host, character_.index, bone, &properties) == LIVE_OK) {
      joint.limit = limit_from(properties);
    }
    return joint;
  };

  std::vector<PlantedLeg> legs;
  std::vector<uint32_t> bases;
  const char* ids[2] = {"left_foot", "right_foot"};
  const char* prefixes[2] = {"Left", "Right"};
  for (int side = 0; side < 2; ++side) {
    Foot foot;
    const std::string why =
        resolve_foot(skeleton_, params.value(ids[side]), ids[side], prefixes[side], foot);
    bool held = false;
    if (!why.empty() || !leg_in_task(skeleton_, task, foot, held).empty()) {
      error.invalid_parameter(ids[side], why);
      return nullptr;
    }
    if (!held) continue;
    LegSettings leg;
    leg.joints = {joint_of(foot.hip), joint_of(foot.knee), joint_of(foot.heel)};
    leg.toe_offset = to_dvec3(skeleton_.rest_offsets[foot.toe]);
    leg.heel_height = rest[foot.heel].y;
    leg.toe_height = rest[foot.toe].y;
    leg.knee_side = knee_side(leg, rest_world[foot.hip]);
    leg.learn_knee_side = leg.joints[1].limit.kind != JointLimit::Kind::euler;
    // Level and across the foot as the character stands at rest.
    const glm::dvec3 across =
        glm::cross(glm::dvec3(0, 1, 0), rest_world[foot.heel] * leg.toe_offset);
    leg.foot_side = glm::conjugate(rest_world[foot.heel]) * across;
    PlantedLeg planted{foot,
                       static_cast<uint32_t>(skeleton_.parents[foot.hip]),
                       leg.joints[0].offset,
                       {static_cast<uint32_t>(sdk::task_slot(task, foot.hip)),
                        static_cast<uint32_t>(sdk::task_slot(task, foot.knee)),
                        static_cast<uint32_t>(sdk::task_slot(task, foot.heel))},
                       LegPlanter(settings, leg)};
    bases.push_back(planted.base);
    legs.push_back(std::move(planted));
  }
  const std::string id = task.id != nullptr ? task.id : "";
  if (legs.empty()) {
    host_.log(LIVE_LOG_WARNING, "plant task '" + id +
                                    "' holds neither leg (hip, knee, ankle and toe): it plants "
                                    "nothing and passes the motion under it through");
  }
  UnderlyingPose underlying(host_, id, character_.index, skeleton_,
                            std::vector<uint32_t>(task.bones, task.bones + task.bone_count), bases);
  auto started = std::make_unique<PlantTask>(host_, id, task.bone_count, std::move(legs),
                                             std::move(underlying));
  if (!started->track()) {
    host_.log(LIVE_LOG_WARNING, "plant task '" + id +
                                    "': the host gives no underlying pose "
                                    "(live.host.underlying-pose/2); it follows the previous "
                                    "frame's blended pose instead");
  }
  return started;
}

}  // namespace live::ik
