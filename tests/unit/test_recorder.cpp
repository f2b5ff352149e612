// Recording, the host service: a Session with the real pose plugin records the final pose of some
// bones into the character's library; playing the clip back gives the run's pose. Also the
// task file's `record` entries.
#include <gtest/gtest.h>

#include <memory>

#include "live/host/recorder.hpp"
#include "live/host/session.hpp"
#include "live/host/task_file.hpp"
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

struct LogLine {
  live_log_level level;
  std::string text;
};

class RecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("pose").descriptor, nullptr) << "the pose plugin was not loaded";
  }

  Session& start(Scene scene = scene_without_clips(), double fps = 30.0) {
    SessionSettings settings;
    settings.fps = fps;
    session_ = std::make_unique<Session>(std::move(scene), plugins_, settings,
                                         [this](live_log_level level, const std::string& text) {
                                           log_.push_back({level, text});
                                         });
    return *session_;
  }

  // The left arm swings from 0 to 90 degrees about Y over 0-3 s; the head holds a nod.
  void add_moving_tasks() {
    TaskSpec arm =
        test::pose_task(plugins_, "arm", {"left_arm"}, 0, 3, LIVE_PRIORITY_MEDIUM, {0, 0, 0});
    arm.params.find("keys")->numbers = {0, 0, 0, 0, 1, 10, 90, -20};
    ASSERT_TRUE(session_->add_task(arm));
    ASSERT_TRUE(session_->add_task(
        test::pose_task(plugins_, "nod", {"Head"}, 0, 3, LIVE_PRIORITY_MEDIUM, {20, 0, 5})));
  }

  // Steps until `time` (inclusive), calling `each` after every frame.
  template <class Each>
  void run_until(double time, Each&& each) {
    while (session_->frames_computed() == 0 || session_->time() + 1e-9 < time) {
      session_->step();
      each();
    }
  }
  void run_until(double time) {
    run_until(time, [] {});
  }

  const Character& character() const { return *session_->scene().characters[0].character; }
  uint32_t bone(const char* name) const {
    return *session_->scene().characters[0].skeleton->find_bone(name);
  }

  bool logged(live_log_level level, const std::string& part) const {
    for (const LogLine& line : log_)
      if (line.level == level && line.text.find(part) != std::string::npos) return true;
    return false;
  }

  PluginRegistry plugins_;
  std::vector<LogLine> log_;  // before the session, which logs while it is destroyed
  std::unique_ptr<Session> session_;
};

