// The character description (JSON beside a model) and the bone groups guessed from bone names.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "json_reader.hpp"
#include "live/host/character.hpp"

namespace live {

namespace {

using jsonio::json;

constexpr double kDegrees = std::numbers::pi / 180.0;

Result<glm::vec3> read_vec3(const jsonio::Reader& reader, const json& value,
                            const std::string& path, double min_value, double max_value) {
  if (!value.is_array() || value.size() != 3)
    return reader.expected(path, "an array of 3 numbers", value);
  glm::vec3 v(0.0f);
  for (size_t i = 0; i < 3; ++i) {
    auto x = reader.number(value[i], jsonio::index_path(path, i), min_value, max_value);
    if (!x) return x.error();
    v[static_cast<int>(i)] = static_cast<float>(x.value());
  }
  return v;
}

Result<JointLimit> read_limit(const jsonio::Reader& reader, const json& value,
                              const std::string& path, bool& twist_axis_given) {
  if (!value.is_object()) return reader.expected(path, "an object", value);
  if (auto bad = reader.check_keys(value, path,
                                   {"twist_axis", "swing_deg", "twist_deg", "euler_order",
                                    "min_deg", "max_deg"}))
    return *bad;
  JointLimit limit;
  const bool swing_twist = value.contains("swing_deg") || value.contains("twist_deg");
  const bool euler =
      value.contains("euler_order") || value.contains("min_deg") || value.contains("max_deg");
  if (swing_twist && euler)
    return reader.fail(path, "give either swing_deg/twist_deg or euler_order/min_deg/max_deg");
  if (!swing_twist && !euler)
    return reader.fail(path, "expected swing_deg and twist_deg, or euler_order, min_deg and "
                             "max_deg");
  if (value.contains("twist_axis")) {
    auto axis = read_vec3(reader, value["twist_axis"], jsonio::key_path(path, "twist_axis"), -1e3,
                          1e3);
    if (!axis) return axis.error();
    if (glm::length(axis.value()) < 1e-6f)
      return reader.fail(jsonio::key_path(path, "twist_axis"), "expected a non-zero direction");
    limit.twist_axis = glm::normalize(axis.value());
    twist_axis_given = true;
  }
  if (swing_twist) {
    limit.kind = JointLimit::Kind::swing_twist;
    if (value.contains("swing_deg")) {
      auto swing = reader.number(value["swing_deg"], jsonio::key_path(path, "swing_deg"), 0, 180);
      if (!swing) return swing.error();
      limit.swing_max = static_cast<float>(swing.value() * kDegrees);
    }
    if (value.contains("twist_deg")) {
      const std::string twist_path = jsonio::key_path(path, "twist_deg");
      const json& twist = value["twist_deg"];
      if (!twist.is_array() || twist.size() != 2)
        return reader.expected(twist_path, "[min, max] in degrees", twist);
      auto low = reader.number(twist[0], jsonio::index_path(twist_path, 0), -180, 180);
      if (!low) return low.error();
      auto high = reader.number(twist[1], jsonio::index_path(twist_path, 1), -180, 180);
      if (!high) return high.error();
      if (low.value() > high.value())
        return reader.fail(twist_path, "expected min <= max");
      limit.twist_min = static_cast<float>(low.value() * kDegrees);
      limit.twist_max = static_cast<float>(high.value() * kDegrees);
    }
    return limit;
  }
  limit.kind = JointLimit::Kind::euler;
  if (value.contains("euler_order")) {
    auto order = reader.text(value["euler_order"], jsonio::key_path(path, "euler_order"));
    if (!order) return order.error();
    if (!sdk::parse_euler_order(order.value().c_str(), limit.order))
      return reader.expected(jsonio::key_path(path, "euler_order"),
                             "one of XYZ, XZY, YXZ, YZX, ZXY, ZYX", value["euler_order"]);
  }
  for (const char* key : {"min_deg", "max_deg"}) {
    if (!value.contains(key)) return reader.fail(path, std::string("expected ") + key);
    auto angles = read_vec3(reader, value[key], jsonio::key_path(path, key), -180, 180);
    if (!angles) return angles.error();
    (std::string_view(key) == "min_deg" ? limit.euler_min : limit.euler_max) =
        angles.value() * static_cast<float>(kDegrees);
  }
  for (int axis = 0; axis < 3; ++axis)
    if (limit.euler_min[axis] > limit.euler_max[axis])
      return reader.fail(jsonio::key_path(path, "min_deg"),
                         std::string("expected min <= max on axis ") + char('x' + axis));
  return limit;
}

Result<BonePropertiesOverride> read_properties(const jsonio::Reader& reader, const json& value,
                                               const std::string& path) {
  if (!value.is_object()) return reader.expected(path, "an object", value);
  if (auto bad = reader.check_keys(value, path, {"mass", "stiffness", "damping", "limits"}))
    return *bad;
  BonePropertiesOverride properties;
  struct Field {
    const char* key;
    std::optional<float>* target;
    double min_value, max_value;
  };
  const Field fields[] = {{"mass", &properties.mass, 1e-4, 1e4},
                          {"stiffness", &properties.stiffness, 0, 1e6},
                          {"damping", &properties.damping, 0, 1e5}};
  for (const Field& field : fields) {
    if (!value.contains(field.key)) continue;
    auto x = reader.number(value[field.key], jsonio::key_path(path, field.key), field.min_value,
                           field.max_value);
    if (!x) return x.error();
    *field.target = static_cast<float>(x.value());
  }
  if (value.contains("limits")) {
    auto limit = read_limit(reader, value["limits"], jsonio::key_path(path, "limits"),
                            properties.twist_axis_given);
    if (!limit) return limit.error();
    properties.limit = limit.value();
  }
  return properties;
}

}  // namespace

Result<CharacterDescription> parse_character_description(std::string_view text,
                                                         const std::string& source) {
  const jsonio::Reader reader(source);
  auto parsed = reader.parse(text);
  if (!parsed) return parsed.error();
  const json& root = parsed.value();
  if (!root.is_object()) return reader.expected("", "an object", root);
  if (auto bad = reader.check_keys(root, "", {"groups", "defaults", "bones", "bvh_scale"}))
    return *bad;

  CharacterDescription description;
  description.source = source;
  if (root.contains("groups")) {
    const json& groups = root["groups"];
    if (!groups.is_object()) return reader.expected("groups", "an object of groups", groups);
    // JSON objects have no order, so groups that name groups are ordered here: each after the
    // groups it names. Names that are not groups are bones, checked against the model later.
    std::vector<BoneGroupSettings> pending;
    for (auto it = groups.begin(); it != groups.end(); ++it) {
      const std::string path = "groups." + it.key();
      if (!it.value().is_array() || it.value().empty())
        return reader.expected(path, "a non-empty array of bone or group names", it.value());
      BoneGroupSettings group{it.key(), {}};
      for (size_t m = 0; m < it.value().size(); ++m) {
        auto name = reader.text(it.value()[m], jsonio::index_path(path, m));
        if (!name) return name.error();
        group.members.push_back(name.value());
      }
      pending.push_back(std::move(group));
    }
    std::set<std::string> placed;
    while (!pending.empty()) {
      bool progressed = false;
      for (auto it = pending.begin(); it != pending.end();) {
        const bool ready = std::all_of(it->members.begin(), it->members.end(), [&](auto& m) {
          return placed.count(m) != 0 || !groups.contains(m);
        });
        if (!ready) {
          ++it;
          continue;
        }
        placed.insert(it->name);
        description.groups.push_back(std::move(*it));
        it = pending.erase(it);
        progressed = true;
      }
      if (!progressed)
        return reader.fail("groups." + pending.front().name,
                           "groups name each other in a circle");
    }
  }
  if (root.contains("defaults")) {
    auto defaults = read_properties(reader, root["defaults"], "defaults");
    if (!defaults) return defaults.error();
    description.defaults = defaults.value();
  }
  if (root.contains("bones")) {
    const json& bones = root["bones"];
    if (!bones.is_object()) return reader.expected("bones", "an object of bones", bones);
    for (auto it = bones.begin(); it != bones.end(); ++it) {
      auto properties = read_properties(reader, it.value(), "bones." + it.key());
      if (!properties) return properties.error();
      description.bones[it.key()] = properties.value();
    }
  }
  if (root.contains("bvh_scale")) {
    auto scale = reader.number(root["bvh_scale"], "bvh_scale", 1e-6, 1e3);
    if (!scale) return scale.error();
    description.bvh_scale = static_cast<float>(scale.value());
  }
  return description;
}

namespace {

enum class Side { none, left, right };
enum class Part { none, arm, leg, spine, head, hips };

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool contains_any(const std::string& text, std::initializer_list<std::string_view> words) {
  for (std::string_view word : words)
    if (text.find(word) != std::string::npos) return true;
  return false;
}

// The side a bone name gives: "LeftArm", "mixamorig:LeftArm", "arm_L", "upperarm01.L", "Arm.L",
// "L_Arm", CMU's "lhumerus" / "rfemur".
Side side_of(std::string_view raw, const std::string& name) {
  if (contains_any(name, {"left"})) return Side::left;
  if (contains_any(name, {"right"})) return Side::right;
  const std::string original(raw);
  auto ends_with = [&](std::string_view suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  auto starts_with = [&](std::string_view prefix) { return name.rfind(prefix, 0) == 0; };
  if (ends_with(".l") || ends_with("_l") || ends_with("-l") || starts_with("l_") ||
      starts_with("l.") || contains_any(name, {"_l_", ".l.", "_l.", ".l_"}))
    return Side::left;
  if (ends_with(".r") || ends_with("_r") || ends_with("-r") || starts_with("r_") ||
      starts_with("r.") || contains_any(name, {"_r_", ".r.", "_r.", ".r_"}))
    return Side::right;
  // CMU: a lower-case l or r glued to a known part name.
  for (std::string_view part : {"humerus", "radius", "wrist", "hand", "fingers", "thumb",
                                "clavicle", "femur", "tibia", "foot", "toes", "hipjoint"}) {
    if (name == std::string("l") + std::string(part)) return Side::left;
    if (name == std::string("r") + std::string(part)) return Side::right;
  }
  (void)original;
  return Side::none;
}

Part part_of(const std::string& name) {
  if (contains_any(name, {"head", "neck", "jaw", "eye", "skull"})) return Part::head;
  if (contains_any(name, {"shoulder", "clavicle", "collar", "arm", "humerus", "elbow", "radius",
                          "wrist", "hand", "finger", "thumb", "index", "middle", "ring", "pinky",
                          "palm", "carpal"}))
    return Part::arm;
  if (contains_any(name, {"upleg", "thigh", "femur", "knee", "shin", "tibia", "calf", "leg",
                          "foot", "ankle", "toe", "heel"}))
    return Part::leg;
  if (contains_any(name, {"hip", "pelvis", "root"})) return Part::hips;
  if (contains_any(name, {"spine", "back", "thorax", "chest", "torso", "abdomen", "waist",
                          "belly", "stomach"}))
    return Part::spine;
  return Part::none;
}

// The bones of each limb as the names give them, in the bones' order.
struct Limbs {
  std::vector<std::string> left_arm, right_arm, left_leg, right_leg, spine, head, hips;
};

// A bone's name as the guesses read it: lower case, without a rig prefix ("mixamorig:").
std::string plain_name(const std::string& name) {
  std::string plain = lower(name);
  if (const size_t colon = plain.rfind(':'); colon != std::string::npos) plain.erase(0, colon + 1);
  return plain;
}

Limbs guess_limbs(const std::vector<BoneSettings>& bones) {
  Limbs limbs;
  for (const BoneSettings& bone : bones) {
    const std::string name = plain_name(bone.name);
    const Part part = part_of(name);
    const Side side = side_of(bone.name, name);
    switch (part) {
      case Part::arm:
        if (side == Side::left) limbs.left_arm.push_back(bone.name);
        if (side == Side::right) limbs.right_arm.push_back(bone.name);
        break;
      case Part::leg:
        if (side == Side::left) limbs.left_leg.push_back(bone.name);
        if (side == Side::right) limbs.right_leg.push_back(bone.name);
        // A "hip joint" with a side is the top of a leg; without one it is the pelvis.
        break;
      case Part::hips:
        if (side == Side::left)
          limbs.left_leg.push_back(bone.name);
        else if (side == Side::right)
          limbs.right_leg.push_back(bone.name);
        else
          limbs.hips.push_back(bone.name);
        break;
      case Part::spine:
        if (side == Side::none) limbs.spine.push_back(bone.name);
        break;
      case Part::head:
        if (side == Side::none || contains_any(name, {"eye"})) limbs.head.push_back(bone.name);
        break;
      case Part::none:
        break;
    }
  }
  return limbs;
}

// The bones' hierarchy by index, for the feet: each bone's parent, -1 for a root or a parent
// that is not among the bones.
class Hierarchy {
 public:
  explicit Hierarchy(const std::vector<BoneSettings>& bones) : bones_(bones) {
    std::map<std::string, int> index;
    for (size_t b = 0; b < bones.size(); ++b)
      index.emplace(bones[b].name, static_cast<int>(b));
    for (const BoneSettings& bone : bones) {
      const auto found = index.find(bone.parent);
      parents_.push_back(bone.parent.empty() || found == index.end() ? -1 : found->second);
    }
  }
  int parent(int bone) const { return parents_[bone]; }
  bool is_under(int bone, int ancestor) const {
    for (int b = parents_[bone]; b >= 0; b = parents_[b])
      if (b == ancestor) return true;
    return false;
  }
  int first_child(int bone) const {
    for (size_t b = 0; b < parents_.size(); ++b)
      if (parents_[b] == bone) return static_cast<int>(b);
    return -1;
  }
  int find(const std::string& name) const {
    for (size_t b = 0; b < bones_.size(); ++b)
      if (bones_[b].name == name) return static_cast<int>(b);
    return -1;
  }
  // Where each joint stands in the rest pose, the root at the origin.
  std::vector<glm::vec3> rest_positions() const {
    std::vector<glm::vec3> positions(bones_.size());
    std::vector<glm::quat> rotations(bones_.size());
    for (size_t b = 0; b < bones_.size(); ++b) {
      const int p = parents_[b];
      rotations[b] = p < 0 ? bones_[b].rest_rotation : rotations[p] * bones_[b].rest_rotation;
      positions[b] = p < 0 ? glm::vec3(0.0f) : positions[p] + rotations[p] * bones_[b].offset;
    }
    return positions;
  }

 private:
  const std::vector<BoneSettings>& bones_;
  std::vector<int> parents_;
};

struct FootGuess {
  int heel = -1, toe = -1;
  bool found() const { return heel >= 0 && toe >= 0; }
};

// A foot from one leg's bone names: the heel is the first bone named foot or ankle, the toe the
// first bone under it named toe (else the heel's first child). A leg without such names ends in
// its heel and toe: its last bone and that bone's parent (RiggedFigure's leg_joint_L_3 and _5).
FootGuess foot_by_names(const std::vector<BoneSettings>& bones, const Hierarchy& hierarchy,
                        const std::vector<std::string>& leg) {
  FootGuess foot;
  for (const std::string& member : leg) {
    const std::string name = plain_name(member);
    if (contains_any(name, {"foot", "ankle"}) && !contains_any(name, {"toe"})) {
      foot.heel = hierarchy.find(member);
      break;
    }
  }
  if (foot.heel >= 0) {
    for (size_t b = 0; b < bones.size() && foot.toe < 0; ++b)
      if (contains_any(plain_name(bones[b].name), {"toe"}) &&
          hierarchy.is_under(static_cast<int>(b), foot.heel))
        foot.toe = static_cast<int>(b);
    if (foot.toe < 0) foot.toe = hierarchy.first_child(foot.heel);
    return foot;
  }
  if (leg.size() < 3) return foot;
  const int last = hierarchy.find(leg.back());
  const int parent = hierarchy.parent(last);
  if (parent >= 0 && std::find(leg.begin(), leg.end(), bones[parent].name) != leg.end())
    foot = FootGuess{parent, last};
  return foot;
}

// Feet from the rest pose alone, for joints without names (CesiumMan's node_N): the two lowest
// ends of chains, at about the same height, are the toes and their parents the heels; the
// character faces where the toes point from the heels, and its left is up x forward (+X for a
// character facing +Z, as glTF's).
std::pair<FootGuess, FootGuess> feet_by_rest_pose(const std::vector<BoneSettings>& bones,
                                                  const Hierarchy& hierarchy) {
  const std::vector<glm::vec3> rest = hierarchy.rest_positions();
  std::vector<int> leaves;
  float top = -1e30f, bottom = 1e30f;
  for (size_t b = 0; b < bones.size(); ++b) {
    top = std::max(top, rest[b].y);
    bottom = std::min(bottom, rest[b].y);
    if (hierarchy.first_child(static_cast<int>(b)) < 0 &&
        hierarchy.parent(static_cast<int>(b)) >= 0)
      leaves.push_back(static_cast<int>(b));
  }
  std::sort(leaves.begin(), leaves.end(), [&](int a, int b) { return rest[a].y < rest[b].y; });
  if (leaves.size() < 2) return {};
  const int a = leaves[0], b = leaves[1];
  // Two feet stand level, far below any other chain's end (four paws would be ambiguous).
  const float height = top - bottom;
  if (!(height > 0.0f) || rest[b].y - rest[a].y > 0.05f * height ||
      (leaves.size() > 2 && rest[leaves[2]].y - rest[a].y < 0.25f * height))
    return {};
  FootGuess first{hierarchy.parent(a), a}, second{hierarchy.parent(b), b};
  glm::vec3 forward = rest[a] - rest[first.heel] + rest[b] - rest[second.heel];
  forward.y = 0.0f;
  const glm::vec3 left = glm::cross(glm::vec3(0, 1, 0), forward);
  if (glm::length(left) < 1e-6f) return {};
  const float side = glm::dot(rest[a] - rest[b], left);
  if (std::fabs(side) < 1e-6f) return {};
  return side > 0.0f ? std::pair{first, second} : std::pair{second, first};
}

std::vector<BoneGroupSettings> foot_groups(const std::vector<BoneSettings>& bones,
                                           const Limbs& limbs) {
  const Hierarchy hierarchy(bones);
  std::pair<FootGuess, FootGuess> feet{foot_by_names(bones, hierarchy, limbs.left_leg),
                                       foot_by_names(bones, hierarchy, limbs.right_leg)};
  if (!feet.first.found() && !feet.second.found()) feet = feet_by_rest_pose(bones, hierarchy);
  std::vector<BoneGroupSettings> groups;
  for (const auto& [name, foot] : {std::pair{"left_foot", feet.first}, {"right_foot", feet.second}})
    if (foot.found()) groups.push_back({name, {bones[foot.heel].name, bones[foot.toe].name}});
  return groups;
}

}  // namespace

std::vector<BoneGroupSettings> guess_foot_groups(const std::vector<BoneSettings>& bones) {
  return foot_groups(bones, guess_limbs(bones));
}

std::vector<BoneGroupSettings> guess_bone_groups(const std::vector<BoneSettings>& bones) {
  const Limbs limbs = guess_limbs(bones);
  std::vector<BoneGroupSettings> groups;
  auto add = [&](const char* name, std::vector<std::string> members) {
    if (!members.empty()) groups.push_back({name, std::move(members)});
  };
  auto present = [&](std::initializer_list<const char*> names) {
    std::vector<std::string> members;
    for (const char* name : names)
      for (const auto& group : groups)
        if (group.name == name) members.push_back(name);
    return members;
  };
  add("left_arm", limbs.left_arm);
  add("right_arm", limbs.right_arm);
  add("arms", present({"left_arm", "right_arm"}));
  add("left_leg", limbs.left_leg);
  add("right_leg", limbs.right_leg);
  add("legs", present({"left_leg", "right_leg"}));
  add("spine", limbs.spine);
  add("head", limbs.head);
  add("upper_body", present({"spine", "head", "arms"}));
  std::vector<std::string> lower_body = limbs.hips;
  for (const auto& name : present({"legs"}))
    lower_body.push_back(name);
  add("lower_body", lower_body);
  for (BoneGroupSettings& foot : foot_groups(bones, limbs))
    groups.push_back(std::move(foot));
  return groups;
}

}  // namespace live
