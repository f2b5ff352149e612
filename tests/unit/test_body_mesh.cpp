// The body mesh job (BodyMeshSettings) and the built-in humanoid's body: one closed, connected,
// outward mesh that encloses the skeleton, a person's size and shape, skinned so that a bent
// limb carries its vertices, the same on every run; bad settings refused with the field named.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "live/host/body_mesh.hpp"
#include "live/host/humanoid.hpp"

namespace live {
namespace {

const Mesh& body() {
  return *humanoid_body();
}

const Skeleton& skeleton() {
  return *builtin_humanoid();
}

uint32_t bone(const char* name) {
  return *skeleton().find_bone(name);
}

// The rest pose's joint positions (the humanoid's rest rotations are identity).
std::vector<glm::vec3> rest_joints() {
  auto character = make_humanoid_character();
  std::vector<glm::vec3> joints;
  for (const glm::mat4& world : character->rest_world_matrices())
    joints.emplace_back(world[3]);
  return joints;
}

// How many times a ray from `origin` along +Z crosses the mesh (Möller-Trumbore).
// How many separate pieces the mesh's triangles make (vertices joined by a triangle are one
// piece; union-find with path halving).
size_t connected_pieces(const Mesh& mesh) {
  std::vector<uint32_t> root(mesh.positions.size());
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](uint32_t v) {
    while (root[v] != v)
      v = root[v] = root[root[v]];
    return v;
  };
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    root[find(mesh.indices[t + 1])] = find(mesh.indices[t]);
    root[find(mesh.indices[t + 2])] = find(mesh.indices[t]);
  }
  std::set<uint32_t> pieces;
  for (uint32_t v = 0; v < mesh.positions.size(); ++v)
    pieces.insert(find(v));
  return pieces.size();
}

int crossings(const Mesh& mesh, glm::vec3 origin) {
  const glm::vec3 direction(0.0f, 0.0f, 1.0f);
  int count = 0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[t]];
    const glm::vec3 b = mesh.positions[mesh.indices[t + 1]];
    const glm::vec3 c = mesh.positions[mesh.indices[t + 2]];
    const glm::vec3 e1 = b - a, e2 = c - a;
    const glm::vec3 h = glm::cross(direction, e2);
    const float det = glm::dot(e1, h);
    if (std::fabs(det) < 1e-12f) continue;
    const glm::vec3 s = origin - a;
    const float u = glm::dot(s, h) / det;
    if (u < 0.0f || u > 1.0f) continue;
    const glm::vec3 q = glm::cross(s, e1);
    const float v = glm::dot(direction, q) / det;
    if (v < 0.0f || u + v > 1.0f) continue;
    if (glm::dot(e2, q) / det > 0.0f) ++count;
  }
  return count;
}

TEST(HumanoidBody, IsOneSkinnedMeshWithValidAttributes) {
  const Mesh& mesh = body();
  EXPECT_TRUE(mesh.skinned());
  const size_t vertices = mesh.positions.size();
  // Detailed enough to shade smoothly, small enough to skin every frame on the CPU.
  EXPECT_GT(vertices, 5000u);
  EXPECT_LT(vertices, 60000u);
  ASSERT_EQ(mesh.normals.size(), vertices);
  ASSERT_EQ(mesh.joints.size(), vertices);
  ASSERT_EQ(mesh.weights.size(), vertices);
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (uint32_t index : mesh.indices)
    ASSERT_LT(index, vertices);
  for (size_t v = 0; v < vertices; ++v) {
    ASSERT_NEAR(glm::length(mesh.normals[v]), 1.0f, 1e-4f) << v;
    float sum = 0.0f;
    for (int k = 0; k < 4; ++k) {
      ASSERT_GE(mesh.weights[v][k], 0.0f);
      if (mesh.weights[v][k] > 0.0f) {
        ASSERT_LT(mesh.joints[v][k], skeleton().bone_count());
      }
      sum += mesh.weights[v][k];
    }
    ASSERT_NEAR(sum, 1.0f, 1e-5f) << v;
  }
  // Every humanoid shares it.
  EXPECT_EQ(make_humanoid_character()->body.get(), humanoid_body().get());
}

// Closed: every edge is shared by triangles on both sides (none is a border). Connected: one
// piece from head to toes, no gap at the knees, neck or torso. Outward: a positive volume.
TEST(HumanoidBody, IsClosedConnectedAndOutward) {
  const Mesh& mesh = body();
  std::map<std::pair<uint32_t, uint32_t>, int> edges;  // directed edge: uses
  for (size_t t = 0; t < mesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e)
      ++edges[{mesh.indices[t + e], mesh.indices[t + (e + 1) % 3]}];
  size_t borders = 0;
  for (const auto& [edge, uses] : edges) {
    const auto back = edges.find({edge.second, edge.first});
    if (back == edges.end() || back->second != uses) ++borders;
  }
  EXPECT_EQ(borders, 0u);

  EXPECT_EQ(connected_pieces(mesh), 1u);

  double volume = 0.0;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const glm::dvec3 a = mesh.positions[mesh.indices[t]];
    const glm::dvec3 b = mesh.positions[mesh.indices[t + 1]];
    const glm::dvec3 c = mesh.positions[mesh.indices[t + 2]];
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  // An adult of about 72 kg (the humanoid's masses) is about 0.07 m³.
  EXPECT_GT(volume, 0.05);
  EXPECT_LT(volume, 0.1);
}