TEST_F(RecorderTest, RecordsTheFinalPoseOfSomeBonesIntoTheLibraryWhenItEnds) {
  start();
  add_moving_tasks();
  RecordSpec spec;
  spec.bones = {"left_arm", "Head"};
  spec.start = 0.5;
  spec.end = 1.5;
  spec.clip = "wave";
  auto added = session_->add_recording(spec);
  ASSERT_TRUE(added) << added.error().message;
  EXPECT_EQ(added.value(), 0u);
  EXPECT_EQ(session_->recording_count(), 1u);
  EXPECT_EQ(session_->recording_character(0), 0u);

  // The run's pose at every frame of the recording.
  std::vector<std::pair<double, std::vector<live_quat>>> frames;
  run_until(1.45, [&] {  // up to the frame before 1.5 s
    EXPECT_EQ(session_->recorded_clip(0), nullptr)
        << "stored before its end, t = " << session_->time();
    const double t = session_->time();
    if (t > 0.5 - 1e-9) frames.emplace_back(t, session_->scheduler(0).pose().local_rotations);
  });
  EXPECT_EQ(character().library.find("wave"), nullptr);
  session_->step();  // the frame at 1.5 s ends the recording
  ASSERT_NEAR(session_->time(), 1.5, 1e-12);
  frames.emplace_back(session_->time(), session_->scheduler(0).pose().local_rotations);
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  EXPECT_EQ(clip, character().library.find("wave"));
  EXPECT_TRUE(logged(LIVE_LOG_INFO, "recorded clip \"wave\""));

  // Bones in the skeleton's order: Head (4), then the left arm (5-8).
  EXPECT_EQ(clip->name, "wave");
  EXPECT_EQ(clip->bone_names, (std::vector<std::string>{"Head", "LeftShoulder", "LeftArm",
                                                        "LeftForeArm", "LeftHand"}));
  EXPECT_FLOAT_EQ(clip->frame_rate, 30.0f);
  ASSERT_EQ(clip->tracks.size(), 5u);  // no root: no translation track
  const size_t keys = static_cast<size_t>((1.5 - 0.5) * 30) + 1;
  ASSERT_EQ(frames.size(), keys);
  for (size_t b = 0; b < clip->tracks.size(); ++b) {
    const Track& track = clip->tracks[b];
    EXPECT_EQ(track.bone, b);
    EXPECT_EQ(track.target, TrackTarget::rotation);
    EXPECT_EQ(track.interpolation, Interpolation::linear);
    ASSERT_EQ(track.key_count(), keys);
    EXPECT_FLOAT_EQ(track.times.front(), 0.0f);
    EXPECT_NEAR(track.times.back(), 1.0f, 1e-6);
  }
  EXPECT_FLOAT_EQ(regular_frame_rate(clip->tracks[0].times), 30.0f);
  EXPECT_TRUE(clip->validate());

  // Played back at the run's frame times (from the recording's start), the clip is the pose.
  double worst = 0.0;
  for (const auto& [t, rotations] : frames) {
    for (size_t b = 0; b < clip->bone_names.size(); ++b) {
      const glm::vec4 q = sample_track(clip->tracks[b], static_cast<float>(t - 0.5));
      const live_quat played{q.x, q.y, q.z, q.w};
      worst = std::max(worst,
                       test::angle_between(played, rotations[bone(clip->bone_names[b].c_str())]));
    }
  }
  EXPECT_LT(worst, 1e-6);
  // The recording really moved: the arm turned by 30 degrees about Y over the second.
  const live_quat first = {clip->tracks[2].values[0], clip->tracks[2].values[1],
                           clip->tracks[2].values[2], clip->tracks[2].values[3]};
  const size_t last = 4 * (keys - 1);
  const live_quat end = {clip->tracks[2].values[last], clip->tracks[2].values[last + 1],
                         clip->tracks[2].values[last + 2], clip->tracks[2].values[last + 3]};
  EXPECT_GT(test::angle_between(first, end), 0.3);

  // Nothing is added again later, and the library holds it for what comes after the run.
  run_until(2.5);
  session_->finish();
  EXPECT_EQ(character().library.size(), 1u);
}

TEST_F(RecorderTest, KeysStayRegularWhenTheBoundsFallBetweenFrames) {
  // 10 Hz frames at 0.5, 0.6, ...; the recording asks for 0.52 to 1.02. Whatever frames it keeps,
  // a clip that says it was made at 10 Hz must have keys 0.1 s apart.
  start(scene_without_clips(), 10.0);
  add_moving_tasks();
  RecordSpec spec;
  spec.bones = {"LeftArm"};
  spec.start = 0.52;
  spec.end = 1.02;
  spec.clip = "between";
  ASSERT_TRUE(session_->add_recording(spec));
  run_until(2.0);
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  ASSERT_GE(clip->tracks[0].key_count(), 2u);
  EXPECT_FLOAT_EQ(clip->tracks[0].times.front(), 0.0f);
  EXPECT_FLOAT_EQ(regular_frame_rate(clip->tracks[0].times), clip->frame_rate)
      << "key times " << clip->tracks[0].times[0] << ", " << clip->tracks[0].times[1] << ", "
      << clip->tracks[0].times[2];
}

