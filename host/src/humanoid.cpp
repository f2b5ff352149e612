#include "live/host/humanoid.hpp"

#include <stdexcept>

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

}  // namespace live
