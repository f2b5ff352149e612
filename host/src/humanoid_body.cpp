// The built-in humanoid's body: one part per bone, placed on the bones' rest joints, merged into
// one skinned mesh by BodyMeshSettings.
//
// Made when the first humanoid is made, not at build time: it is a few milliseconds (bench_body)
// and deterministic, it follows the skeleton in humanoid.cpp without a generated file to keep in
// step, and nothing is stored in the program. The girths are a table here rather than the
// solids' radii: the limbs' are the same as their capsules', but the shape layer thins the
// torso, neck and head solids to leave room at the joints for dynamics, which a body must not.
#include <memory>
#include <string>

#include "live/host/humanoid.hpp"

namespace live {

namespace {

using Shape = BodyPartSettings::Shape;

// The rest pose's joints in model space (the humanoid's rest rotations are all identity).
class Joints {
 public:
  explicit Joints(const Skeleton& skeleton) : skeleton_(skeleton) {
    const auto parents = skeleton.parents();
    const auto offsets = skeleton.rest_offsets();
    positions_.resize(skeleton.bone_count());
    for (uint32_t bone = 0; bone < skeleton.bone_count(); ++bone)
      positions_[bone] =
          bone == 0 ? kHumanoidRootHeight
                    : positions_[static_cast<size_t>(parents[bone])] + to_glm(offsets[bone]);
  }
  glm::vec3 operator()(const std::string& name) const {
    return positions_[*skeleton_.find_bone(name)];
  }

 private:
  const Skeleton& skeleton_;
  std::vector<glm::vec3> positions_;
};

BodyPartSettings cone(std::string bone, glm::vec3 from, glm::vec3 to, float radius_from,
                      float radius_to, glm::vec3 side = {1, 0, 0}, float width = 1.0f,
                      float depth = 1.0f) {
  BodyPartSettings part;
  part.bone = std::move(bone);
  part.shape = Shape::round_cone;
  part.from = from;
  part.to = to;
  part.radius_from = radius_from;
  part.radius_to = radius_to;
  part.side = side;
  part.width = width;
  part.depth = depth;
  return part;
}

BodyPartSettings melting(BodyPartSettings part, float blend) {
  part.blend = blend;
  return part;
}

BodyPartSettings box(std::string bone, glm::vec3 center, glm::vec3 half_size, float rounding) {
  BodyPartSettings part;
  part.bone = std::move(bone);
  part.shape = Shape::rounded_box;
  part.center = center;
  part.half_size = half_size;
  part.rounding = rounding;
  return part;
}

}  // namespace

BodyMeshSettings humanoid_body_settings() {
  const Joints joint(*builtin_humanoid());
  BodyMeshSettings settings;
  settings.name = "humanoid body";
  settings.blend = 0.045f;
  // 1.6 cm: 8,400 vertices, smooth enough at a viewer's distance; the 1 cm grid's 22,000 made
  // ten humanoids' bodies cost live-studio's software renderer 8 times their capsules.
  settings.cell = 0.016f;
  std::vector<BodyPartSettings>& parts = settings.parts;
  // The trunk: the pelvis and the chest rounded boxes, wider than deep (metres), and between them
  // the abdomen, an elliptic cylinder reaching into both so that they melt into one torso.
  parts.push_back(
      box("Hips", joint("Hips") + glm::vec3(0, -0.02f, -0.005f), {0.15f, 0.09f, 0.1f}, 0.07f));
  parts.push_back(cone("Spine", joint("Spine") + glm::vec3(0, -0.03f, 0),
                       joint("Chest") + glm::vec3(0, 0.04f, 0), 0.085f, 0.088f, {1, 0, 0}, 1.55f,
                       1.12f));
  parts.push_back(
      box("Chest", joint("Chest") + glm::vec3(0, 0.09f, -0.005f), {0.15f, 0.12f, 0.1f}, 0.09f));
  parts.push_back(melting(cone("Neck", joint("Neck") + glm::vec3(0, -0.03f, -0.01f),
                               joint("Head") + glm::vec3(0, 0.03f, 0), 0.06f, 0.05f),
                          0.03f));
  // The skull above the head joint, narrower than deep.
  parts.push_back(cone("Head", joint("Head") + glm::vec3(0, 0.085f, 0.012f),
                       joint("Head") + glm::vec3(0, 0.14f, 0.018f), 0.09f, 0.086f, {1, 0, 0}, 0.84f,
                       1.0f));
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side;
    const float x = s == "Left" ? 1.0f : -1.0f;  // left is +X
    const glm::vec3 out(x, 0, 0), forward(0, 0, 1);
    // A limb's parts meet end to end and melt little (a large blend swells every joint); the
    // shoulder melts into the chest as a deltoid does.
    parts.push_back(
        melting(cone(s + "Shoulder", joint(s + "Shoulder") + glm::vec3(0, 0.01f, -0.01f),
                     joint(s + "Arm"), 0.055f, 0.056f),
                0.035f));
    parts.push_back(
        melting(cone(s + "Arm", joint(s + "Arm"), joint(s + "ForeArm"), 0.052f, 0.04f), 0.012f));
    // Forearm and hand flatter than wide, the palm facing down in the rest pose.
    parts.push_back(melting(cone(s + "ForeArm", joint(s + "ForeArm"), joint(s + "Hand"), 0.04f,
                                 0.03f, forward, 1.1f, 0.85f),
                            0.01f));
    parts.push_back(
        melting(cone(s + "Hand", joint(s + "Hand") + 0.01f * out, joint(s + "Hand") + 0.15f * out,
                     0.03f, 0.026f, forward, 1.35f, 0.55f),
                0.01f));
  }
  for (const char* side : {"Left", "Right"}) {
    const std::string s = side;
    parts.push_back(melting(cone(s + "UpLeg", joint(s + "UpLeg"), joint(s + "Leg"), 0.078f, 0.052f,
                                 {1, 0, 0}, 0.92f, 1.0f),
                            0.03f));
    parts.push_back(
        melting(cone(s + "Leg", joint(s + "Leg"), joint(s + "Foot"), 0.052f, 0.037f), 0.012f));
    // Heel to the ball of the foot and on to the toes, flat soles near the ground.
    const glm::vec3 ball = joint(s + "Toe") + glm::vec3(0, 0.008f, -0.015f);
    parts.push_back(melting(cone(s + "Foot", joint(s + "Foot") + glm::vec3(0, -0.045f, -0.035f),
                                 ball, 0.04f, 0.034f, {1, 0, 0}, 1.0f, 0.72f),
                            0.015f));
    parts.push_back(melting(cone(s + "Toe", ball, joint(s + "Toe") + glm::vec3(0, 0.004f, 0.05f),
                                 0.032f, 0.024f, {1, 0, 0}, 1.05f, 0.68f),
                            0.01f));
  }
  return settings;
}

std::shared_ptr<const Mesh> humanoid_body() {
  static const std::shared_ptr<const Mesh> body = [] {
    auto made = humanoid_body_settings().create(*builtin_humanoid());
    // The settings are fixed in this file; a failure here is a bug that the tests catch.
    if (!made) throw std::logic_error("built-in humanoid body: " + made.error().message);
    return std::make_shared<const Mesh>(std::move(made.value()));
  }();
  return body;
}

}  // namespace live