TEST_F(RecorderTest, ARecordingOfTheRootStoresItsTranslationRelativeToTheCharacter) {
  Scene scene = scene_without_clips();
  SceneCharacter& placed = scene.characters[0];
  placed.position = glm::vec3(1.0f, 0.0f, 2.0f);
  placed.rest_root_translation = placed.position + placed.character->rest_root_translation;
  start(std::move(scene));
  ASSERT_TRUE(session_->add_task(
      test::pose_task(plugins_, "lean", {"Hips"}, 0, 2, LIVE_PRIORITY_MEDIUM, {0, 15, 0})));
  RecordSpec spec;
  spec.bones = {"Spine", "Hips"};
  spec.start = 0.0;
  spec.end = 1.0;
  spec.clip = "stand";
  ASSERT_TRUE(session_->add_recording(spec));
  run_until(1.0, [&] {
    // In the world the root stands at the character's position plus its rest height.
    const glm::vec3 root = session_->scheduler(0).pose().root_translation;
    EXPECT_NEAR(root.x, 1.0f, 1e-6);
    EXPECT_NEAR(root.y, 0.95f, 1e-6);
    EXPECT_NEAR(root.z, 2.0f, 1e-6);
  });
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  EXPECT_EQ(clip->bone_names, (std::vector<std::string>{"Hips", "Spine"}));
  ASSERT_EQ(clip->tracks.size(), 3u);
  const Track& translation = clip->tracks[2];
  EXPECT_EQ(translation.target, TrackTarget::translation);
  EXPECT_EQ(translation.bone, 0u);  // Hips
  ASSERT_EQ(translation.key_count(), 31u);
  for (size_t k = 0; k < translation.key_count(); ++k) {
    EXPECT_NEAR(translation.values[3 * k + 0], 0.0f, 1e-6);
    EXPECT_NEAR(translation.values[3 * k + 1], 0.95f, 1e-6);
    EXPECT_NEAR(translation.values[3 * k + 2], 0.0f, 1e-6);
  }
  // The hips' rotation is the task's 15 degrees about Y.
  const glm::vec4 q = sample_track(clip->tracks[0], 0.5f);
  EXPECT_LT(test::angle_between({q.x, q.y, q.z, q.w}, test::from_degrees(0, 15, 0)), 1e-6);
}

TEST_F(RecorderTest, WithoutBonesEveryBoneIsRecorded) {
  start(scene_without_clips(), 10.0);
  RecordSpec spec;
  spec.start = 0.0;
  spec.end = 0.5;
  spec.clip = "everything";
  ASSERT_TRUE(session_->add_recording(spec));
  run_until(0.5);
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  EXPECT_EQ(clip->bone_names.size(), 21u);
  EXPECT_EQ(clip->tracks.size(), 22u);  // 21 rotations and the root's translation
  EXPECT_EQ(clip->tracks[0].key_count(), 6u);
  // Nothing moved: every bone is at rest (identity for the humanoid).
  for (size_t t = 0; t < 21; ++t)
    EXPECT_LT(test::angle_between({clip->tracks[t].values[0], clip->tracks[t].values[1],
                                   clip->tracks[t].values[2], clip->tracks[t].values[3]},
                                  kIdentityQuat),
              1e-7);
}

TEST_F(RecorderTest, RefusesBadRecordings) {
  Scene scene = scene_without_clips();
  Clip walk;
  walk.name = "walk";
  walk.bone_names = {"Head"};
  Track track;
  track.times = {0.0f};
  track.values = {0, 0, 0, 1};
  walk.tracks.push_back(track);
  ASSERT_TRUE(scene.characters[0].character->library.add(walk));
  start(std::move(scene));

  auto refused = [&](RecordSpec spec, const std::string& where, const std::string& part) {
    auto added = session_->add_recording(spec);
    ASSERT_FALSE(added) << "accepted; expected a refusal at " << where;
    EXPECT_EQ(added.error().where, where) << added.error().message;
    EXPECT_NE(added.error().message.find(part), std::string::npos) << added.error().message;
  };
  RecordSpec good;
  good.bones = {"Head"};
  good.start = 1;
  good.end = 2;
  good.clip = "nod";

  RecordSpec spec = good;
  spec.character = "bob";
  refused(spec, "character", "\"bob\"");
  spec = good;
  spec.bones = {"Head", "LeftArn"};
  refused(spec, "bones[1]", "\"LeftArn\"; did you mean 'LeftArm'?");
  spec = good;
  spec.clip = "walk";  // already in the library
  refused(spec, "clip", "already has a clip named \"walk\"");
  spec = good;
  spec.clip = "";
  refused(spec, "clip", "clip name");
  spec = good;
  spec.end = 1;
  refused(spec, "end", "start < end");
  spec = good;
  spec.end = 0.5;
  refused(spec, "end", "start < end");
  spec = good;
  spec.start = -1;
  refused(spec, "end", "0 <= start");

  ASSERT_TRUE(session_->add_recording(good));
  refused(good, "clip", "another recording already makes clip \"nod\"");
  EXPECT_EQ(session_->recording_count(), 1u);
}

