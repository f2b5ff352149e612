// The host extension "live.host.character/1" (sdk/include/live/character.h) as a plugin sees it
// through live_host::get_extension: bone properties, and the clip library's views.
#include <gtest/gtest.h>

#include <live/character.h>

#include <cstring>
#include <memory>
#include <numbers>

#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

// The default scene with a humanoid whose library starts empty, so that the clips these tests
// add or record are the library's only ones (the built-in humanoid ships with five).
Scene scene_without_clips() {
  Scene scene = default_scene();
  for (SceneCharacter& character : scene.characters)
    character.character->library = ClipLibrary();
  return scene;
}

// A clip on two bones, one of which the humanoid lacks, with one track of each target and each
// interpolation.
Clip wave_clip() {
  Clip clip;
  clip.name = "wave";
  clip.source = "test";
  clip.bone_names = {"LeftArm", "Tail"};
  clip.frame_rate = 2.0f;
  Track rotation;
  rotation.bone = 0;
  rotation.target = TrackTarget::rotation;
  rotation.interpolation = Interpolation::linear;
  rotation.times = {0.5f, 1.0f, 1.5f};
  rotation.values = {0, 0, 0, 1, 0, 0.3826834f, 0, 0.9238795f, 0, 0.7071068f, 0, 0.7071068f};
  Track translation;
  translation.bone = 1;
  translation.target = TrackTarget::translation;
  translation.interpolation = Interpolation::step;
  translation.times = {0.5f, 2.5f};
  translation.values = {0, 0, 0, 1, 2, 3};
  Track scale;
  scale.bone = 0;
  scale.target = TrackTarget::scale;
  scale.interpolation = Interpolation::cubic_spline;
  scale.times = {1.0f, 2.0f};
  scale.values = {0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2, 2, 0, 0, 0};
  clip.tracks = {rotation, translation, scale};
  return clip;
}

class CharacterExtensionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("pose").descriptor, nullptr) << "the pose plugin was not loaded";
  }

  void start(Scene scene = scene_without_clips()) {
    SessionSettings settings;
    settings.fps = 10.0;
    session_ = std::make_unique<Session>(std::move(scene), plugins_, settings,
                                         [](live_log_level, const std::string&) {});
    host_ = session_->host();
    extension_ = static_cast<const live_host_character*>(
        host_->get_extension(host_, LIVE_HOST_CHARACTER_ID));
    ASSERT_NE(extension_, nullptr);
  }

  const Character& character() const { return *session_->scene().characters[0].character; }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  const live_host* host_ = nullptr;
  const live_host_character* extension_ = nullptr;
};

TEST_F(CharacterExtensionTest, UnknownIdsGiveNull) {
  start();
  EXPECT_EQ(host_->get_extension(host_, "live.host.character/2"), nullptr);
  EXPECT_EQ(host_->get_extension(host_, "live.host.nothing/1"), nullptr);
  EXPECT_EQ(host_->get_extension(host_, ""), nullptr);
  EXPECT_EQ(host_->get_extension(host_, nullptr), nullptr);
  // The same struct every time.
  EXPECT_EQ(host_->get_extension(host_, LIVE_HOST_CHARACTER_ID), extension_);
  ASSERT_NE(extension_->get_bone_properties, nullptr);
  ASSERT_NE(extension_->clip_count, nullptr);
  ASSERT_NE(extension_->get_clip, nullptr);
  ASSERT_NE(extension_->find_clip, nullptr);
}

