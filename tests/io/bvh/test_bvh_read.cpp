// Reading the six BVH files of tests/data/bvh. Every expected number below was read from the file
// itself (with a short script over its text): counts, names, offsets, and for chosen frames the
// values on the frame's line. Rotations are rebuilt here from those values with GLM's axis-angle
// products in the file's channel order, and world positions by a chain product over the joints
// from the root, both in double precision, independent of the reader's own Euler code.
#include <gtest/gtest.h>

#include <span>
#include <string>

#include "live/host/files.hpp"
#include "live/host/forward_kinematics.hpp"
#include "live/io/bvh.hpp"
#include "live_test.hpp"

namespace live::io {
namespace {

namespace fs = std::filesystem;

fs::path bvh_path(const std::string& name) {
  return test::data_dir() / "bvh" / name;
}

// One joint on the path from the root to a chosen joint, as one frame line of the file gives it.
struct HandJoint {
  const char* name;
  glm::dvec3 translation;  // file units: the OFFSET, or what the position channels make of it
  const char* axes;        // the rotation channels as listed, "ZYX" for Zrotation Yrotation ...
  double degrees[3];       // their values on the line, in that order
};

glm::dquat hand_rotation(const HandJoint& joint) {
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (int i = 0; joint.axes[i] != 0; ++i) {
    glm::dvec3 axis(0.0);
    axis[joint.axes[i] - 'X'] = 1.0;
    q = q * glm::angleAxis(glm::radians(joint.degrees[i]), axis);
  }
  return q;
}

struct HandPose {
  glm::dvec3 position;  // file units
  glm::dquat rotation;
};

// World position and rotation of the chain's last joint: p = p_parent + R_parent * t.
HandPose hand_forward_kinematics(std::span<const HandJoint> chain) {
  HandPose pose{chain[0].translation, hand_rotation(chain[0])};
  for (size_t i = 1; i < chain.size(); ++i) {
    pose.position += pose.rotation * chain[i].translation;
    pose.rotation = pose.rotation * hand_rotation(chain[i]);
  }
  return pose;
}

live_quat to_live(const glm::dquat& q) {
  return live_quat{float(q.x), float(q.y), float(q.z), float(q.w)};
}

uint32_t bone_index(const ImportedModel& model, const std::string& name) {
  for (size_t b = 0; b < model.skeleton.bones.size(); ++b)
    if (model.skeleton.bones[b].name == name) return static_cast<uint32_t>(b);
  ADD_FAILURE() << "no bone " << name;
  return 0;
}

const Track* find_track(const Clip& clip, uint32_t bone, TrackTarget target) {
  for (const Track& track : clip.tracks)
    if (track.bone == bone && track.target == target) return &track;
  return nullptr;
}

glm::dquat key_rotation(const Track& track, uint32_t key) {
  const float* v = track.values.data() + size_t{key} * 4;
  return glm::dquat(v[3], v[0], v[1], v[2]);
}

// Checks, for every joint of the chain at frame `frame`: its rotation track's key and its sampled
// value against the hand rotation; then the chain's end in the world against the hand chain, by a
// chain product over the clip's own keys (translation keys where a joint has them), and, when
// `with_job`, by LIVE's SampleClipJob + LocalToWorldJob (which move the root only).
void check_chain(const ImportedModel& model, std::span<const HandJoint> chain, uint32_t frame,
                 double scale, const glm::dvec3& expected_world, bool with_job) {
  ASSERT_EQ(model.clips.size(), 1u);
  const Clip& clip = model.clips[0];
  glm::dvec3 position(0.0);
  glm::dquat rotation(1.0, 0.0, 0.0, 0.0);
  for (size_t i = 0; i < chain.size(); ++i) {
    SCOPED_TRACE(chain[i].name);
    const uint32_t bone = bone_index(model, chain[i].name);
    if (i > 0) {
      ASSERT_EQ(model.skeleton.bones[bone].parent, chain[i - 1].name);
    }
    const Track* rotation_track = find_track(clip, bone, TrackTarget::rotation);
    ASSERT_NE(rotation_track, nullptr);
    const glm::dquat hand = hand_rotation(chain[i]);
    EXPECT_LT(test::angle_between(to_live(key_rotation(*rotation_track, frame)), to_live(hand)),
              1e-6);
    const glm::vec4 sampled = sample_track(*rotation_track, rotation_track->times[frame]);
    EXPECT_LT(
        test::angle_between(live_quat{sampled.x, sampled.y, sampled.z, sampled.w}, to_live(hand)),
        1e-6);

    glm::dvec3 translation = glm::dvec3(model.skeleton.bones[bone].offset);
    if (i == 0) translation = glm::dvec3(model.rest_root_translation);
    if (const Track* t = find_track(clip, bone, TrackTarget::translation)) {
      const float* v = t->values.data() + size_t{frame} * 3;
      translation = glm::dvec3(v[0], v[1], v[2]);
    }
    EXPECT_NEAR(glm::distance(translation, chain[i].translation * scale), 0.0, 1e-6);
    position = i == 0 ? translation : position + rotation * translation;
    rotation = rotation * key_rotation(*rotation_track, frame);
  }
  const HandPose hand = hand_forward_kinematics(chain);
  // The hand chain against the script's own forward kinematics of the same numbers.
  EXPECT_NEAR(glm::distance(hand.position, expected_world), 0.0, 1e-9);
  EXPECT_NEAR(glm::distance(position, hand.position * scale), 0.0, 2e-5);
  EXPECT_LT(test::angle_between(to_live(rotation), to_live(hand.rotation)), 5e-6);

  if (!with_job) return;
  auto skeleton = model.skeleton.create();
  ASSERT_TRUE(skeleton) << skeleton.error().message;
  const Skeleton& s = *skeleton.value();
  const ClipBinding binding = bind_clip(clip, s);
  EXPECT_TRUE(binding.unmatched.empty());
  std::vector<uint32_t> cursors(clip.tracks.size(), 0);
  std::vector<live_quat> local(s.bone_count());
  live_vec3 root{};
  SampleClipJob sample;
  sample.clip = &clip;
  sample.binding = &binding;
  sample.skeleton = &s;
  sample.time = clip.tracks[0].times[frame];
  sample.rest_root_translation = model.rest_root_translation;
  sample.cursors = cursors;
  sample.rotations = local;
  sample.root_translation = &root;
  ASSERT_TRUE(sample.run());
  std::vector<glm::quat> world_rotations(s.bone_count());
  std::vector<glm::vec3> world_positions(s.bone_count());
  std::vector<live_mat4> world_matrices(s.bone_count());
  LocalToWorldJob fk;
  fk.skeleton = &s;
  fk.local_rotations = local;
  fk.root_translation = to_glm(root);
  fk.world_rotations = world_rotations;
  fk.world_positions = world_positions;
  fk.world_matrices = world_matrices;
  ASSERT_TRUE(fk.run());
  const uint32_t end = bone_index(model, chain.back().name);
  EXPECT_NEAR(glm::distance(glm::dvec3(world_positions[end]), hand.position * scale), 0.0, 3e-5);
  EXPECT_LT(test::angle_between(to_live(world_rotations[end]), to_live(hand.rotation)), 5e-6);
}

Result<ImportedModel> load(const std::string& name, const BvhReadOptions& options = {}) {
  return load_bvh(bvh_path(name), options);
}

std::string channel_list(const BvhJoint& joint) {
  std::string out;
  for (BvhChannel c : joint.channels)
    out += std::string(bvh_channel_name(c)) + " ";
  return out;
}

const BvhJoint& joint_named(const BvhFile& file, const std::string& name) {
  for (const BvhJoint& joint : file.joints)
    if (joint.name == name) return joint;
  ADD_FAILURE() << "no joint " << name;
  return file.joints[0];
}

BvhFile parse_file(const std::string& name) {
  auto text = read_text_file(bvh_path(name));
  EXPECT_TRUE(text);
  auto file = parse_bvh(text.value(), name);
  EXPECT_TRUE(file) << file.error().message;
  return file.value();
}

bool has_warning(const ImportedModel& model, const std::string& words) {
  for (const std::string& w : model.warnings)
    if (w.find(words) != std::string::npos) return true;
  return false;
}

TEST(BvhRead, CmuWalkStructure) {
  auto model = load("cmu_131_01_walk.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 31u);
  EXPECT_EQ(m.end_sites.size(), 7u);
  EXPECT_EQ(m.skeleton.bones[0].name, "Hips");
  EXPECT_EQ(m.skeleton.bones[0].parent, "");
  EXPECT_EQ(m.skeleton.bones[5].name, "LeftToe");
  EXPECT_EQ(m.skeleton.bones[5].parent, "LeftAnkle");
  // The first End Site ends LeftToe: OFFSET 0.00000 -0.00000 1.13491, at 0.1 m per unit.
  EXPECT_EQ(m.end_sites[0].bone, 5u);
  EXPECT_NEAR(m.end_sites[0].offset.z, 0.113491f, 1e-7);
  // The rest skeleton spans 24.26704 units along Y: 0.1 m per unit makes it 2.43 m.
  EXPECT_TRUE(has_warning(m, "0.1 m per unit guessed")) << m.warnings[0];
  EXPECT_TRUE(has_warning(m, "24.267 units, along Y"));
  // LeftHip: OFFSET 1.24777 -1.64261 0.71711.
  EXPECT_NEAR(
      glm::distance(m.skeleton.bones[2].offset, glm::vec3(0.124777f, -0.164261f, 0.071711f)), 0.0f,
      1e-7);
  ASSERT_EQ(m.clips.size(), 1u);
  const Clip& clip = m.clips[0];
  EXPECT_EQ(clip.name, "cmu_131_01_walk");
  EXPECT_EQ(clip.bone_names.size(), 31u);
  // `Frame Time: .0083333`, written with a leading dot.
  EXPECT_NEAR(clip.frame_rate, 1.0 / 0.0083333, 1e-3);
  EXPECT_EQ(clip.tracks.size(), 32u);  // 31 rotations and the root's translation
  for (const Track& track : clip.tracks) {
    EXPECT_EQ(track.key_count(), 994u);
    EXPECT_EQ(track.interpolation, Interpolation::linear);
  }
  EXPECT_NEAR(clip.end_time(), 993 * 0.0083333, 1e-5);
  EXPECT_TRUE(clip.validate());
  // The last frame line starts 2.2348 16.0803 11.9624: the root's position.
  const Track* root = find_track(clip, 0, TrackTarget::translation);
  ASSERT_NE(root, nullptr);
  EXPECT_NEAR(root->values[993 * 3 + 0], 0.22348f, 2e-7);
  EXPECT_NEAR(root->values[993 * 3 + 1], 1.60803f, 2e-7);
  EXPECT_NEAR(root->values[993 * 3 + 2], 1.19624f, 2e-7);
}

TEST(BvhRead, CmuWalkChannelOrdersAndLineEnds) {
  auto text = read_text_file(bvh_path("cmu_131_01_walk.bvh"));
  ASSERT_TRUE(text);
  // The file mixes CRLF lines (160 of them) with LF ones, and its CHANNELS lines of the left arm
  // (line 102 on) start at column 1.
  size_t crlf = 0, lf = 0;
  for (size_t i = 0; i < text.value().size(); ++i) {
    if (text.value()[i] != '\n') continue;
    (i > 0 && text.value()[i - 1] == '\r') ? ++crlf : ++lf;
  }
  EXPECT_EQ(crlf, 160u);
  EXPECT_GT(lf, 900u);
  const BvhFile file = parse_file("cmu_131_01_walk.bvh");
  EXPECT_EQ(file.channel_count, 96u);
  EXPECT_EQ(file.frame_count, 994u);
  EXPECT_DOUBLE_EQ(file.frame_time, 0.0083333);
  EXPECT_EQ(channel_list(file.joints[0]),
            "Xposition Yposition Zposition Zrotation Yrotation Xrotation ");
  EXPECT_EQ(channel_list(joint_named(file, "LeftHip")), "Zrotation Yrotation Xrotation ");
  EXPECT_EQ(channel_list(joint_named(file, "LeftShoulder")), "Zrotation Xrotation Yrotation ");
  int zyx = 0, zxy = 0;
  for (size_t j = 1; j < file.joints.size(); ++j) {
    const std::string list = channel_list(file.joints[j]);
    zyx += list == "Zrotation Yrotation Xrotation ";
    zxy += list == "Zrotation Xrotation Yrotation ";
  }
  EXPECT_EQ(zyx, 18);
  EXPECT_EQ(zxy, 12);
}

TEST(BvhRead, CmuWalkLeftLegZyxAtFrame500) {
  auto model = load("cmu_131_01_walk.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const HandJoint chain[] = {
      // cmu_131_01_walk.bvh, the line of frame 500 (file line 688)
      {"Hips", {7.5043, 15.543, -27.2503}, "ZYX", {-5.2925, -8.0328, 3.9503}},
      {"LHipJoint", {0.0, 0.0, 0.0}, "ZYX", {0.0, 0.0, 0.0}},
      {"LeftHip", {1.24777, -1.64261, 0.71711}, "ZYX", {-17.4666, 11.8835, -1.663}},
      {"LeftKnee", {2.49329, -6.85026, 0.0}, "ZYX", {4.9156, 13.2881, 40.4567}},
      {"LeftAnkle", {2.3677, -6.5052, 0.0}, "ZYX", {5.7266, 10.4258, -49.2666}},
      {"LeftToe", {0.1482, -0.40718, 2.21395}, "ZYX", {0.0481, 1.4155, 3.8928}},
  };
  check_chain(model.value(), chain, 500, 0.1,
              {8.716286073053103, 1.4566424448756945, -30.391575866874817}, true);
}

TEST(BvhRead, CmuWalkLeftArmZxyAtFrame500) {
  auto model = load("cmu_131_01_walk.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const HandJoint chain[] = {
      // cmu_131_01_walk.bvh, the line of frame 500; the arm joints list Z X Y
      {"Hips", {7.5043, 15.543, -27.2503}, "ZYX", {-5.2925, -8.0328, 3.9503}},
      {"lowerback", {0.0, 0.0, 0.0}, "ZYX", {3.6625, 6.5799, -0.9151}},
      {"Chest", {-0.02305, 1.9866, 0.00319}, "ZYX", {2.2492, 8.7689, -1.217}},
      {"Chest2", {-0.00718, 1.99033, -0.00533}, "ZYX", {0.3356, 4.3658, -0.5515}},
      {"LeftCollar", {0.0, 0.0, 0.0}, "ZYX", {-0.0, -0.0, 0.0}},
      {"LeftShoulder", {3.05381, 1.47088, -0.01697}, "ZXY", {1.5226, 28.4428, -33.2871}},
      {"LeftElbow", {0.0, -4.25106, 0.0}, "ZXY", {34.4957, -44.4487, 14.4591}},
      {"LeftWrist", {0.0, -3.27592, 0.0}, "ZXY", {9.3717, -17.6481, -13.8685}},
  };
  check_chain(model.value(), chain, 500, 0.1,
              {10.51778138145604, 14.397840271353962, -28.41506746927924}, true);
}

TEST(BvhRead, CmuWalkBetweenFramesIsTheSlerpOfTheLines) {
  auto model = load("cmu_131_01_walk.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const Clip& clip = model.value().clips[0];
  // LeftKnee (Z Y X) on the lines of frames 500 and 501 (file lines 688 and 689).
  const HandJoint a{"LeftKnee", {}, "ZYX", {4.9156, 13.2881, 40.4567}};
  const HandJoint b{"LeftKnee", {}, "ZYX", {5.2399, 13.649, 41.8493}};
  const Track* track = find_track(clip, 3, TrackTarget::rotation);
  ASSERT_NE(track, nullptr);
  const float middle = 0.5f * (track->times[500] + track->times[501]);
  const glm::vec4 q = sample_track(*track, middle);
  const glm::dquat expected = glm::slerp(hand_rotation(a), hand_rotation(b), 0.5);
  EXPECT_LT(test::angle_between(live_quat{q.x, q.y, q.z, q.w}, to_live(expected)), 1e-6);
}

TEST(BvhRead, KeysOfOneTrackStayInOneHemisphere) {
  for (const char* name : {"cmu_131_01_walk.bvh", "wspr_milad.bvh", "animdrawings_zombie.bvh"}) {
    SCOPED_TRACE(name);
    auto model = load(name);
    ASSERT_TRUE(model) << model.error().message;
    for (const Track& track : model.value().clips[0].tracks) {
      if (track.target != TrackTarget::rotation) continue;
      for (size_t k = 1; k < track.key_count(); ++k) {
        const float* p = track.values.data() + (k - 1) * 4;
        const float* q = track.values.data() + k * 4;
        ASSERT_GE(p[0] * q[0] + p[1] * q[1] + p[2] * q[2] + p[3] * q[3], 0.0f) << "key " << k;
      }
    }
  }
}

TEST(BvhRead, ZombieYxzThumb) {
  auto model = load("animdrawings_zombie.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 27u);
  EXPECT_EQ(m.end_sites.size(), 7u);
  EXPECT_EQ(m.skeleton.bones[5].name, "Neck");
  EXPECT_EQ(m.skeleton.bones[5].parent, "Spine3");
  EXPECT_EQ(m.clips[0].tracks[0].key_count(), 779u);
  // `Frame Time:` followed by a tab, then 0.0333333.
  EXPECT_NEAR(m.clips[0].frame_rate, 1.0 / 0.0333333, 1e-4);
  // Its largest rest extent is 45.35275 units along Z: 0.1 m per unit, and a note on Z-up.
  EXPECT_TRUE(has_warning(m, "0.1 m per unit guessed"));
  EXPECT_TRUE(has_warning(m, "along Z, not Y"));
  const BvhFile file = parse_file("animdrawings_zombie.bvh");
  EXPECT_EQ(channel_list(joint_named(file, "LeftHandThumb1")), "Yrotation Xrotation Zrotation ");
  EXPECT_EQ(channel_list(joint_named(file, "LeftHand")), "Xrotation Yrotation Zrotation ");
  const HandJoint chain[] = {
      // animdrawings_zombie.bvh, the line of frame 300
      {"Hips", {-2.1866, 34.7168, 23.6382}, "XYZ", {6.7429, 12.2667, 168.5563}},
      {"Spine", {0.0, 1.15266, 1.729}, "XYZ", {-0.6282, 6.6086, 1.1966}},
      {"Spine1", {0.0, 0.40032, 2.27031}, "XYZ", {-0.1517, -2.1842, 0.1866}},
      {"Spine2", {0.0, 0.20092, 2.29656}, "XYZ", {10.9081, 15.2606, 8.5724}},
      {"Spine3", {0.0, 0.0, 2.30533}, "XYZ", {-1.1867, 6.0097, -0.8041}},
      {"LeftShoulder", {0.78828, -1.3138, 4.25672}, "XYZ", {1.7939, 12.0538, -6.1221}},
      {"LeftArm", {3.91513, 0.0, 0.0}, "XYZ", {29.2219, 31.8953, -76.82}},
      {"LeftForeArm", {6.91491, 0.0, 0.0}, "XYZ", {-0.0, 0.0, 9.7457}},
      {"LeftHand", {6.09622, 0.0, 0.0}, "XYZ", {2.1013, 0.003, -2.2545}},
      {"LeftHandThumb1", {0.69998, -1.16663, -0.46665}, "YXZ", {0.0, -0.0, 0.0}},
  };
  check_chain(m, chain, 300, 0.1, {-4.6423674474926635, 44.29835389052364, 24.827112207548225},
              true);
}

TEST(BvhRead, WaveHelloRightArm) {
  auto model = load("animdrawings_wave_hello.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 27u);
  EXPECT_EQ(m.end_sites.size(), 7u);
  EXPECT_EQ(m.clips[0].tracks[0].key_count(), 839u);
  // Frame Time 0.008342: 119.875 Hz.
  EXPECT_NEAR(m.clips[0].frame_rate, 119.875f, 1e-3);
  EXPECT_NEAR(m.clips[0].end_time(), 838 * 0.008342, 1e-5);
  EXPECT_TRUE(has_warning(m, "0.1 m per unit guessed"));
  const HandJoint chain[] = {
      // animdrawings_wave_hello.bvh, the line of frame 400
      {"Hips", {0.6803, -1.8829, 23.6206}, "XYZ", {-0.1537, -1.5723, 179.8812}},
      {"Spine", {0.0, 0.84964, 1.27446}, "XYZ", {-4.0637, -3.457, 0.2158}},
      {"Spine1", {0.0, 0.29508, 1.67346}, "XYZ", {-1.2859, -2.0058, -0.182}},
      {"Spine2", {0.0, 0.1481, 1.69281}, "XYZ", {6.7541, 0.7179, 7.1428}},
      {"Spine3", {0.0, 0.0, 1.69928}, "XYZ", {0.5759, 5.4149, -0.7574}},
      {"RightShoulder", {-0.72014, -1.20022, 3.88874}, "XYZ", {3.3758, -6.5749, 5.9445}},
      {"RightArm", {-3.57668, 0.0, 0.0}, "XYZ", {-23.1535, -14.8608, -9.7814}},
      {"RightForeArm", {-5.92485, 0.0, 0.0}, "XYZ", {-0.0, 0.0001, 55.104}},
      {"RightHand", {-6.63013, 0.0, 0.0}, "XYZ", {26.5688, 31.6209, -2.4348}},
      {"RightHandThumb1", {-0.66129, -1.10214, -0.44086}, "YXZ", {0.0, -0.0, -0.0}},
  };
  check_chain(m, chain, 400, 0.1, {13.143336939551054, 6.402578067765731, 31.23691122878997}, true);
}

TEST(BvhRead, WsprEveryJointWithSixChannels) {
  auto text = read_text_file(bvh_path("wspr_milad.bvh"));
  ASSERT_TRUE(text);
  // A blank line between MOTION and Frames:, and CRLF line ends throughout.
  EXPECT_NE(text.value().find("MOTION\r\n\r\nFrames: 422"), std::string::npos);
  auto model = read_bvh(text.value(), bvh_path("wspr_milad.bvh").string());
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 59u);
  EXPECT_EQ(m.end_sites.size(), 13u);
  EXPECT_EQ(m.skeleton.bones[5].name, "LeftLeg");
  EXPECT_EQ(m.skeleton.bones[5].parent, "LeftUpLeg");
  // Largest extent 172.69 units along Y: 0.01 m per unit, 1.73 m.
  EXPECT_TRUE(has_warning(m, "0.01 m per unit guessed"));
  EXPECT_TRUE(has_warning(m, "is 1.73 m"));
  // The root's OFFSET 0.000 93.020 0.000 is where it stands at rest.
  EXPECT_NEAR(m.rest_root_translation.y, 0.9302f, 1e-6);
  const Clip& clip = m.clips[0];
  EXPECT_NEAR(clip.frame_rate, 125.0f, 1e-4);
  EXPECT_EQ(clip.tracks.size(), 118u);  // a rotation and a translation track per joint
  for (const Track& track : clip.tracks)
    EXPECT_EQ(track.key_count(), 422u);
  // The values are whole translations (near the offsets), so they replace the OFFSETs.
  EXPECT_FALSE(has_warning(m, "changes added"));
  const BvhFile file = parse_file("wspr_milad.bvh");
  EXPECT_EQ(file.channel_count, 354u);
  for (const BvhJoint& joint : file.joints)
    EXPECT_EQ(channel_list(joint), "Xposition Yposition Zposition Xrotation Yrotation Zrotation ");
  const HandJoint chain[] = {
      // wspr_milad.bvh, the line of frame 200: position channels replace the offsets
      {"Hips", {34.711544, 93.147781, -39.008053}, "XYZ", {156.803223, 86.53096, -155.378128}},
      {"LeftUpLeg", {9.125937, -1.605415, 0.25676}, "XYZ", {-163.710114, 36.558968, 177.80603}},
      {"LeftLeg", {-0.024965, -41.917065, 0.03486}, "XYZ", {17.201483, -6.797345, -0.450213}},
      {"LeftFoot", {-0.753657, -42.58622, -4.332062}, "XYZ", {-5.37221, -25.043076, -10.335676}},
  };
  check_chain(m, chain, 200, 0.01, {25.03637942110672, 9.484001799243075, -42.71890548156444},
              false);
}

TEST(BvhRead, MakehumanWalkTabsAndXyz) {
  auto text = read_text_file(bvh_path("makehuman_walk1.bvh"));
  ASSERT_TRUE(text);
  EXPECT_NE(text.value().find("\n\tOFFSET 0.000000 1.235290 9.556880"), std::string::npos);
  auto model = load("makehuman_walk1.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 75u);
  EXPECT_EQ(m.end_sites.size(), 16u);
  EXPECT_EQ(m.skeleton.bones[5].name, "Head");
  EXPECT_EQ(m.skeleton.bones[5].parent, "Neck");
  // Frame Time 0.041667: 24 Hz; 14 frames.
  EXPECT_NEAR(m.clips[0].frame_rate, 1.0 / 0.041667, 1e-4);
  EXPECT_EQ(m.clips[0].tracks[0].key_count(), 14u);
  // Largest extent 16.362838 units along Z (MakeHuman works in decimetres, Z up): 0.1 m.
  EXPECT_TRUE(has_warning(m, "0.1 m per unit guessed"));
  EXPECT_TRUE(has_warning(m, "along Z, not Y"));
  // The root's position channels are (near) 0 0 0 on every line while its OFFSET is
  // 0 1.23529 9.55688:
  // MakeHuman's changes from the OFFSET.
  EXPECT_TRUE(has_warning(m, "changes added"));
  const BvhFile file = parse_file("makehuman_walk1.bvh");
  for (size_t j = 1; j < file.joints.size(); ++j)
    EXPECT_EQ(channel_list(file.joints[j]), "Xrotation Yrotation Zrotation ");
  const HandJoint chain[] = {
      // makehuman_walk1.bvh, the line of frame 7 (the root: OFFSET + its 0 0 0.000001)
      {"Root", {0.0, 1.23529, 9.556881}, "XYZ", {-3.354723, 3.8268, -1.438598}},
      {"Hips", {0.0, -0.335706, 0.41776}, "XYZ", {-3e-06, -0.0, 0.0}},
      {"__UpLeg_L", {0.0, 0.022872, -0.78574}, "XYZ", {0.0, -0.0, 0.0}},
      {"UpLeg_L", {1.0205, -0.049429, -0.18571}, "XYZ", {-32.406548, -3.075941, -3.88663}},
      {"LoLeg_L", {-0.11534, 0.263813, -4.2554}, "XYZ", {58.960434, -1.075366, -3.878683}},
      {"Foot_L", {-0.219506, 0.08064, -3.913219}, "XYZ", {-13.919509, 20.262575, 14.357331}},
  };
  check_chain(m, chain, 7, 0.1, {0.8119562424094787, 0.17331856248765543, 1.7880288887651825},
              true);
}

TEST(BvhRead, MakehumanTposePositionChannelsOnJoints) {
  auto model = load("makehuman_tpose.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  EXPECT_EQ(m.skeleton.bones.size(), 173u);
  EXPECT_EQ(m.end_sites.size(), 49u);
  EXPECT_EQ(m.clips[0].tracks[0].key_count(), 1u);
  EXPECT_EQ(m.clips[0].end_time(), 0.0f);
  const BvhFile file = parse_file("makehuman_tpose.bvh");
  int six = 0;
  for (size_t j = 1; j < file.joints.size(); ++j)
    six += file.joints[j].channels.size() == 6;
  EXPECT_EQ(six, 143);
  EXPECT_EQ(file.channel_count, 951u);
  // The joints' position channels are (near) zero: changes added to the OFFSETs.
  EXPECT_TRUE(has_warning(m, "changes added"));
  const HandJoint chain[] = {
      // makehuman_tpose.bvh, its one frame line; translations are OFFSET + position channels
      {"root", {0.0, 1.2788, 0.659154}, "XYZ", {-0.0, 0.0, -0.0}},
      {"pelvis.R", {0.0, -0.79065, 0.041951}, "XYZ", {1e-06, 0.0, 0.0}},
      {"upperleg01.R", {-1.02615, 0.083862, -0.0832}, "XYZ", {6e-06, -3.983394, 2.3e-05}},
      {"upperleg02.R", {-0.1064, -0.106258, -0.786658}, "XYZ", {-1e-06, -2e-06, -2e-06}},
      {"lowerleg01.R", {-0.3071, -0.219482, -3.204812}, "XYZ", {-0.0, 1e-06, 1e-06}},
  };
  check_chain(m, chain, 0, 0.1, {-1.1613740091678193, 0.24627228022932773, -3.3926472869542894},
              false);

  // Read as whole translations instead, the joints collapse onto their parents (the values
  // are zero), as the option says.
  BvhReadOptions replace;
  replace.joint_positions = BvhJointPositions::replace_offset;
  replace.scale = 0.1f;
  auto replaced = load("makehuman_tpose.bvh", replace);
  ASSERT_TRUE(replaced);
  EXPECT_FALSE(has_warning(replaced.value(), "changes added"));
  const Track* t = find_track(replaced.value().clips[0], 2, TrackTarget::translation);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(glm::length(glm::vec3(t->values[0], t->values[1], t->values[2])), 0.0f);
}

TEST(BvhRead, GivenScaleIsUsedWithoutWarning) {
  BvhReadOptions options;
  options.scale = 0.0254f;  // inches
  auto model = load("cmu_131_01_walk.bvh", options);
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_TRUE(model.value().warnings.empty());
  // LeftKnee: OFFSET 2.49329 -6.85026 0.00000.
  EXPECT_NEAR(model.value().skeleton.bones[3].offset.y, -6.85026f * 0.0254f, 1e-7);
  options.scale = -1.0f;
  auto refused = load("cmu_131_01_walk.bvh", options);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("scale must be a positive number"), std::string::npos);
}

TEST(BvhRead, GuessedScalesOfEveryFile) {
  const std::pair<const char*, double> expected[] = {
      {"animdrawings_wave_hello.bvh", 0.1}, {"animdrawings_zombie.bvh", 0.1},
      {"cmu_131_01_walk.bvh", 0.1},         {"makehuman_tpose.bvh", 0.1},
      {"makehuman_walk1.bvh", 0.1},         {"wspr_milad.bvh", 0.01}};
  // Largest rest extents, by the script: 40.31644, 45.35275, 24.26704, 16.571419, 16.362838,
  // 172.69 units.
  const double extents[] = {40.31644, 45.35275, 24.26704, 16.571419, 16.362838, 172.69};
  for (size_t i = 0; i < 6; ++i) {
    SCOPED_TRACE(expected[i].first);
    const BvhFile file = parse_file(expected[i].first);
    double extent = 0.0;
    EXPECT_EQ(guess_bvh_scale(file, &extent), expected[i].second);
    EXPECT_NEAR(extent, extents[i], 1e-9);
  }
}

TEST(BvhRead, LineEndsAndSpacingOfAllKinds) {
  // One small file, written with LF, CRLF, a lone CR, tabs, no indentation, blank lines, and
  // numbers as `.5`, `+1` and `-0`.
  const std::string text =
      "HIERARCHY\r\nROOT Hips\n{\r\n\tOFFSET 0 90 0\rCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n  JOINT Chest\n{\n OFFSET\t0 20 0\n\n\tCHANNELS 1 "
      "Xrotation\nEnd Site\n{\nOFFSET 0 60 0\n}\n}\n}\n\nMOTION\r\n\r\nFrames: 2\nFrame Time: "
      ".5\n+1 90 -0 0 0 0 30\r\n\n2 91 0 0 0 0 60\n\n";
  auto model = read_bvh(text, "dir/spacing.bvh");
  ASSERT_TRUE(model) << model.error().message;
  const ImportedModel& m = model.value();
  ASSERT_EQ(m.skeleton.bones.size(), 2u);
  EXPECT_EQ(m.clips[0].name, "spacing");
  EXPECT_EQ(m.clips[0].frame_rate, 2.0f);
  // The rest skeleton spans 90 .. 170 units along Y: 0.01 m per unit makes it 0.8 m.
  EXPECT_NEAR(m.skeleton.bones[1].offset.y, 0.2f, 1e-7);
  const Track* chest = find_track(m.clips[0], 1, TrackTarget::rotation);
  ASSERT_NE(chest, nullptr);
  EXPECT_FLOAT_EQ(chest->times[1], 0.5f);
  // One Xrotation channel: 60 degrees about X, the other axes zero.
  const glm::dquat expected = glm::angleAxis(glm::radians(60.0), glm::dvec3(1, 0, 0));
  EXPECT_LT(test::angle_between(to_live(key_rotation(*chest, 1)), to_live(expected)), 1e-6);
  const Track* root = find_track(m.clips[0], 0, TrackTarget::translation);
  ASSERT_NE(root, nullptr);
  EXPECT_FLOAT_EQ(root->values[0], 0.01f);
  EXPECT_FLOAT_EQ(root->values[4], 0.91f);
}

TEST(BvhRead, ErrorLinesCountEveryKindOfLineEnd) {
  // The bad word sits on line 6 after CRLF, LF, a lone CR and a blank CRLF line.
  const std::string text = "HIERARCHY\r\nROOT A\n{\rOFFSET 0 0 0\r\n\r\n  BOGUS\n}\n";
  auto model = read_bvh(text, "ends.bvh");
  ASSERT_FALSE(model);
  EXPECT_EQ(model.error().message.substr(0, 13), "ends.bvh:6:3:");
  EXPECT_EQ(model.error().where, "6:3");
}

TEST(BvhRead, ZeroFramesGiveAClipWithoutTracks) {
  const std::string text =
      "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "End Site\n{\nOFFSET 0 100 0\n}\n}\nMOTION\nFrames: 0\nFrame Time: 0.01\n";
  auto model = read_bvh(text, "empty_motion.bvh");
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_TRUE(model.value().clips[0].tracks.empty());
  EXPECT_TRUE(has_warning(model.value(), "Frames: 0"));
}

}  // namespace
}  // namespace live::io
