// Writing BVH: read, write, read again gives the same skeleton and the same poses at every frame;
// what the writer puts in the HIERARCHY; atomic saves.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "live/host/files.hpp"
#include "live/host/forward_kinematics.hpp"
#include "live/io/bvh.hpp"
#include "live_test.hpp"

namespace live::io {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<Character> character_of(ImportedModel model) {
  auto character = build_character(std::move(model), nullptr);
  EXPECT_TRUE(character) << character.error().message;
  return character ? character.value() : nullptr;
}

struct Pose {
  std::vector<live_quat> local;
  std::vector<glm::vec3> world;
  glm::vec3 root{0.0f};
};

Pose sample(const Character& character, const Clip& clip, float time) {
  const Skeleton& skeleton = *character.skeleton;
  const ClipBinding binding = bind_clip(clip, skeleton);
  std::vector<uint32_t> cursors(clip.tracks.size(), 0);
  Pose pose;
  pose.local.resize(skeleton.bone_count());
  live_vec3 root{};
  SampleClipJob job;
  job.clip = &clip;
  job.binding = &binding;
  job.skeleton = &skeleton;
  job.time = time;
  job.rest_root_translation = character.rest_root_translation;
  job.cursors = cursors;
  job.rotations = pose.local;
  job.root_translation = &root;
  EXPECT_TRUE(job.run());
  pose.root = to_glm(root);
  std::vector<glm::quat> world_rotations(skeleton.bone_count());
  std::vector<live_mat4> matrices(skeleton.bone_count());
  pose.world.resize(skeleton.bone_count());
  LocalToWorldJob fk;
  fk.skeleton = &skeleton;
  fk.local_rotations = pose.local;
  fk.root_translation = pose.root;
  fk.world_rotations = world_rotations;
  fk.world_positions = pose.world;
  fk.world_matrices = matrices;
  EXPECT_TRUE(fk.run());
  return pose;
}

// Read `name`, write it, read the text again: the skeletons and every frame's pose agree.
void check_round_trip(const std::string& name, size_t expected_frames) {
  SCOPED_TRACE(name);
  auto first = load_bvh(test::data_dir() / "bvh" / name);
  ASSERT_TRUE(first) << first.error().message;
  auto original = character_of(first.value());
  ASSERT_NE(original, nullptr);
  const Clip& clip = original->library.at(0);

  auto text = format_bvh(*original, clip);
  ASSERT_TRUE(text) << text.error().message;
  auto second = read_bvh(text.value(), "written/" + name);
  ASSERT_TRUE(second) << second.error().message;
  // Written in centimetres, read back at 0.01 m per unit.
  ASSERT_FALSE(second.value().warnings.empty());
  EXPECT_NE(second.value().warnings[0].find("0.01 m per unit guessed"), std::string::npos)
      << second.value().warnings[0];
  auto again = character_of(second.value());
  ASSERT_NE(again, nullptr);

  const Skeleton& a = *original->skeleton;
  const Skeleton& b = *again->skeleton;
  ASSERT_EQ(a.bone_count(), b.bone_count());
  for (uint32_t bone = 0; bone < a.bone_count(); ++bone) {
    SCOPED_TRACE(a.bone_name(bone));
    EXPECT_EQ(a.bone_name(bone), b.bone_name(bone));
    EXPECT_EQ(a.parents()[bone], b.parents()[bone]);
    if (bone > 0) {
      EXPECT_LT(glm::distance(to_glm(a.rest_offsets()[bone]), to_glm(b.rest_offsets()[bone])),
                1e-5f);
    }
  }
  EXPECT_LT(glm::distance(original->rest_root_translation, again->rest_root_translation), 1e-5f);
  // Every End Site comes back; leaves that had none get one of zero length.
  size_t matched = 0;
  for (const EndSite& site : again->end_sites) {
    bool found = false;
    for (const EndSite& old : original->end_sites)
      found |= old.bone == site.bone && glm::distance(old.offset, site.offset) < 1e-5f;
    if (found)
      ++matched;
    else
      EXPECT_EQ(site.offset, glm::vec3(0.0f));
  }
  EXPECT_EQ(matched, original->end_sites.size());

  const Clip& read_back = again->library.at(0);
  EXPECT_NEAR(read_back.frame_rate, clip.frame_rate, 1e-3 * clip.frame_rate);
  const Track& keys = clip.tracks[0];
  ASSERT_EQ(keys.key_count(), expected_frames);
  ASSERT_EQ(read_back.tracks[0].key_count(), expected_frames);
  double worst_angle = 0.0, worst_distance = 0.0;
  for (size_t f = 0; f < expected_frames; ++f) {
    const Pose p = sample(*original, clip, keys.times[f]);
    const Pose q = sample(*again, read_back, read_back.tracks[0].times[f]);
    for (uint32_t bone = 0; bone < a.bone_count(); ++bone) {
      worst_angle = std::max(worst_angle, test::angle_between(p.local[bone], q.local[bone]));
      worst_distance =
          std::max(worst_distance, double(glm::distance(p.world[bone], q.world[bone])));
    }
    worst_distance = std::max(worst_distance, double(glm::distance(p.root, q.root)));
  }
  EXPECT_LT(worst_angle, 1e-5);
  EXPECT_LT(worst_distance, 1e-5);
}

TEST(BvhWrite, RoundTripCmuWalk) {
  check_round_trip("cmu_131_01_walk.bvh", 994);
}

TEST(BvhWrite, RoundTripMakehumanWalk) {
  check_round_trip("makehuman_walk1.bvh", 14);
}

TEST(BvhWrite, RoundTripZombie) {
  check_round_trip("animdrawings_zombie.bvh", 779);
}

// A small character made here: a root, two children, a grandchild listed after its uncle (so
// the file's depth-first order differs from the skeleton's), rest rotations that are not
// identity, and one rotation track.
ImportedModel small_model() {
  ImportedModel model;
  model.source = "small";
  auto bone = [](const char* name, const char* parent, glm::vec3 offset, glm::quat rest) {
    BoneSettings b;
    b.name = name;
    b.parent = parent;
    b.offset = offset;
    b.rest_rotation = rest;
    return b;
  };
  const glm::quat quarter_z = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  model.skeleton.bones = {
      bone("Hips", "", {0, 0, 0}, glm::quat(1, 0, 0, 0)),
      bone("Left Leg", "Hips", {0.1f, -0.05f, 0}, quarter_z),
      bone("Spine", "Hips", {0, 0.2f, 0}, glm::quat(1, 0, 0, 0)),
      bone("Left Foot", "Left Leg", {0, -0.4f, 0.02f}, glm::quat(1, 0, 0, 0)),
  };
  model.rest_root_translation = {0, 0.9f, 0};
  model.end_sites.push_back(EndSite{2, {0, 0.3f, 0}});
  Clip clip;
  clip.name = "bend";
  clip.bone_names = {"Spine"};
  Track track;
  track.bone = 0;
  track.target = TrackTarget::rotation;
  track.times = {0.0f, 1.0f};
  const glm::quat bent = glm::angleAxis(glm::radians(40.0f), glm::vec3(1, 0, 0));
  track.values = {0, 0, 0, 1, bent.x, bent.y, bent.z, bent.w};
  clip.tracks.push_back(track);
  model.clips.push_back(clip);
  return model;
}

TEST(BvhWrite, HierarchyOfASmallCharacter) {
  auto character = character_of(small_model());
  ASSERT_NE(character, nullptr);
  BvhWriteOptions options;
  options.frame_rate = 10.0f;
  auto text = format_bvh(*character, character->library.at(0), options);
  ASSERT_TRUE(text) << text.error().message;
  const std::string expected_head =
      "HIERARCHY\n"
      "ROOT Hips\n"
      "{\n"
      "\tOFFSET 0 90 0\n"
      "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Left_Leg\n"
      "\t{\n"
      "\t\tOFFSET 10 -5 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT Left_Foot\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 -40 2\n"
      "\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n"
      "\t\t\t{\n"
      "\t\t\t\tOFFSET 0 0 0\n"
      "\t\t\t}\n"
      "\t\t}\n"
      "\t}\n"
      "\tJOINT Spine\n"
      "\t{\n"
      "\t\tOFFSET 0 20 0\n"
      "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n"
      "\t\t{\n"
      "\t\t\tOFFSET 0 30 0\n"
      "\t\t}\n"
      "\t}\n"
      "}\n"
      "MOTION\n"
      "Frames: 11\n"
      "Frame Time: 0.1\n";
  ASSERT_EQ(text.value().substr(0, expected_head.size()), expected_head);
  // Frame 0: the root at 0 90 0 cm, Hips unrotated, Left_Leg at its rest (90 degrees about Z),
  // Left_Foot and Spine at rest; in Z X Y order per joint.
  const std::string first_line = text.value().substr(
      expected_head.size(), text.value().find('\n', expected_head.size()) - expected_head.size());
  const double expected_values[] = {0, 90, 0, 0, 0, 0, 90, 0, 0, 0, 0, 0, 0, 0, 0};
  std::istringstream values(first_line);
  for (double expected : expected_values) {
    double value = -1.0;
    values >> value;
    // The rest rotation is a float quaternion: 90 degrees to 1e-5.
    EXPECT_NEAR(value, expected, 1e-5) << first_line;
  }
  EXPECT_TRUE(values.eof());

  auto back = read_bvh(text.value(), "small.bvh", BvhReadOptions{0.01f});
  ASSERT_TRUE(back) << back.error().message;
  const ImportedModel& m = back.value();
  ASSERT_EQ(m.skeleton.bones.size(), 4u);
  EXPECT_EQ(m.skeleton.bones[2].name, "Left_Foot");
  EXPECT_EQ(m.skeleton.bones[2].parent, "Left_Leg");
  EXPECT_EQ(m.end_sites.size(), 2u);
  EXPECT_EQ(m.clips[0].frame_rate, 10.0f);
  // Spine's track (written for every bone) ends at 40 degrees about X; Left_Leg keeps its rest.
  const Clip& clip = m.clips[0];
  for (const Track& track : clip.tracks) {
    EXPECT_EQ(track.key_count(), 11u);
    if (track.target != TrackTarget::rotation) continue;
    const float* last = track.values.data() + 10 * 4;
    const live_quat q{last[0], last[1], last[2], last[3]};
    const std::string& bone = clip.bone_names[track.bone];
    if (bone == "Spine")
      EXPECT_LT(test::angle_between(q, test::from_degrees(40, 0, 0)), 1e-6);
    else if (bone == "Left_Leg")
      EXPECT_LT(test::angle_between(q, test::from_degrees(0, 0, 90)), 1e-6);
    else
      EXPECT_LT(test::angle_between(q, kIdentityQuat), 1e-6);
  }
}

TEST(BvhWrite, FrameRates) {
  auto character = character_of(small_model());
  ASSERT_NE(character, nullptr);
  Clip clip = character->library.at(0);
  // No rate given and none in the clip: 30 Hz, 0 to 1 s inclusive.
  clip.frame_rate = 0.0f;
  auto text = format_bvh(*character, clip);
  ASSERT_TRUE(text);
  EXPECT_NE(text.value().find("Frames: 31\nFrame Time: 0.033333333\n"), std::string::npos)
      << text.value().substr(text.value().find("MOTION"), 48);
  // The clip's own rate.
  clip.frame_rate = 4.0f;
  text = format_bvh(*character, clip);
  ASSERT_TRUE(text);
  EXPECT_NE(text.value().find("Frames: 5\nFrame Time: 0.25\n"), std::string::npos);
  // An end between two frames gets one more frame, holding the last key.
  clip.tracks[0].times[1] = 0.9f;
  text = format_bvh(*character, clip);
  ASSERT_TRUE(text);
  EXPECT_NE(text.value().find("Frames: 5\n"), std::string::npos);
  BvhWriteOptions bad;
  bad.frame_rate = -1.0f;
  EXPECT_FALSE(format_bvh(*character, clip, bad));
  bad = {};
  bad.units_per_metre = 0.0f;
  EXPECT_FALSE(format_bvh(*character, clip, bad));
}

TEST(BvhWrite, AnglesStayContinuousAcrossHalfTurns) {
  // A joint turning about Y through +-180 degrees: the written angles go on past 180 rather than
  // jumping to -180, so tools that interpolate the numbers take the short way.
  auto model = small_model();
  Clip& clip = model.clips[0];
  clip.tracks[0].times = {0.0f, 1.0f, 2.0f};
  const glm::quat a = glm::angleAxis(glm::radians(170.0f), glm::vec3(0, 1, 0));
  const glm::quat b = glm::angleAxis(glm::radians(190.0f), glm::vec3(0, 1, 0));
  const glm::quat c = glm::angleAxis(glm::radians(210.0f), glm::vec3(0, 1, 0));
  clip.tracks[0].values = {a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c.x, c.y, c.z, c.w};
  clip.frame_rate = 1.0f;
  auto character = character_of(model);
  ASSERT_NE(character, nullptr);
  auto text = format_bvh(*character, character->library.at(0));
  ASSERT_TRUE(text);
  auto back = read_bvh(text.value(), "turn.bvh");
  ASSERT_TRUE(back);
  auto file = parse_bvh(text.value(), "turn.bvh");
  ASSERT_TRUE(file);
  // Spine is joint 3 in the file; its Yrotation is its third value.
  const BvhFile& f = file.value();
  const uint32_t slot = f.joints[3].first_value + 2;
  ASSERT_EQ(f.joints[3].name, "Spine");
  double previous = f.values[slot];
  for (uint32_t frame = 1; frame < f.frame_count; ++frame) {
    const double y = f.values[frame * f.channel_count + slot];
    EXPECT_NEAR(y - previous, 20.0, 1e-3) << frame;
    previous = y;
  }
}

class BvhSave : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::temp_directory_path() /
                 ("live-test-bvh-" + std::to_string(::getpid()) + "-" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
    character_ = character_of(small_model());
    ASSERT_NE(character_, nullptr);
  }
  void TearDown() override { fs::remove_all(directory_); }
  std::vector<fs::path> files() const {
    std::vector<fs::path> out;
    for (const auto& entry : fs::recursive_directory_iterator(directory_))
      out.push_back(entry.path());
    return out;
  }
  fs::path directory_;
  std::shared_ptr<Character> character_;
};