TEST_F(RecorderTest, ARecordingTheRunEndsBeforeLogsAWarningAndStoresNothing) {
  start();
  RecordSpec spec;
  spec.bones = {"Head"};
  spec.start = 5.0;
  spec.end = 6.0;
  spec.clip = "late";
  ASSERT_TRUE(session_->add_recording(spec));
  run_until(1.0);
  session_->finish();
  EXPECT_EQ(session_->recorded_clip(0), nullptr);
  EXPECT_EQ(character().library.find("late"), nullptr);
  EXPECT_EQ(character().library.size(), 0u);
  EXPECT_TRUE(logged(LIVE_LOG_WARNING, "recording \"late\" kept no frame")) << log_.size();
}

TEST_F(RecorderTest, AnOpenEndedRecordingIsStoredWhenTheRunFinishes) {
  start(scene_without_clips(), 10.0);
  add_moving_tasks();
  RecordSpec spec;
  spec.bones = {"LeftForeArm"};
  spec.start = 0.2;
  spec.clip = "open";
  ASSERT_TRUE(std::isinf(spec.end));
  ASSERT_TRUE(session_->add_recording(spec));
  run_until(1.0);
  EXPECT_EQ(session_->recorded_clip(0), nullptr);
  session_->finish();
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  ASSERT_EQ(clip->tracks.size(), 1u);
  EXPECT_EQ(clip->tracks[0].key_count(), 9u);  // 0.2, 0.3, ..., 1.0 s
  EXPECT_NEAR(clip->end_time(), 0.8f, 1e-6);
  EXPECT_FLOAT_EQ(clip->frame_rate, 10.0f);
}

// ---------------------------------------------------------------------------------------------
// The task file's record entries

class RecordEntryTest : public RecorderTest {
 protected:
  Result<TaskFile> parse(const std::string& records) {
    return parse_task_file(R"({"tasks": [], "record": )" + records + "}", "tasks.json", plugins_);
  }
  void expect_refusal(const std::string& records, const std::string& path,
                      const std::string& part) {
    auto file = parse(records);
    ASSERT_FALSE(file) << "accepted: " << records;
    EXPECT_NE(file.error().message.find("tasks.json: " + path + ": "), std::string::npos)
        << file.error().message;
    EXPECT_NE(file.error().message.find(part), std::string::npos) << file.error().message;
    EXPECT_EQ(file.error().where, path) << file.error().message;
  }
};

TEST_F(RecordEntryTest, ReadsEveryFieldAndTheDefaults) {
  auto file = parse(R"([{"clip": "wave", "bones": ["right_arm", "Head"], "start": 1, "end": 3,
                         "character": "humanoid", "save": "out/wave.glb"},
                        {"clip": "all of it"},
                        {"clip": "b", "save": "b.bvh", "start": 0.5}])");
  ASSERT_TRUE(file) << file.error().message;
  ASSERT_EQ(file.value().records.size(), 3u);
  const TaskFile::Record& wave = file.value().records[0];
  EXPECT_EQ(wave.spec.clip, "wave");
  EXPECT_EQ(wave.spec.bones, (std::vector<std::string>{"right_arm", "Head"}));
  EXPECT_EQ(wave.spec.start, 1.0);
  EXPECT_EQ(wave.spec.end, 3.0);
  EXPECT_EQ(wave.spec.character, "humanoid");
  EXPECT_EQ(wave.save, "out/wave.glb");
  const TaskFile::Record& all = file.value().records[1];
  EXPECT_EQ(all.spec.clip, "all of it");
  EXPECT_TRUE(all.spec.bones.empty());
  EXPECT_EQ(all.spec.start, 0.0);
  EXPECT_TRUE(std::isinf(all.spec.end));
  EXPECT_EQ(all.spec.character, "");
  EXPECT_EQ(all.save, "");
  EXPECT_EQ(file.value().records[2].save, "b.bvh");
  EXPECT_EQ(file.value().records[2].spec.start, 0.5);
}

