#include "live/host/humanoid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>

namespace live {

SkeletonSettings humanoid_settings() {
  SkeletonSettings settings;
  auto bone = [&](const char* name, const char* parent, float x, float y, float z) {
    settings.bones.push_back(BoneSettings{name, parent, glm::vec3(x, y, z), glm::quat(1, 0, 0, 0)});
  };
  // Proportions of an adult of about 1.75 m.
  bone("Hips", "", 0.0f, 0.0f, 0.0f);
  bone("Spine", "Hips", 0.0f, 0.10f, 0.0f);
  bone("Chest", "Spine", 0.0f, 0.15f, 0.0f);
  bone("Neck", "Chest", 0.0f, 0.20f, 0.0f);
  bone("Head", "Neck", 0.0f, 0.10f, 0.0f);
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;  // left is +X
    const std::string s = side == 0 ? "Left" : "Right";
    auto name = [&](const char* part) { return s + part; };
    settings.bones.push_back({name("Shoulder"), "Chest", {0.04f * x, 0.17f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back(
        {name("Arm"), name("Shoulder"), {0.14f * x, 0.0f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back({name("ForeArm"), name("Arm"), {0.28f * x, 0.0f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back(
        {name("Hand"), name("ForeArm"), {0.25f * x, 0.0f, 0.0f}, {1, 0, 0, 0}});
  }
  for (int side = 0; side < 2; ++side) {
    const float x = side == 0 ? 1.0f : -1.0f;
    const std::string s = side == 0 ? "Left" : "Right";
    auto name = [&](const char* part) { return s + part; };
    settings.bones.push_back({name("UpLeg"), "Hips", {0.09f * x, -0.05f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back({name("Leg"), name("UpLeg"), {0.0f, -0.42f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back({name("Foot"), name("Leg"), {0.0f, -0.40f, 0.0f}, {1, 0, 0, 0}});
    settings.bones.push_back({name("Toe"), name("Foot"), {0.0f, -0.06f, 0.14f}, {1, 0, 0, 0}});
  }
  settings.groups = {
      {"left_arm", {"LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand"}},
      {"right_arm", {"RightShoulder", "RightArm", "RightForeArm", "RightHand"}},
      {"arms", {"left_arm", "right_arm"}},
      {"left_leg", {"LeftUpLeg", "LeftLeg", "LeftFoot", "LeftToe"}},
      {"right_leg", {"RightUpLeg", "RightLeg", "RightFoot", "RightToe"}},
      {"legs", {"left_leg", "right_leg"}},
      {"spine", {"Spine", "Chest"}},
      {"head", {"Neck", "Head"}},
      {"upper_body", {"spine", "head", "arms"}},
      {"lower_body", {"Hips", "legs"}},
      // [heel joint, toe joint]: the feet the motion report and foot planting use.
      {"left_foot", {"LeftFoot", "LeftToe"}},
      {"right_foot", {"RightFoot", "RightToe"}},
  };
  return settings;
}

std::shared_ptr<const Skeleton> builtin_humanoid() {
  static const std::shared_ptr<const Skeleton> skeleton = [] {
    auto created = humanoid_settings().create();
    // The settings are fixed in this file; a failure here is a bug that the tests catch.
    if (!created) throw std::logic_error("built-in humanoid: " + created.error().message);
    return created.value();
  }();
  return skeleton;
}

namespace {

constexpr float kPi = 3.14159265f;
constexpr float kDeg = kPi / 180.0f;

// A capsule from `from` to `to` (bone frame), as rings of `segments` vertices around the axis.
Mesh capsule_mesh(const std::string& name, uint32_t bone, glm::vec3 from, glm::vec3 to,
                  float radius, glm::vec4 color) {
  constexpr int kSegments = 12, kHemisphereRings = 4;
  Mesh mesh;
  mesh.name = name;
  mesh.rigid_bone = static_cast<int32_t>(bone);
  mesh.base_color = color;
  glm::vec3 axis = to - from;
  const float length = glm::length(axis);
  axis = length > 1e-6f ? axis / length : glm::vec3(0, 1, 0);
  const glm::vec3 helper = std::fabs(axis.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(axis, helper));
  const glm::vec3 v = glm::cross(axis, u);
  // Rings from the bottom pole to the top pole: a hemisphere at each end of the cylinder.
  std::vector<std::pair<float, float>> rings;  // (height along the axis, ring radius)
  for (int r = 0; r <= kHemisphereRings; ++r) {
    const float a = -kPi / 2 + kPi / 2 * static_cast<float>(r) / kHemisphereRings;
    rings.push_back({radius * std::sin(a), radius * std::cos(a)});
  }
  // Without a cylinder the two equators coincide: keep one, or its band of triangles is flat.
  for (int r = length > 1e-6f ? 0 : 1; r <= kHemisphereRings; ++r) {
    const float a = kPi / 2 * static_cast<float>(r) / kHemisphereRings;
    rings.push_back({length + radius * std::sin(a), radius * std::cos(a)});
  }
  for (size_t r = 0; r < rings.size(); ++r) {
    const auto [height, ring_radius] = rings[r];
    const glm::vec3 centre = from + axis * std::clamp(height, 0.0f, length);
    for (int s = 0; s < kSegments; ++s) {
      const float a = 2 * kPi * static_cast<float>(s) / kSegments;
      const glm::vec3 around = u * std::cos(a) + v * std::sin(a);
      const glm::vec3 position = from + axis * height + around * ring_radius;
      mesh.positions.push_back(position);
      const glm::vec3 normal = position - centre;
      mesh.normals.push_back(glm::length(normal) > 1e-9f ? glm::normalize(normal) : -axis);
    }
  }
  for (uint32_t r = 0; r + 1 < rings.size(); ++r) {
    for (uint32_t s = 0; s < kSegments; ++s) {
      const uint32_t a = r * kSegments + s, b = r * kSegments + (s + 1) % kSegments;
      const uint32_t c = a + kSegments, d = b + kSegments;
      if (rings[r].second > 1e-6f) mesh.indices.insert(mesh.indices.end(), {a, b, d});
      if (rings[r + 1].second > 1e-6f) mesh.indices.insert(mesh.indices.end(), {a, d, c});
    }
  }
  return mesh;
}

Mesh box_mesh(const std::string& name, uint32_t bone, glm::vec3 centre, glm::vec3 size,
              glm::vec4 color) {
  Mesh mesh;
  mesh.name = name;
  mesh.rigid_bone = static_cast<int32_t>(bone);
  mesh.base_color = color;
  const glm::vec3 h = size * 0.5f;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      glm::vec3 normal(0.0f);
      normal[axis] = static_cast<float>(sign);
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
      for (int corner = 0; corner < 4; ++corner) {
        glm::vec3 p = normal * h[axis];
        p[a1] = ((corner & 1) ? 1.0f : -1.0f) * h[a1];
        p[a2] = ((corner & 2) ? 1.0f : -1.0f) * h[a2];
        mesh.positions.push_back(centre + p);
        mesh.normals.push_back(normal);
      }
      // Counter-clockwise seen from outside, whichever way the face looks.
      if (sign > 0)
        mesh.indices.insert(mesh.indices.end(),
                            {first, first + 1, first + 3, first, first + 3, first + 2});
      else
        mesh.indices.insert(mesh.indices.end(),
                            {first, first + 3, first + 1, first, first + 2, first + 3});
    }
  }
  return mesh;
}

JointLimit swing_twist(float swing_deg, float twist_min_deg, float twist_max_deg) {
  JointLimit limit;
  limit.kind = JointLimit::Kind::swing_twist;
  limit.swing_max = swing_deg * kDeg;
  limit.twist_min = twist_min_deg * kDeg;
  limit.twist_max = twist_max_deg * kDeg;
  return limit;
}

JointLimit euler_limit(glm::vec3 min_deg, glm::vec3 max_deg) {
  JointLimit limit;
  limit.kind = JointLimit::Kind::euler;
  limit.order = EulerOrder::XYZ;
  limit.euler_min = min_deg * kDeg;
  limit.euler_max = max_deg * kDeg;
  return limit;
}

// Masses after Winter's segment fractions for a body of about 70 kg; muscles scale with them.
// One entry per bone, in the skeleton's order (humanoid_settings()).
struct HumanoidBone {
  float mass;
  JointLimit limit;
};

std::vector<HumanoidBone> humanoid_bone_table() {
  std::vector<HumanoidBone> table = {
      {10.0f, {}},
      {8.0f, swing_twist(30, -30, 30)},
      {14.0f, swing_twist(25, -30, 30)},
      {1.5f, swing_twist(40, -60, 60)},
      {5.0f, swing_twist(40, -60, 60)},
  };
  for (const char* side : {"Left", "Right"}) {
    const float s = std::string_view(side) == "Left" ? 1.0f : -1.0f;
    // In the T-pose the arm lies along +-X: the elbow folds the forearm forward (+Z), which
    // is a turn about Y, negative on the left and positive on the right.
    const glm::vec3 elbow_min = s > 0 ? glm::vec3(-90, -150, -5) : glm::vec3(-90, 0, -5);
    const glm::vec3 elbow_max = s > 0 ? glm::vec3(90, 0, 5) : glm::vec3(90, 150, 5);
    table.push_back({1.5f, swing_twist(25, -15, 15)});
    table.push_back({2.0f, swing_twist(110, -90, 90)});
    table.push_back({1.2f, euler_limit(elbow_min, elbow_max)});
    table.push_back({0.45f, swing_twist(75, -20, 20)});
  }
  for (int side = 0; side < 2; ++side) {
    // The leg hangs along -Y: the knee folds the shin backwards (-Z), a positive turn about X.
    table.push_back({7.0f, swing_twist(110, -45, 45)});
    table.push_back({3.25f, euler_limit({0, -5, -5}, {150, 5, 5})});
    table.push_back({1.0f, swing_twist(45, -20, 20)});
    table.push_back({0.2f, swing_twist(40, -5, 5)});
  }
  return table;
}

}  // namespace

std::shared_ptr<Character> make_humanoid_character(const std::string& name) {
  auto character = std::make_shared<Character>();
  character->name = name;
  character->source = "builtin:humanoid";
  character->skeleton = builtin_humanoid();
  character->rest_root_translation = kHumanoidRootHeight;
  character->body = humanoid_body();
  const Skeleton& skeleton = *character->skeleton;
  const auto parents = skeleton.parents();
  const auto offsets = skeleton.rest_offsets();

  const std::vector<HumanoidBone> table = humanoid_bone_table();
  const glm::vec4 torso_color(0.30f, 0.42f, 0.68f, 1.0f), limb_color(0.82f, 0.70f, 0.58f, 1.0f);
  character->bone_properties.resize(skeleton.bone_count());
  for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone) {
    const std::string& bone_name = skeleton.bone_name(bone);
    BoneProperties& properties = character->bone_properties[bone];
    properties.mass = table[bone].mass;
    properties.stiffness = 30.0f + 20.0f * properties.mass;
    properties.damping = 0.1f * properties.stiffness;
    properties.limit = table[bone].limit;

    glm::vec3 child(0.0f);
    for (uint32_t c = bone + 1; c < skeleton.bone_count(); ++c)
      if (parents[c] == static_cast<int32_t>(bone)) {
        child = to_glm(offsets[c]);
        break;
      }
    const bool torso = bone <= 4;
    const glm::vec4 color = torso ? torso_color : limb_color;
    auto ends_with = [&](std::string_view suffix) {
      return bone_name.size() >= suffix.size() &&
             bone_name.compare(bone_name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    if (bone_name == "Hips") {
      properties.shape = LIVE_SHAPE_BOX;
      properties.shape_size = {0.30f, 0.16f, 0.20f};
      properties.shape_center = {0.0f, -0.02f, 0.0f};
      properties.limit.twist_axis = {0, 1, 0};
      character->shape.meshes.push_back(
          box_mesh(bone_name, bone, properties.shape_center, properties.shape_size, color));
      continue;
    }
    if (bone_name == "Head") {
      child = {0.0f, 0.2f, 0.0f};
    } else if (ends_with("Hand")) {
      child = glm::normalize(to_glm(offsets[bone])) * 0.17f;
    } else if (ends_with("Toe")) {
      child = {0.0f, 0.0f, 0.07f};
    }
    const float length = glm::length(child);
    properties.limit.twist_axis = child / length;
    float radius = 0.045f;
    if (bone_name == "Spine" || bone_name == "Chest") radius = 0.12f;
    if (bone_name == "Head") radius = 0.095f;
    if (bone_name == "Neck") radius = 0.05f;
    if (ends_with("UpLeg")) radius = 0.075f;
    if (ends_with("Leg") && !ends_with("UpLeg")) radius = 0.055f;
    if (ends_with("ForeArm")) radius = 0.04f;
    if (ends_with("Hand") || ends_with("Foot") || ends_with("Toe")) radius = 0.035f;
    if (ends_with("Shoulder")) radius = 0.04f;
    // The capsule spans the bone but leaves its ends free for the next one's round cap; a bone
    // too short for its radius gets a thinner capsule (a sphere at the limit), so that the
    // solid physics uses and the mesh drawn are the same shape.
    const glm::vec3 axis = child / length;
    const float inset = std::min(radius, 0.45f * length) * 0.5f;
    const glm::vec3 first = axis * (bone_name == "Head" ? 0.005f : inset);
    const glm::vec3 last = child - axis * inset;
    const float span = glm::length(last - first);
    radius = std::min(radius, 0.5f * span);
    const glm::vec3 from = first + axis * radius, to = last - axis * radius;
    properties.shape = LIVE_SHAPE_CAPSULE;
    properties.shape_size = {radius, glm::length(to - from), 0.0f};
    properties.shape_center = (from + to) * 0.5f;
    character->shape.meshes.push_back(capsule_mesh(bone_name, bone, from, to, radius, color));
  }
  // Its idle: the library's `idle` clip once it has one (the captured clips), else `stand`.
  character->idle = playback_idle({"idle", "stand"}, false, "builtin:humanoid");
  return character;
}

}  // namespace live