TEST_F(BvhSave, WritesTheFileAndNoTemporary) {
  const fs::path file = directory_ / "out.bvh";
  ASSERT_TRUE(save_bvh(file, *character_, character_->library.at(0)));
  EXPECT_EQ(files(), std::vector<fs::path>{file});
  auto written = read_text_file(file);
  ASSERT_TRUE(written);
  auto formatted = format_bvh(*character_, character_->library.at(0));
  ASSERT_TRUE(formatted);
  EXPECT_EQ(written.value(), formatted.value());
  // Saving again replaces it whole.
  Clip shorter = character_->library.at(0);
  shorter.tracks[0].times[1] = 0.5f;
  ASSERT_TRUE(save_bvh(file, *character_, shorter));
  EXPECT_EQ(files(), std::vector<fs::path>{file});
  auto model = load_bvh(file);
  ASSERT_TRUE(model) << model.error().message;
  EXPECT_NEAR(model.value().clips[0].end_time(), 0.5f, 1e-6);
}

TEST_F(BvhSave, MissingDirectoryIsAnErrorAndLeavesNothing) {
  const fs::path file = directory_ / "missing" / "out.bvh";
  const Status saved = save_bvh(file, *character_, character_->library.at(0));
  ASSERT_FALSE(saved);
  EXPECT_EQ(saved.error().message, file.string() + ": cannot be written: " +
                                       (directory_ / "missing").string() + " is not a directory");
  EXPECT_TRUE(files().empty());
}

