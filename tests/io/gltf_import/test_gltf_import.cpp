// glTF import against the real files in tests/data/gltf, the hand-made ones in
// tests/data/gltf-made (written by tests/data/gltf-made/make_fixtures.py) and the malformed ones
// in tests/data/bad-gltf. Expected numbers come from the files themselves: they are printed by
// tests/io/gltf_import/expected_values.py, which reads the JSON and buffers and evaluates node
// matrices and samplers per the glTF 2.0 specification without LIVE's code.
#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "live/host/character.hpp"
#include "live/host/clip.hpp"
#include "live/host/skeleton.hpp"
#include "live/io/gltf_import.hpp"
#include "live_test.hpp"

namespace live {
namespace {

using io::load_gltf;
using io::read_gltf;

ImportedModel load(const std::string& relative) {
  auto result = load_gltf(test::data_dir() / relative);
  if (!result) ADD_FAILURE() << result.error().message;
  return result ? std::move(result).value() : ImportedModel{};
}

std::vector<uint8_t> bytes_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

int bone_index(const ImportedModel& model, const std::string& name) {
  for (size_t b = 0; b < model.skeleton.bones.size(); ++b)
    if (model.skeleton.bones[b].name == name) return static_cast<int>(b);
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

const Clip& clip_named(const ImportedModel& model, const std::string& name) {
  for (const Clip& clip : model.clips)
    if (clip.name == name) return clip;
  ADD_FAILURE() << "no clip " << name;
  return model.clips.at(0);
}

// World matrices (bone frame to model space) of every bone, at rest or posed by every rotation
// and translation track of `clip` at `time` (scale tracks do not move LIVE's unscaled bones).
std::vector<glm::dmat4> world_matrices(const ImportedModel& model, const Clip* clip = nullptr,
                                       float time = 0.0f) {
  const auto& bones = model.skeleton.bones;
  std::vector<glm::dvec3> translation(bones.size());
  std::vector<glm::dquat> rotation(bones.size());
  for (size_t b = 0; b < bones.size(); ++b) {
    translation[b] = b == 0 ? glm::dvec3(model.rest_root_translation) : glm::dvec3(bones[b].offset);
    rotation[b] = glm::dquat(bones[b].rest_rotation);
  }
  if (clip != nullptr)
    for (const Track& track : clip->tracks) {
      const int bone = bone_index(model, clip->bone_names[track.bone]);
      const glm::vec4 v = sample_track(track, time);
      if (track.target == TrackTarget::rotation) rotation[bone] = glm::dquat(v.w, v.x, v.y, v.z);
      if (track.target == TrackTarget::translation) translation[bone] = glm::dvec3(v);
    }
  std::vector<glm::dmat4> world(bones.size());
  for (size_t b = 0; b < bones.size(); ++b) {
    const glm::dmat4 local =
        glm::translate(glm::dmat4(1.0), translation[b]) * glm::mat4_cast(rotation[b]);
    world[b] = bones[b].parent.empty() ? local : world[bone_index(model, bones[b].parent)] * local;
  }
  return world;
}

glm::dvec3 position(const ImportedModel& model, const std::string& bone, const Clip* clip = nullptr,
                    float time = 0.0f) {
  return glm::dvec3(world_matrices(model, clip, time)[bone_index(model, bone)][3]);
}

#define EXPECT_VEC3_NEAR(actual, ex, ey, ez, tolerance) \
  do {                                                  \
    const glm::dvec3 a_ = (actual);                     \
    EXPECT_NEAR(a_.x, (ex), (tolerance));               \
    EXPECT_NEAR(a_.y, (ey), (tolerance));               \
    EXPECT_NEAR(a_.z, (ez), (tolerance));               \
  } while (0)

void expect_quat_near(const glm::vec4& q, float x, float y, float z, float w, float tolerance) {
  // q and -q are one rotation.
  const float sign = q.x * x + q.y * y + q.z * z + q.w * w < 0.0f ? -1.0f : 1.0f;
  EXPECT_NEAR(sign * q.x, x, tolerance);
  EXPECT_NEAR(sign * q.y, y, tolerance);
  EXPECT_NEAR(sign * q.z, z, tolerance);
  EXPECT_NEAR(sign * q.w, w, tolerance);
}

const Track& track_of(const Clip& clip, const std::string& bone, TrackTarget target) {
  for (const Track& track : clip.tracks)
    if (clip.bone_names[track.bone] == bone && track.target == target) return track;
  ADD_FAILURE() << "no " << track_target_name(target) << " track on " << bone;
  return clip.tracks.at(0);
}

// The skin matrix world * inverse bind of every joint at rest equals `expected` when the file's
// bind pose is its rest pose (seen from the node the IBMs were made under).
void expect_skin_matrices(const ImportedModel& model, const glm::dmat4& expected,
                          double tolerance) {
  const auto world = world_matrices(model);
  ASSERT_EQ(model.shape.inverse_bind_matrices.size(), world.size());
  for (size_t b = 0; b < world.size(); ++b) {
    const glm::dmat4 skin = world[b] * glm::dmat4(model.shape.inverse_bind_matrices[b]);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        EXPECT_NEAR(skin[c][r], expected[c][r], tolerance)
            << model.skeleton.bones[b].name << " [" << c << "][" << r << "]";
  }
}

// The Z_UP root of RiggedSimple, RiggedFigure and CesiumMan: "matrix": [1,0,0,0, 0,0,-1,0,
// 0,1,0,0, 0,0,0,1] (column-major), the frame their inverse bind matrices were made in.
const glm::dmat4 kZUp(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);

TEST(GltfImport, RiggedSimple) {
  const ImportedModel model = load("gltf/RiggedSimple.glb");
  ASSERT_EQ(model.skeleton.bones.size(), 2u);  // skins[0].joints [3, 4], skeleton 3
  EXPECT_EQ(model.skeleton.bones[0].name, "Bone");
  EXPECT_EQ(model.skeleton.bones[1].name, "Bone.001");
  EXPECT_EQ(model.skeleton.bones[1].parent, "Bone");
  ASSERT_EQ(model.clips.size(), 1u);
  const Clip& clip = model.clips[0];
  EXPECT_EQ(clip.name, "animation_0");  // unnamed in the file
  EXPECT_EQ(clip.source, (test::data_dir() / "gltf/RiggedSimple.glb").string());
  EXPECT_EQ(clip.tracks.size(), 3u);                   // T, R, S on Bone.001
  EXPECT_EQ(clip.key_count(), 150u);                   // 3 samplers x 50 keys
  EXPECT_NEAR(clip.start_time(), 0.0416666195, 1e-6);  // accessors[5].min: keys do not start at 0
  EXPECT_NEAR(clip.duration(), 2.08333302, 1e-6);      // accessors[5].max
  EXPECT_FLOAT_EQ(clip.frame_rate, 24.0f);
  // Rotation of Bone.001 at 1.02 s: slerp of keys 23 (1.0 s) and 24 of the file.
  expect_quat_near(sample_track(track_of(clip, "Bone.001", TrackTarget::rotation), 1.02f),
                   0.289208879f, 0.000277533005f, -8.38484411e-05f, -0.957265971f, 1e-5f);
  // World positions from the file's node chain Z_UP * Armature * Bone (* Bone.001).
  EXPECT_VEC3_NEAR(position(model, "Bone"), -1.35972996e-07, -4.1803298, -5.94356989e-15, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "Bone.001"), 0.0279773343, 0.00674724579, 1.23507872e-09, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "Bone.001", &clip, 1.02f), 0.0279773939, 0.00674724579,
                   1.2226321e-09, 1e-5);
  expect_skin_matrices(model, kZUp, 1e-4);
  ASSERT_EQ(model.shape.meshes.size(), 1u);
  EXPECT_TRUE(model.shape.meshes[0].skinned());
  EXPECT_EQ(model.shape.meshes[0].name, "Cylinder");
  // materials[0].pbrMetallicRoughness.baseColorFactor
  EXPECT_FLOAT_EQ(model.shape.meshes[0].base_color.g, 0.6399999856948853f);
  EXPECT_TRUE(model.skeleton.create().ok());
}

TEST(GltfImport, RiggedFigureFoldsTheZUpRoot) {
  const ImportedModel model = load("gltf/RiggedFigure.glb");
  ASSERT_EQ(model.skeleton.bones.size(), 19u);
  EXPECT_EQ(model.skeleton.bones[0].name, "torso_joint_1");  // skins[0].skeleton = node 2
  EXPECT_EQ(model.skeleton.bones[1].name, "torso_joint_2");  // node 2's children [11, 7, 3]
  EXPECT_EQ(model.skeleton.bones[11].name, "leg_joint_L_1");
  ASSERT_EQ(model.clips.size(), 1u);
  const Clip& clip = model.clips[0];
  EXPECT_EQ(clip.tracks.size(), 57u);
  EXPECT_EQ(clip.key_count(), 114u);  // 57 samplers x 2 keys (0 s, 1.25 s)
  EXPECT_FLOAT_EQ(clip.duration(), 1.25f);
  EXPECT_FLOAT_EQ(clip.frame_rate, 0.8f);  // two keys 1.25 s apart
  // The root joint's world position is Z_UP * Armature(identity) * TRS(torso_joint_1) of the file:
  // translation (2.79e-09, -1.4157e-07, 0.686) turned Z-up to Y-up.
  EXPECT_VEC3_NEAR(glm::dvec3(model.rest_root_translation), 2.79396994e-09, 0.686000228,
                   1.41566005e-07, 1e-6);
  EXPECT_VEC3_NEAR(position(model, "torso_joint_3"), -2.53299362e-10, 1.07499738, -0.00999985967,
                   1e-5);
  EXPECT_VEC3_NEAR(position(model, "arm_joint_R_3"), -0.44699989, 0.881589378, 0.0650005332, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "leg_joint_R_5"), -0.0795760737, 0.021999877, 0.032499931, 1e-5);
  // Posed at 0.6 s (between the keys) by the file's own samplers.
  EXPECT_VEC3_NEAR(position(model, "torso_joint_1", &clip, 0.6f), 4.58966004e-10, 0.686000049,
                   1.15066001e-07, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "arm_joint_R_3", &clip, 0.6f), -0.351903421, 0.759886164,
                   0.0467123543, 1e-4);
  EXPECT_VEC3_NEAR(position(model, "leg_joint_R_5", &clip, 0.6f), -0.0795730875, 0.0220001406,
                   0.0325013712, 1e-4);
  expect_skin_matrices(model, kZUp, 1e-4);
}