TEST_F(CharacterExtensionTest, BonePropertiesAreTheCharacters) {
  start();
  const Character& c = character();
  ASSERT_EQ(c.bone_properties.size(), 21u);
  for (uint32_t bone = 0; bone < c.skeleton->bone_count(); ++bone) {
    SCOPED_TRACE(c.skeleton->bone_name(bone));
    live_bone_properties got{};
    ASSERT_EQ(extension_->get_bone_properties(host_, 0, bone, &got), LIVE_OK);
    const BoneProperties& want = c.bone_properties[bone];
    EXPECT_EQ(got.mass, want.mass);
    EXPECT_EQ(got.stiffness, want.stiffness);
    EXPECT_EQ(got.damping, want.damping);
    const uint32_t kind = want.limit.kind == JointLimit::Kind::none ? LIVE_JOINT_LIMIT_NONE
                          : want.limit.kind == JointLimit::Kind::swing_twist
                              ? LIVE_JOINT_LIMIT_SWING_TWIST
                              : LIVE_JOINT_LIMIT_EULER;
    EXPECT_EQ(got.limit_kind, kind);
    EXPECT_EQ(got.twist_axis.x, want.limit.twist_axis.x);
    EXPECT_EQ(got.twist_axis.y, want.limit.twist_axis.y);
    EXPECT_EQ(got.twist_axis.z, want.limit.twist_axis.z);
    EXPECT_EQ(got.swing_max, want.limit.swing_max);
    EXPECT_EQ(got.twist_min, want.limit.twist_min);
    EXPECT_EQ(got.twist_max, want.limit.twist_max);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(got.euler_min[axis], want.limit.euler_min[axis]);
      EXPECT_EQ(got.euler_max[axis], want.limit.euler_max[axis]);
    }
    EXPECT_EQ(got.shape, static_cast<uint32_t>(want.shape));
    EXPECT_EQ(got.shape_size.x, want.shape_size.x);
    EXPECT_EQ(got.shape_size.y, want.shape_size.y);
    EXPECT_EQ(got.shape_size.z, want.shape_size.z);
    EXPECT_EQ(got.shape_center.x, want.shape_center.x);
    EXPECT_EQ(got.shape_center.y, want.shape_center.y);
    EXPECT_EQ(got.shape_center.z, want.shape_center.z);
  }
  // In the C enums' own terms, from humanoid.cpp's table: the left elbow is an XYZ Euler limit
  // of -150..0 degrees about Y; the left shoulder joint a 110 degree cone; the hips a free box.
  const uint32_t elbow = *c.skeleton->find_bone("LeftForeArm");
  live_bone_properties p{};
  ASSERT_EQ(extension_->get_bone_properties(host_, 0, elbow, &p), LIVE_OK);
  EXPECT_EQ(p.limit_kind, LIVE_JOINT_LIMIT_EULER);
  EXPECT_EQ(p.euler_order, LIVE_EULER_XYZ);
  EXPECT_NEAR(p.euler_min[1], -150 * std::numbers::pi / 180, 1e-6);
  EXPECT_NEAR(p.euler_max[1], 0.0, 1e-6);
  EXPECT_FLOAT_EQ(p.mass, 1.2f);
  EXPECT_EQ(p.shape, LIVE_SHAPE_CAPSULE);
  ASSERT_EQ(extension_->get_bone_properties(host_, 0, *c.skeleton->find_bone("LeftArm"), &p),
            LIVE_OK);
  EXPECT_EQ(p.limit_kind, LIVE_JOINT_LIMIT_SWING_TWIST);
  EXPECT_NEAR(p.swing_max, 110 * std::numbers::pi / 180, 1e-6);
  EXPECT_NEAR(p.twist_min, -90 * std::numbers::pi / 180, 1e-6);
  ASSERT_EQ(extension_->get_bone_properties(host_, 0, 0, &p), LIVE_OK);
  EXPECT_EQ(p.limit_kind, LIVE_JOINT_LIMIT_NONE);
  EXPECT_EQ(p.shape, LIVE_SHAPE_BOX);
  EXPECT_FLOAT_EQ(p.mass, 10.0f);
}