TEST_F(BvhSave, DirectoryThatIsAFileIsAnErrorAndLeavesNothingNew) {
  const fs::path blocker = directory_ / "plain";
  std::ofstream(blocker) << "x";
  const Status saved = save_bvh(blocker / "out.bvh", *character_, character_->library.at(0));
  ASSERT_FALSE(saved);
  EXPECT_NE(saved.error().message.find("is not a directory"), std::string::npos);
  EXPECT_EQ(files(), std::vector<fs::path>{blocker});
}

TEST_F(BvhSave, TargetThatIsADirectoryIsAnErrorAndLeavesNothingNew) {
  const fs::path target = directory_ / "taken.bvh";
  fs::create_directory(target);
  const Status saved = save_bvh(target, *character_, character_->library.at(0));
  ASSERT_FALSE(saved);
  EXPECT_NE(saved.error().message.find("is a directory"), std::string::npos)
      << saved.error().message;
  EXPECT_EQ(files(), std::vector<fs::path>{target});
}

TEST_F(BvhSave, UnwritableClipLeavesNoFile) {
  Clip broken = character_->library.at(0);
  broken.tracks[0].values.pop_back();
  const fs::path file = directory_ / "out.bvh";
  const Status saved = save_bvh(file, *character_, broken);
  ASSERT_FALSE(saved);
  EXPECT_EQ(saved.error().message.rfind(file.string() + ": clip \"bend\"", 0), 0u)
      << saved.error().message;
  EXPECT_TRUE(files().empty());
}

}  // namespace
}  // namespace live::io