TEST(GltfImport, CesiumMan) {
  const ImportedModel model = load("gltf/CesiumMan.glb");
  ASSERT_EQ(model.skeleton.bones.size(), 19u);
  EXPECT_EQ(model.skeleton.bones[0].name, "node_2");  // the nodes have no names
  ASSERT_EQ(model.clips.size(), 1u);
  const Clip& clip = model.clips[0];
  EXPECT_EQ(clip.name, "animation_0");
  EXPECT_EQ(clip.tracks.size(), 57u);
  EXPECT_EQ(clip.key_count(), 2793u);  // 57 samplers x 49 keys
  EXPECT_FLOAT_EQ(clip.duration(), 2.0f);
  EXPECT_FLOAT_EQ(clip.frame_rate, 24.0f);
  // node_19's rotation at 0.77 s: slerp of keys 18 (0.75 s) and 19.
  expect_quat_near(sample_track(track_of(clip, "node_19", TrackTarget::rotation), 0.77f),
                   -0.651669008f, -0.00814477273f, 0.0110268945f, -0.758379571f, 1e-5f);
  EXPECT_VEC3_NEAR(position(model, "node_2"), -3.35275985e-08, 0.678999782, -0.00499989279, 1e-6);
  EXPECT_VEC3_NEAR(position(model, "node_15"), 0.0665001901, 0.875000458, 0.444500541, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "node_6"), 0.0269200279, 0.0212348738, 0.0745693523, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "node_2", &clip, 0.77f), 1.54040362e-08, 0.648674336,
                   0.0250001103, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "node_12", &clip, 0.77f), 0.0297424634, 1.04338256, 0.0325862089,
                   1e-4);
  EXPECT_VEC3_NEAR(position(model, "node_15", &clip, 0.77f), 0.331400309, 0.73496881, 0.181189907,
                   1e-4);
  EXPECT_VEC3_NEAR(position(model, "node_6", &clip, 0.77f), -0.459094327, 0.223872646, 0.0957039516,
                   1e-4);
  expect_skin_matrices(model, kZUp, 1e-4);
  ASSERT_EQ(model.shape.meshes.size(), 1u);
  const Mesh& mesh = model.shape.meshes[0];
  EXPECT_EQ(mesh.name, "Cesium_Man");
  EXPECT_EQ(mesh.positions.size(), mesh.normals.size());
  EXPECT_EQ(mesh.positions.size(), mesh.weights.size());
  EXPECT_EQ(mesh.indices.size() % 3, 0u);
  for (const glm::vec4& w : mesh.weights)
    EXPECT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-5f);
  for (const glm::u16vec4& j : mesh.joints)
    for (int c = 0; c < 4; ++c)
      EXPECT_LT(j[c], 19);
  // The texture is not kept: one warning says so.
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_NE(model.warnings[0].find("textures are not kept"), std::string::npos);
}