// A person's size and shape: 1.7 to 1.8 m tall standing on the ground, arms spread to about
// its height, a torso wider than deep, every joint inside the body.
TEST(HumanoidBody, HasAPersonsSizeAndEnclosesTheSkeleton) {
  const Mesh& mesh = body();
  glm::vec3 low(1e9f), high(-1e9f);
  for (const glm::vec3& p : mesh.positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  EXPECT_NEAR(low.y, 0.0f, 0.02f);  // the soles on the ground
  EXPECT_GT(high.y, 1.70f);
  EXPECT_LT(high.y, 1.80f);
  EXPECT_NEAR(high.x - low.x, 1.75f, 0.1f);  // the T-pose's span
  // Symmetric, to within what the grid samples of each fingertip (they lie at different offsets
  // from its nodes).
  EXPECT_NEAR(high.x, -low.x, 0.15f * humanoid_body_settings().cell);
  // At the chest (y = 1.25 m, within 2 cm of the axis' plane), the torso's half width and
  // depth.
  float half_width = 0.0f, front = -1.0f, back = 1.0f;
  for (const glm::vec3& p : mesh.positions) {
    if (std::fabs(p.y - 1.25f) > 0.01f) continue;
    if (std::fabs(p.z) < 0.02f) half_width = std::max(half_width, std::fabs(p.x));
    if (std::fabs(p.x) < 0.02f) front = std::max(front, p.z), back = std::min(back, p.z);
  }
  EXPECT_NEAR(half_width, 0.15f, 0.02f);
  EXPECT_NEAR(front - back, 0.2f, 0.03f);
  EXPECT_GT(2.0f * half_width, 1.2f * (front - back));

  const std::vector<glm::vec3> joints = rest_joints();
  for (uint32_t b = 0; b < joints.size(); ++b)
    EXPECT_EQ(crossings(mesh, joints[b]) % 2, 1) << skeleton().bone_name(b) << " is outside";
}

// The weights follow the skeleton: a vertex of the skull is the head's, one of the palm the
// hand's; a vertex never mixes bones that are not neighbours (the thighs stay apart).
TEST(HumanoidBody, WeightsFollowTheSkeleton) {
  const Mesh& mesh = body();
  const auto parents = skeleton().parents();
  auto dominant = [&](size_t v) {
    int best = 0;
    for (int k = 1; k < 4; ++k)
      if (mesh.weights[v][k] > mesh.weights[v][best]) best = k;
    return mesh.joints[v][best];
  };
  size_t skull = 0, palm = 0;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    if (p.y > 1.65f) {
      EXPECT_EQ(dominant(v), bone("Head")) << v;
      ++skull;
    }
    if (p.x > 0.78f) {
      EXPECT_EQ(dominant(v), bone("LeftHand")) << v;
      ++palm;
    }
    if (p.x < -0.78f) {
      EXPECT_EQ(dominant(v), bone("RightHand")) << v;
    }
    // Bones on one vertex are the dominant one, its parent and its children.
    const uint32_t main = dominant(v);
    for (int k = 0; k < 4; ++k) {
      if (mesh.weights[v][k] <= 0.0f) continue;
      const uint32_t other = mesh.joints[v][k];
      EXPECT_TRUE(other == main || parents[main] == static_cast<int32_t>(other) ||
                  parents[other] == static_cast<int32_t>(main))
          << v << ": " << skeleton().bone_name(main) << " with " << skeleton().bone_name(other);
    }
  }
  EXPECT_GT(skull, 100u);
  EXPECT_GT(palm, 50u);
}