TEST_F(CharacterExtensionTest, BadBonePropertiesQueriesAreRefused) {
  start();
  live_bone_properties p{};
  p.mass = -7.0f;
  EXPECT_EQ(extension_->get_bone_properties(host_, 0, 21, &p), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->get_bone_properties(host_, 0, UINT32_MAX, &p), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->get_bone_properties(host_, 1, 0, &p), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->get_bone_properties(host_, 0, 0, nullptr), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(extension_->get_bone_properties(nullptr, 0, 0, &p), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(p.mass, -7.0f) << "a refused call wrote its output";
}

TEST_F(CharacterExtensionTest, ClipViewsShowTheLibrarysClips) {
  Scene scene = scene_without_clips();
  ASSERT_TRUE(scene.characters[0].character->library.add(wave_clip()));
  start(std::move(scene));
  EXPECT_EQ(extension_->clip_count(host_, 0), 1u);
  const Clip& clip = *character().library.find("wave");

  live_clip_view view{};
  ASSERT_EQ(extension_->get_clip(host_, 0, 0, &view), LIVE_OK);
  EXPECT_STREQ(view.name, "wave");
  EXPECT_FLOAT_EQ(view.start_time, 0.5f);
  EXPECT_FLOAT_EQ(view.end_time, 2.5f);
  EXPECT_FLOAT_EQ(view.frame_rate, 2.0f);
  ASSERT_EQ(view.track_count, 3u);
  ASSERT_NE(view.tracks, nullptr);

  const live_track_view& rotation = view.tracks[0];
  EXPECT_EQ(rotation.bone, *character().skeleton->find_bone("LeftArm"));  // by name: bone 6
  EXPECT_EQ(rotation.bone, 6u);
  EXPECT_STREQ(rotation.bone_name, "LeftArm");
  EXPECT_EQ(rotation.target, static_cast<uint32_t>(LIVE_TRACK_ROTATION));
  EXPECT_EQ(rotation.interpolation, static_cast<uint32_t>(LIVE_INTERPOLATION_LINEAR));
  EXPECT_EQ(rotation.key_count, 3u);
  EXPECT_EQ(rotation.times, clip.tracks[0].times.data());
  EXPECT_EQ(rotation.values, clip.tracks[0].values.data());
  EXPECT_FLOAT_EQ(rotation.values[5], 0.3826834f);

  const live_track_view& translation = view.tracks[1];
  EXPECT_EQ(translation.bone, LIVE_NO_BONE);  // the humanoid has no tail
  EXPECT_STREQ(translation.bone_name, "Tail");
  EXPECT_EQ(translation.target, static_cast<uint32_t>(LIVE_TRACK_TRANSLATION));
  EXPECT_EQ(translation.interpolation, static_cast<uint32_t>(LIVE_INTERPOLATION_STEP));
  EXPECT_EQ(translation.key_count, 2u);
  EXPECT_EQ(translation.times, clip.tracks[1].times.data());
  EXPECT_EQ(translation.values, clip.tracks[1].values.data());

  const live_track_view& scale = view.tracks[2];
  EXPECT_EQ(scale.bone, 6u);
  EXPECT_EQ(scale.target, static_cast<uint32_t>(LIVE_TRACK_SCALE));
  EXPECT_EQ(scale.interpolation, static_cast<uint32_t>(LIVE_INTERPOLATION_CUBIC_SPLINE));
  EXPECT_EQ(scale.key_count, 2u);
  EXPECT_EQ(scale.values, clip.tracks[2].values.data());
  EXPECT_FLOAT_EQ(scale.values[13], 2.0f);  // key 1's value, between its two tangents

  // find_clip gives the same view; repeated calls give the same pointers.
  live_clip_view found{};
  ASSERT_EQ(extension_->find_clip(host_, 0, "wave", &found), LIVE_OK);
  EXPECT_EQ(found.name, view.name);
  EXPECT_EQ(found.tracks, view.tracks);
  EXPECT_EQ(found.track_count, view.track_count);
  for (int i = 0; i < 3; ++i) {
    live_clip_view again{};
    ASSERT_EQ(extension_->get_clip(host_, 0, 0, &again), LIVE_OK);
    EXPECT_EQ(again.tracks, view.tracks);
    EXPECT_EQ(again.name, view.name);
  }
}

TEST_F(CharacterExtensionTest, BadClipQueriesAreRefused) {
  Scene scene = scene_without_clips();
  ASSERT_TRUE(scene.characters[0].character->library.add(wave_clip()));
  start(std::move(scene));
  live_clip_view view{};
  view.name = "untouched";
  EXPECT_EQ(extension_->get_clip(host_, 0, 1, &view), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->get_clip(host_, 1, 0, &view), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->get_clip(host_, 0, 0, nullptr), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(extension_->get_clip(nullptr, 0, 0, &view), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(extension_->find_clip(host_, 0, "walk", &view), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->find_clip(host_, 0, "", &view), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->find_clip(host_, 3, "wave", &view), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(extension_->find_clip(host_, 0, nullptr, &view), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(extension_->find_clip(host_, 0, "wave", nullptr), LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(view.name, "untouched");
  EXPECT_EQ(extension_->clip_count(host_, 1), 0u);
  EXPECT_EQ(extension_->clip_count(nullptr, 0), 0u);
}

TEST_F(CharacterExtensionTest, ARecordedClipAppearsAndEarlierViewsStayValid) {
  Scene scene = scene_without_clips();
  ASSERT_TRUE(scene.characters[0].character->library.add(wave_clip()));
  start(std::move(scene));
  live_clip_view before{};
  ASSERT_EQ(extension_->get_clip(host_, 0, 0, &before), LIVE_OK);
  const live_track_view* tracks_before = before.tracks;

  ASSERT_TRUE(session_->add_task(
      test::pose_task(plugins_, "raise", {"RightArm"}, 0, 2, LIVE_PRIORITY_MEDIUM, {0, 0, 40})));
  RecordSpec spec;
  spec.bones = {"RightArm", "Hips"};
  spec.start = 0.0;
  spec.end = 0.5;
  spec.clip = "raised";
  ASSERT_TRUE(session_->add_recording(spec));
  for (int frame = 0; frame < 5; ++frame)
    session_->step();
  EXPECT_EQ(extension_->clip_count(host_, 0), 1u);
  live_clip_view missing{};
  EXPECT_EQ(extension_->find_clip(host_, 0, "raised", &missing), LIVE_ERROR_NOT_FOUND);
  session_->step();  // 0.5 s: stored
  ASSERT_EQ(extension_->clip_count(host_, 0), 2u);

  live_clip_view recorded{};
  ASSERT_EQ(extension_->find_clip(host_, 0, "raised", &recorded), LIVE_OK);
  live_clip_view second{};
  ASSERT_EQ(extension_->get_clip(host_, 0, 1, &second), LIVE_OK);
  EXPECT_EQ(second.tracks, recorded.tracks);
  EXPECT_STREQ(recorded.name, "raised");
  EXPECT_FLOAT_EQ(recorded.start_time, 0.0f);
  EXPECT_FLOAT_EQ(recorded.end_time, 0.5f);
  EXPECT_FLOAT_EQ(recorded.frame_rate, 10.0f);
  ASSERT_EQ(recorded.track_count, 3u);  // Hips and RightArm rotations, the root's translation
  EXPECT_EQ(recorded.tracks[0].bone, 0u);
  EXPECT_STREQ(recorded.tracks[0].bone_name, "Hips");
  EXPECT_EQ(recorded.tracks[1].bone, *character().skeleton->find_bone("RightArm"));
  EXPECT_EQ(recorded.tracks[2].target, static_cast<uint32_t>(LIVE_TRACK_TRANSLATION));
  EXPECT_EQ(recorded.tracks[2].bone, 0u);
  EXPECT_EQ(recorded.tracks[1].key_count, 6u);
  // The arm's last key is the task's 40 degrees about Z.
  const float* last = recorded.tracks[1].values + 4 * 5;
  EXPECT_LT(test::angle_between({last[0], last[1], last[2], last[3]}, test::from_degrees(0, 0, 40)),
            1e-6);

  // The first clip's view did not move.
  live_clip_view after{};
  ASSERT_EQ(extension_->get_clip(host_, 0, 0, &after), LIVE_OK);
  EXPECT_EQ(after.tracks, tracks_before);
  EXPECT_STREQ(tracks_before[0].bone_name, "LeftArm");
  EXPECT_EQ(tracks_before[0].times, character().library.find("wave")->tracks[0].times.data());
}

}  // namespace
}  // namespace live