TEST(GltfImport, CesiumManGltfAndGlbGiveTheSameModel) {
  const ImportedModel glb = load("gltf/CesiumMan.glb");
  const ImportedModel gltf = load("gltf/CesiumMan_glTF/CesiumMan.gltf");
  ASSERT_EQ(glb.skeleton.bones.size(), gltf.skeleton.bones.size());
  for (size_t b = 0; b < glb.skeleton.bones.size(); ++b) {
    EXPECT_EQ(glb.skeleton.bones[b].name, gltf.skeleton.bones[b].name);
    EXPECT_EQ(glb.skeleton.bones[b].parent, gltf.skeleton.bones[b].parent);
    EXPECT_EQ(glb.skeleton.bones[b].offset, gltf.skeleton.bones[b].offset);
    EXPECT_EQ(glb.skeleton.bones[b].rest_rotation, gltf.skeleton.bones[b].rest_rotation);
    EXPECT_EQ(glb.shape.inverse_bind_matrices[b], gltf.shape.inverse_bind_matrices[b]);
  }
  ASSERT_EQ(glb.clips.size(), gltf.clips.size());
  ASSERT_EQ(glb.clips[0].tracks.size(), gltf.clips[0].tracks.size());
  for (size_t t = 0; t < glb.clips[0].tracks.size(); ++t) {
    EXPECT_EQ(glb.clips[0].tracks[t].times, gltf.clips[0].tracks[t].times);
    EXPECT_EQ(glb.clips[0].tracks[t].values, gltf.clips[0].tracks[t].values);
  }
  ASSERT_EQ(glb.shape.meshes.size(), gltf.shape.meshes.size());
  EXPECT_EQ(glb.shape.meshes[0].positions, gltf.shape.meshes[0].positions);
  EXPECT_EQ(glb.shape.meshes[0].indices, gltf.shape.meshes[0].indices);
  EXPECT_EQ(glb.shape.meshes[0].joints, gltf.shape.meshes[0].joints);
}