TEST_F(RecordEntryTest, RefusesEachBadField) {
  expect_refusal(R"([{"clip": "a", "start": 3, "end": 2}])", "record[0].end",
                 "expected an end after the start");
  expect_refusal(R"([{"clip": "a", "start": 3, "end": 3}])", "record[0].end",
                 "expected an end after the start");
  expect_refusal(R"([{"clip": "a", "end": -1}])", "record[0].end", "expected a number in [");
  expect_refusal(R"([{"clip": "a", "save": "wave.fbx"}])", "record[0].save",
                 "expected a .glb or .bvh file name, found \"wave.fbx\"");
  expect_refusal(R"([{"clip": "a", "save": ".glb"}])", "record[0].save", "a .glb or .bvh");
  expect_refusal(R"([{"clip": "a", "save": 3}])", "record[0].save", "expected a text");
  expect_refusal(R"([{"clip": "a", "bone": ["Head"]}])", "record[0].bone", "unknown key");
  expect_refusal(R"([{"clip": "a"}, {"bones": ["Head"]}])", "record[1]", "needs a \"clip\"");
  expect_refusal(R"([{"clip": ""}])", "record[0].clip", "expected a clip name");
  expect_refusal(R"([{"clip": 4}])", "record[0].clip", "expected a text");
  expect_refusal(R"([{"clip": "a", "bones": "Head"}])", "record[0].bones", "expected an array");
  expect_refusal(R"([{"clip": "a", "bones": ["Head", 2]}])", "record[0].bones[1]",
                 "expected a text");
  expect_refusal(R"([{"clip": "a", "start": "soon"}])", "record[0].start", "expected a number");
  expect_refusal(R"(["a"])", "record[0]", "expected an object");
  expect_refusal(R"({"clip": "a"})", "record", "expected an array");
}

TEST_F(RecordEntryTest, AddRecordsNamesTheEntryOfARefusalAndRecordsTheRest) {
  start(scene_without_clips(), 10.0);
  auto file = parse(R"([{"clip": "ok", "bones": ["Head"], "end": 1},
                        {"clip": "bad", "bones": ["Head", "Nek"]}])");
  ASSERT_TRUE(file) << file.error().message;
  auto added = add_records(*session_, file.value());
  ASSERT_FALSE(added);
  EXPECT_EQ(added.error().where, "record[1].bones[1]");
  EXPECT_NE(added.error().message.find("tasks.json: record[1].bones[1]: "), std::string::npos)
      << added.error().message;
  EXPECT_NE(added.error().message.find("\"Nek\""), std::string::npos) << added.error().message;

  auto good = parse(R"([{"clip": "first", "bones": ["legs"], "end": 0.5},
                        {"clip": "second", "start": 0.3}])");
  ASSERT_TRUE(good) << good.error().message;
  start(scene_without_clips(), 10.0);
  auto recordings = add_records(*session_, good.value());
  ASSERT_TRUE(recordings) << recordings.error().message;
  EXPECT_EQ(recordings.value(), (std::vector<size_t>{0, 1}));
  run_until(1.0);
  session_->finish();
  const Clip* first = character().library.find("first");
  const Clip* second = character().library.find("second");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(first->bone_names.size(), 8u);  // both legs
  EXPECT_EQ(first->tracks[0].key_count(), 6u);
  EXPECT_EQ(second->bone_names.size(), 21u);
  EXPECT_EQ(second->tracks[0].key_count(), 8u);  // 0.3 to 1.0 s
}

}  // namespace
}  // namespace live