// Skinned with the left forearm bent 90 degrees at the elbow, the hand's vertices move with the
// hand and the upper arm's stay: the skinning matrices (one per joint) carry the mesh.
TEST(HumanoidBody, ABentElbowCarriesTheHand) {
  const Mesh& mesh = body();
  auto character = make_humanoid_character();
  const std::vector<glm::mat4> rest = character->rest_world_matrices();
  std::vector<glm::mat4> posed = rest;
  const uint32_t forearm = bone("LeftForeArm");
  const auto parents = skeleton().parents();
  // Turn the forearm about Y (the elbow folds it forward, +Z), and everything below with it.
  const glm::mat4 elbow = glm::translate(glm::mat4(1.0f), glm::vec3(rest[forearm][3])) *
                          glm::rotate(glm::mat4(1.0f), -1.5707963f, glm::vec3(0, 1, 0)) *
                          glm::translate(glm::mat4(1.0f), -glm::vec3(rest[forearm][3]));
  for (uint32_t b = 0; b < posed.size(); ++b) {
    bool below = b == forearm;
    for (int32_t up = parents[b]; up >= 0 && !below; up = parents[static_cast<size_t>(up)])
      below = static_cast<uint32_t>(up) == forearm;
    if (below) posed[b] = elbow * rest[b];
  }
  std::vector<glm::mat4> skinning(posed.size());
  for (size_t b = 0; b < posed.size(); ++b)
    skinning[b] = posed[b] * glm::inverse(rest[b]);
  float worst_hand = 0.0f, worst_arm = 0.0f;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    glm::mat4 skin(0.0f);
    for (int k = 0; k < 4; ++k)
      skin += mesh.weights[v][k] * skinning[mesh.joints[v][k]];
    const glm::vec3 moved(skin * glm::vec4(mesh.positions[v], 1.0f));
    const glm::vec3 p = mesh.positions[v];
    if (p.x > 0.75f) {
      const glm::vec3 carried(elbow * glm::vec4(p, 1.0f));
      worst_hand = std::max(worst_hand, glm::length(moved - carried));
    }
    if (p.x > 0.22f && p.x < 0.32f) worst_arm = std::max(worst_arm, glm::length(moved - p));
  }
  EXPECT_LT(worst_hand, 1e-4f);
  EXPECT_LT(worst_arm, 1e-4f);
}

TEST(HumanoidBody, IsTheSameOnEveryRun) {
  auto again = humanoid_body_settings().create(skeleton());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again.value().positions, body().positions);
  EXPECT_EQ(again.value().normals, body().normals);
  EXPECT_EQ(again.value().indices, body().indices);
  EXPECT_EQ(again.value().joints, body().joints);
  EXPECT_EQ(again.value().weights, body().weights);
}

// Two parts further apart than the blend stay two pieces; closer, they melt into one.
TEST(BodyMesh, PartsMeltWithinTheBlend) {
  // part_blend: the second part's own blend (negative: the settings' 3 cm).
  auto piece_count = [](float gap, float part_blend = -1.0f) {
    BodyMeshSettings settings;
    settings.cell = 0.01f;
    settings.blend = 0.03f;
    BodyPartSettings a;
    a.bone = "Hips";
    a.from = {0, 0.9f, 0};
    a.to = {0, 1.1f, 0};
    a.radius_from = a.radius_to = 0.05f;
    BodyPartSettings b = a;
    b.bone = "Spine";
    b.from.x = b.to.x = 0.1f + gap;
    b.blend = part_blend;
    settings.parts = {a, b};
    auto made = settings.create(*builtin_humanoid());
    EXPECT_TRUE(made.ok());
    return connected_pieces(made.value());
  };
  EXPECT_EQ(piece_count(0.005f), 1u);  // 5 mm apart: one surface
  EXPECT_EQ(piece_count(0.06f), 2u);   // 6 cm apart: two
  // A part's own blend replaces the settings': 2 cm apart melt with 5 cm, not with 5 mm.
  EXPECT_EQ(piece_count(0.02f, 0.05f), 1u);
  EXPECT_EQ(piece_count(0.02f, 0.005f), 2u);
}

TEST(BodyMesh, BadSettingsNameTheField) {
  auto error_of = [](const BodyMeshSettings& settings) {
    auto made = settings.create(*builtin_humanoid());
    return made.ok() ? std::string("(made)") : made.error().message;
  };
  BodyMeshSettings settings = humanoid_body_settings();
  BodyMeshSettings bad = settings;
  bad.parts[3].bone = "Tail";
  EXPECT_EQ(error_of(bad), "parts[3].bone: expected a bone of the skeleton, found \"Tail\"");
  bad = settings;
  bad.parts[4].radius_to = 0.0f;
  EXPECT_EQ(error_of(bad), "parts[4].radius_to: expected a radius above 0 m");
  bad = settings;
  bad.parts[0].rounding = 1.0f;
  EXPECT_EQ(error_of(bad), "parts[0].rounding: expected from 0 to the smallest half size");
  bad = settings;
  bad.parts[5].from = glm::vec3(NAN);
  EXPECT_EQ(error_of(bad), "parts[5].from: expected a finite point");
  bad = settings;
  bad.cell = 0.0f;
  EXPECT_EQ(error_of(bad), "cell: expected a spacing from 0.001 to 0.5 m");
  bad.cell = 0.001f;  // 1 mm over a 1.8 m figure: billions of nodes
  EXPECT_NE(error_of(bad).find("cell: makes a grid of"), std::string::npos) << error_of(bad);
  bad = settings;
  bad.parts[2].blend = 2.0f;
  EXPECT_EQ(error_of(bad), "parts[2].blend: expected at most 1 m");
  bad = settings;
  bad.parts.clear();
  EXPECT_EQ(error_of(bad), "parts: expected at least one part");
}

}  // namespace
}  // namespace live