// The feet (guess_foot_groups) of the two humanoid glTF files: RiggedFigure by its joint names,
// CesiumMan, whose joints have none, by its rest pose. Both are the same rig, which faces +X in
// CesiumMan (its toes at larger x than its heels) and +Z in RiggedFigure: the same joints come
// out either way (node_9 and node_10 are CesiumMan's leg_joint_L_3 and leg_joint_L_5).
TEST(GltfImport, FeetOfTheHumanoidFiles) {
  auto feet_of = [](const ImportedModel& model) {
    std::map<std::string, std::vector<std::string>> feet;
    for (const BoneGroupSettings& g : guess_foot_groups(model.skeleton.bones))
      feet[g.name] = g.members;
    return feet;
  };
  using Feet = std::map<std::string, std::vector<std::string>>;
  EXPECT_EQ(feet_of(load("gltf/RiggedFigure.glb")),
            (Feet{{"left_foot", {"leg_joint_L_3", "leg_joint_L_5"}},
                  {"right_foot", {"leg_joint_R_3", "leg_joint_R_5"}}}));
  const ImportedModel cesium = load("gltf/CesiumMan.glb");
  EXPECT_GT(position(cesium, "node_10").x, position(cesium, "node_9").x) << "toe before heel";
  EXPECT_LT(position(cesium, "node_10").z, position(cesium, "node_6").z) << "left is -Z";
  EXPECT_EQ(feet_of(cesium),
            (Feet{{"left_foot", {"node_9", "node_10"}}, {"right_foot", {"node_5", "node_6"}}}));
}

TEST(GltfImport, Fox) {
  const ImportedModel model = load("gltf/Fox.glb");
  ASSERT_EQ(model.skeleton.bones.size(), 24u);  // skins[0].joints: nodes 2 to 25
  EXPECT_EQ(model.skeleton.bones[0].name, "_rootJoint");
  EXPECT_EQ(model.skeleton.bones[2].name, "b_Hip_01");
  ASSERT_EQ(model.clips.size(), 3u);
  // Names, durations, keys (21 samplers each) and rates from the file's animations.
  EXPECT_EQ(model.clips[0].name, "Survey");
  EXPECT_NEAR(model.clips[0].duration(), 3.41666675, 1e-6);
  EXPECT_EQ(model.clips[0].key_count(), 1743u);
  EXPECT_FLOAT_EQ(model.clips[0].frame_rate, 24.0f);
  EXPECT_EQ(model.clips[1].name, "Walk");
  EXPECT_NEAR(model.clips[1].duration(), 0.708333313, 1e-6);
  EXPECT_EQ(model.clips[1].key_count(), 378u);
  EXPECT_FLOAT_EQ(model.clips[1].frame_rate, 24.0f);
  EXPECT_EQ(model.clips[2].name, "Run");
  EXPECT_NEAR(model.clips[2].duration(), 1.1583333, 1e-6);
  EXPECT_EQ(model.clips[2].key_count(), 525u);
  EXPECT_FLOAT_EQ(model.clips[2].frame_rate, 0.0f);  // Run's 25 keys are not evenly spaced
  expect_quat_near(
      sample_track(track_of(clip_named(model, "Run"), "b_LeftHand_011", TrackTarget::rotation),
                   0.53f),
      0.0130689391f, -0.0188354252f, 0.267528084f, 0.963277298f, 1e-5f);
  EXPECT_VEC3_NEAR(position(model, "b_Hip_01"), 0.0, 42.9380722, -26.7485628, 1e-3);
  EXPECT_VEC3_NEAR(position(model, "b_Head_05"), 5.2036289e-05, 60.7254967, 36.1544572, 1e-3);
  EXPECT_VEC3_NEAR(position(model, "b_LeftFoot02_018"), 6.96533551, 0.992586837, -32.8905187, 1e-3);
  const Clip& survey = clip_named(model, "Survey");
  EXPECT_VEC3_NEAR(position(model, "b_Head_05", &survey, 1.1f), 1.26828769, 59.8714196, 37.9027911,
                   1e-3);
  const Clip& walk = clip_named(model, "Walk");
  EXPECT_VEC3_NEAR(position(model, "b_LeftFoot02_018", &walk, 0.3f), 6.99263691, 11.3098594,
                   -48.7833257, 1e-3);
  const Clip& run = clip_named(model, "Run");
  EXPECT_VEC3_NEAR(position(model, "b_Hip_01", &run, 0.53f), 2.12645646e-06, 40.3094546,
                   -29.2591327, 1e-3);
  EXPECT_VEC3_NEAR(position(model, "b_LeftFoot02_018", &run, 0.53f), 8.78107264, 32.4562552,
                   -67.062453, 1e-3);
  // Bind pose = rest pose in scene space: every skin matrix is the identity.
  expect_skin_matrices(model, glm::dmat4(1.0), 1e-4);
  ASSERT_EQ(model.shape.meshes.size(), 1u);
  EXPECT_TRUE(model.shape.meshes[0].normals.empty());  // Fox has no normals
}

TEST(GltfImport, SimpleSkinWithDataUris) {
  const std::filesystem::path file = test::data_dir() / "gltf/SimpleSkin.gltf";
  // Every buffer is a data URI: read from memory with no folder to read from.
  const auto result = read_gltf(bytes_of(file), "SimpleSkin.gltf", {});
  ASSERT_TRUE(result.ok()) << result.error().message;
  const ImportedModel& model = result.value();
  ASSERT_EQ(model.skeleton.bones.size(), 2u);
  EXPECT_EQ(model.skeleton.bones[0].name, "node_1");
  EXPECT_EQ(model.skeleton.bones[1].name, "node_2");
  EXPECT_VEC3_NEAR(glm::dvec3(model.rest_root_translation), 0.0, 1.0, 0.0, 1e-7);
  ASSERT_EQ(model.clips.size(), 1u);
  EXPECT_EQ(model.clips[0].key_count(), 12u);
  EXPECT_FLOAT_EQ(model.clips[0].duration(), 5.5f);
  EXPECT_FLOAT_EQ(model.clips[0].frame_rate, 2.0f);  // keys every 0.5 s
  expect_quat_near(sample_track(model.clips[0].tracks[0], 2.2f), 0.0f, 0.0f, 0.233589052f,
                   0.972335413f, 1e-5f);
  expect_skin_matrices(model, glm::dmat4(1.0), 1e-6);
  ASSERT_EQ(model.shape.meshes.size(), 1u);
  EXPECT_EQ(model.shape.meshes[0].positions.size(), 10u);
  EXPECT_EQ(model.shape.meshes[0].indices.size(), 24u);  // 8 triangles
}

TEST(GltfImport, BoxAnimatedRigidMeshes) {
  const ImportedModel model = load("gltf/BoxAnimated.glb");
  // scenes[0].nodes [3, 0] under an added root; node 0 -> 1 -> 2.
  ASSERT_EQ(model.skeleton.bones.size(), 5u);
  EXPECT_EQ(model.skeleton.bones[0].name, "root");
  EXPECT_EQ(model.skeleton.bones[1].name, "node_3");
  EXPECT_EQ(model.skeleton.bones[2].name, "node_0");
  EXPECT_EQ(model.skeleton.bones[4].name, "node_2");
  EXPECT_TRUE(model.shape.inverse_bind_matrices.empty());
  ASSERT_EQ(model.shape.meshes.size(), 2u);
  // nodes[2] holds mesh 0 (inner_box), nodes[3] mesh 1 (outer_box).
  EXPECT_EQ(model.shape.meshes[0].name, "inner_box");
  EXPECT_EQ(model.shape.meshes[0].rigid_bone, bone_index(model, "node_2"));
  EXPECT_EQ(model.shape.meshes[1].name, "outer_box");
  EXPECT_EQ(model.shape.meshes[1].rigid_bone, bone_index(model, "node_3"));
  EXPECT_FLOAT_EQ(model.shape.meshes[0].base_color.g, 0.4159420132637024f);
  ASSERT_EQ(model.clips.size(), 1u);
  const Clip& clip = model.clips[0];
  EXPECT_EQ(clip.key_count(), 6u);  // rotation 2 keys, translation 4 keys
  EXPECT_NEAR(clip.duration(), 3.70832992, 1e-6);
  EXPECT_EQ(clip.frame_rate, 0.0f);
  EXPECT_VEC3_NEAR(position(model, "node_0", &clip, 2.0f), 0.0, 2.51999998, 0.0, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "node_2", &clip, 2.0f), 0.0, 2.51999998, 0.0, 1e-5);
  EXPECT_TRUE(model.skeleton.create().ok());
}

// tests/data/gltf-made/interpolation.gltf: hip (translation 0 1 0) -> arm (0 0.5 0).
TEST(GltfImport, CubicSplineAndStep) {
  const ImportedModel model = load("gltf-made/interpolation.gltf");
  ASSERT_EQ(model.clips.size(), 2u);
  const Clip& cubic = clip_named(model, "cubic");
  const Track& rotation = track_of(cubic, "arm", TrackTarget::rotation);
  EXPECT_EQ(rotation.interpolation, Interpolation::cubic_spline);
  EXPECT_EQ(rotation.values.size(), 3u * 3u * 4u);  // in-tangent, value, out-tangent per key
  // Hermite per glTF appendix C with the file's tangents, normalised.
  expect_quat_near(sample_track(rotation, 0.3f), 0.0f, 0.0f, 0.497132256f, 0.867674778f, 1e-5f);
  expect_quat_near(sample_track(rotation, 1.1f), 0.0f, 0.0f, 0.957367939f, 0.288871303f, 1e-5f);
  const glm::vec4 t = sample_track(track_of(cubic, "hip", TrackTarget::translation), 0.8f);
  EXPECT_VEC3_NEAR(glm::dvec3(t), 1.216, 1.51, 0.243, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "arm", &cubic, 1.1f), 1.648, 2.34, 0.864, 1e-5);
  EXPECT_EQ(cubic.frame_rate, 0.0f);  // keys 0, 0.5, 1.5
  const Clip& step = clip_named(model, "step");
  EXPECT_EQ(track_of(step, "arm", TrackTarget::rotation).interpolation, Interpolation::step);
  // STEP holds key 1 (60 degrees about X) from 0.5 s to 1.0 s.
  expect_quat_near(sample_track(track_of(step, "arm", TrackTarget::rotation), 0.6f), 0.5f, 0.0f,
                   0.0f, 0.866025388f, 1e-6f);
  EXPECT_VEC3_NEAR(glm::dvec3(sample_track(track_of(step, "hip", TrackTarget::translation), 0.9f)),
                   0.0, 2.0, 0.0, 1e-7);
  EXPECT_FLOAT_EQ(step.start_time(), 0.25f);
}

// tests/data/gltf-made/folded.gltf: world (T 1 2 3, 90 degrees about X, scale 2) -> hip (0 1 0)
// -> knee (0 0.5 0); the skin lists [knee, hip] with inverse binds [I, translate(0 -1 0)].
TEST(GltfImport, AncestorTransformAndScaleAreFolded) {
  const ImportedModel model = load("gltf-made/folded.gltf");
  ASSERT_EQ(model.skeleton.bones.size(), 2u);
  EXPECT_EQ(model.skeleton.bones[0].name, "hip");
  // world * (0 1 0): turned to (0 0 1), scaled by 2, moved by (1 2 3).
  EXPECT_VEC3_NEAR(glm::dvec3(model.rest_root_translation), 1.0, 2.0, 5.0, 1e-6);
  // The knee's offset carries the accumulated scale 2 of its ancestors.
  EXPECT_VEC3_NEAR(glm::dvec3(model.skeleton.bones[1].offset), 0.0, 1.0, 0.0, 1e-6);
  EXPECT_VEC3_NEAR(position(model, "knee"), 1.0, 2.0, 6.0, 1e-6);
  // Posed at 0.25 s: hip translation (0 1.5 0) and knee (0 0.75 0) through the same transform.
  const Clip& clip = model.clips.at(0);
  EXPECT_VEC3_NEAR(position(model, "hip", &clip, 0.25f), 1.0, 2.0, 6.0, 1e-5);
  EXPECT_VEC3_NEAR(position(model, "knee", &clip, 0.25f), 1.0, 2.0, 7.5, 1e-5);
  // The skinned vertex goes where the file puts it: W_file(joint) * IBM = F_live * IBM'.
  const auto world = world_matrices(model);
  const glm::dmat4 file_world_hip =
      glm::translate(glm::dmat4(1.0), glm::dvec3(1, 2, 3)) *
      glm::mat4_cast(glm::angleAxis(glm::radians(90.0), glm::dvec3(1, 0, 0))) *
      glm::scale(glm::dmat4(1.0), glm::dvec3(2.0)) * glm::translate(glm::dmat4(1.0), {0, 1, 0});
  const glm::dmat4 file_ibm_hip = glm::translate(glm::dmat4(1.0), {0, -1, 0});
  const glm::dvec4 vertex(0.3, 0.2, 0.1, 1.0);
  const glm::dvec4 expected = file_world_hip * file_ibm_hip * vertex;
  const glm::dvec4 actual = world[0] * glm::dmat4(model.shape.inverse_bind_matrices[0]) * vertex;
  EXPECT_VEC3_NEAR(glm::dvec3(actual), expected.x, expected.y, expected.z, 1e-5);
  // The mesh: JOINTS_0 names skin joints (0 = knee, 1 = hip), remapped to bones (0 = hip).
  ASSERT_EQ(model.shape.meshes.size(), 1u);
  const Mesh& mesh = model.shape.meshes[0];
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));  // generated: no indices
  EXPECT_EQ(mesh.joints[0][0], 0);                            // skin joint 1 = hip = bone 0
  EXPECT_EQ(mesh.joints[1][1], 0);
  EXPECT_EQ(mesh.joints[1][0], 1);  // skin joint 0 = knee = bone 1
  // Normalized UNSIGNED_BYTE weights 51/255, 204/255; 100/255 twice, made to sum to 1.
  EXPECT_NEAR(mesh.weights[1].x, 0.2f, 1e-6f);
  EXPECT_NEAR(mesh.weights[1].y, 0.8f, 1e-6f);
  EXPECT_NEAR(mesh.weights[2].x, 0.5f, 1e-6f);
  EXPECT_EQ(mesh.base_color, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
}

TEST(GltfImport, TwoRootJointsGetAnAddedRootAndUniqueNames) {
  const ImportedModel model = load("gltf-made/two_root_joints.gltf");
  ASSERT_EQ(model.skeleton.bones.size(), 4u);
  EXPECT_EQ(model.skeleton.bones[0].name, "root");
  EXPECT_EQ(model.skeleton.bones[1].name, "left");
  EXPECT_EQ(model.skeleton.bones[2].name, "right");
  EXPECT_EQ(model.skeleton.bones[3].name, "left_2");  // a second node named "left"
  EXPECT_EQ(model.skeleton.bones[3].parent, "right");
  EXPECT_VEC3_NEAR(position(model, "left_2"), 1.0, 2.0, 0.0, 1e-7);
  // No inverseBindMatrices: identity for the joints (as the specification says), and the inverse
  // of its rest frame, the identity, for the added root.
  ASSERT_EQ(model.shape.inverse_bind_matrices.size(), 4u);
  for (const glm::mat4& inverse_bind : model.shape.inverse_bind_matrices)
    EXPECT_EQ(inverse_bind, glm::mat4(1.0f));
  EXPECT_TRUE(model.skeleton.create().ok());
}

TEST(GltfImport, NearUnitRotationsAreNormalisedWithAWarning) {
  const ImportedModel model = load("gltf-made/rotation_not_unit.gltf");
  ASSERT_EQ(model.warnings.size(), 1u);
  EXPECT_NE(model.warnings[0].find("animations[0].samplers[0].output"), std::string::npos);
  expect_quat_near(sample_track(model.clips.at(0).tracks.at(0), 0.0f), 0, 0, 0, 1, 1e-7f);
  expect_quat_near(sample_track(model.clips.at(0).tracks.at(0), 1.0f), 0, 0, 1, 0, 1e-7f);
}

// Each bad file gives one error naming the file, the place and what is wrong. For the Khronos
// fixtures the place is the validator's JSON pointer (NAME.report.json) in dotted form.
struct BadCase {
  const char* file;
  const char* place;
  const char* what;
};

class BadGltf : public testing::TestWithParam<BadCase> {};

TEST_P(BadGltf, IsRefusedWithItsPlace) {
  const BadCase& c = GetParam();
  const std::filesystem::path file = test::data_dir() / c.file;
  const auto result = load_gltf(file);
  ASSERT_FALSE(result.ok()) << c.file << " loaded";
  const std::string& message = result.error().message;
  EXPECT_EQ(message.rfind(file.string() + ": " + c.place + ": ", 0), 0u) << message;
  EXPECT_NE(message.find(c.what), std::string::npos) << message;
  EXPECT_EQ(result.error().where, c.place);
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Khronos, BadGltf,
    testing::Values(
        // GLB_INVALID_MAGIC at offset 0
        BadCase{"bad-gltf/invalid_magic.glb", "offset 0", "magic is 0x00000000"},
        // GLB_LENGTH_MISMATCH: declared 49, file 48
        BadCase{"bad-gltf/length_mismatch.glb", "offset 8", "declares 49 bytes, the file has 48"},
        // INVALID_JSON "Unexpected character (at offset 1)": line 1, column 2
        BadCase{"bad-gltf/invalid_syntax.gltf", "1:2", "invalid JSON"},
        // UNRESOLVED_REFERENCE /skins/0/joints/0
        BadCase{"bad-gltf/unresolved_joint.gltf", "skins[0].joints[0]",
                "nodes[0], which does not exist"},
        // UNRESOLVED_REFERENCE /animations/0/channels/0/target/node
        BadCase{"bad-gltf/unresolved_channel_target.gltf", "animations[0].channels[0].target.node",
                "nodes[0], which does not exist"},
        // ANIMATION_SAMPLER_OUTPUT_ACCESSOR_INVALID_COUNT /animations/0/channels/0/sampler
        BadCase{"bad-gltf/sampler_output_count_invalid.gltf", "animations[0].channels[0].sampler",
                "must have 1 values (one per key), found 2"},
        // INVALID_IBM_ACCESSOR_COUNT /skins/0/inverseBindMatrices: 2 matrices for 1 joint
        BadCase{"bad-gltf/ibm_invalid_count.gltf", "skins[0].inverseBindMatrices",
                "accessors[0] has 2 matrices, expected 1 (one per joint)"},
        // tinygltf BoundsChecking: a bufferView byteLength of 1e300
        BadCase{"bad-gltf/integer-out-of-bounds.gltf", "bufferViews[0].byteLength",
                "expected an integer >= 0, found 1e+300"}));

INSTANTIATE_TEST_SUITE_P(
    Made, BadGltf,
    testing::Values(
        BadCase{"gltf-made/node_loop.gltf", "nodes[2].children[0]", "the nodes form a loop"},
        BadCase{"gltf-made/two_parents.gltf", "nodes[1].children[0]",
                "node 2 already has a parent, node 0"},
        BadCase{"gltf-made/joint_not_under_skeleton.gltf", "skins[0].joints[2]",
                "is not under the skeleton root, node 0"},
        BadCase{"gltf-made/times_not_increasing.gltf", "animations[0].samplers[0].input",
                "key 2 (accessors[0]) has time 1, not after the previous key's 1"},
        BadCase{"gltf-made/times_negative.gltf", "animations[0].samplers[0].input",
                "has time -0.5, expected a time >= 0"},
        BadCase{"gltf-made/times_nan.gltf", "animations[0].samplers[0].input",
                "expected a finite number"},
        BadCase{"gltf-made/cubic_output_count.gltf", "animations[0].channels[0].sampler",
                "must have 6 values (in-tangent, value, out-tangent per key), found 2"},
        BadCase{"gltf-made/input_not_scalar.gltf", "animations[0].samplers[0].input",
                "(VEC3 FLOAT) is not SCALAR"},
        BadCase{"gltf-made/rotation_vec3.gltf", "animations[0].samplers[0].output",
                "(VEC3 FLOAT) is not VEC4"},
        BadCase{"gltf-made/rotation_zero.gltf", "animations[0].samplers[0].output",
                "cannot be normalised"},
        BadCase{"gltf-made/unknown_channel_path.gltf", "animations[0].channels[0].target.path",
                "is \"unknown\""},
        BadCase{"gltf-made/accessor_beyond_view.gltf", "accessors[1]",
                "3 elements from byte 0 need 36 bytes, but bufferViews[1] has 24"},
        BadCase{"gltf-made/view_beyond_buffer.gltf", "bufferViews[1]",
                "lie beyond buffers[0], which has 32 bytes"},
        BadCase{"gltf-made/uri_outside.gltf", "buffers[0].uri", "leads outside the folder"}));

TEST(GltfImport, MemoryInputReadsNoFileWithoutABaseDir) {
  // CesiumMan.gltf names CesiumMan0.bin: with no base directory nothing may be read.
  const auto bytes = bytes_of(test::data_dir() / "gltf/CesiumMan_glTF/CesiumMan.gltf");
  const auto result = read_gltf(bytes, "CesiumMan.gltf", {});
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().message.rfind("CesiumMan.gltf: ", 0), 0u) << result.error().message;
}

TEST(GltfImport, DeepJsonIsRefused) {
  std::string text = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
  text += std::string(100000, '[') + std::string(100000, ']') + "}";
  const auto result =
      read_gltf({reinterpret_cast<const uint8_t*>(text.data()), text.size()}, "deep.gltf", {});
  ASSERT_FALSE(result.ok());
  EXPECT_NE(result.error().message.find("nested deeper than 64 levels"), std::string::npos)
      << result.error().message;
}

TEST(GltfImport, EveryTruncationOfAGlbIsRefusedCleanly) {
  const auto bytes = bytes_of(test::data_dir() / "gltf/RiggedSimple.glb");
  for (size_t size = 0; size < bytes.size(); size += 97) {
    const auto result = read_gltf({bytes.data(), size}, "cut.glb", {});
    EXPECT_FALSE(result.ok()) << size;
  }
}

}  // namespace
}  // namespace live
