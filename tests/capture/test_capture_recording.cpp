// Recording from a capture task through the host's live.host.recording/1: the task's bones from
// its start to its end (or between presses of a record button) become a clip of the character's
// library, which playback plays at once and the exporters save, equal to the captured motion.
#include <cmath>

#include "capture_test.hpp"
#include "live/host/clip.hpp"
#include "live/io/bvh.hpp"
#include "live/io/gltf_export.hpp"

namespace live::test::capture {
namespace {

struct Frame {
  double time;
  glm::dquat hips;
  glm::dvec3 root;
};

glm::dquat sampled_rotation(const Clip& clip, size_t track, double time) {
  const glm::vec4 q = sample_track(clip.tracks[track], static_cast<float>(time));
  return glm::dquat(q.w, q.x, q.y, q.z);
}

// A playback task "play" of `clip` on the hips.
TaskSpec play_task(const PluginRegistry& plugins, const std::string& clip, double start,
                   double end) {
  TaskSpec play;
  play.id = "play";
  play.mcm = "playback";
  play.bones = {"Hips"};
  play.start = start;
  play.end = end;
  play.params = ParamSet::defaults(*plugins.find_mcm("playback").descriptor);
  play.params.find("clip")->text = clip;
  return play;
}

TEST_F(CaptureTest, ARecordedClipPlayedBackEqualsTheCapturedMotion) {
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 4, "spacemouse_old_layout.replay");
  spec.params.find("record")->text = "take";
  spec.params.find("save")->text = "take.glb";
  add(spec);
  std::vector<Frame> captured;
  const Character& character = *session_->scene().characters[0].character;
  run_until(4.0 - 1.0 / 30.0, [&] {
    captured.push_back({session_->time(), rotation("Hips"), root()});
    EXPECT_EQ(character.library.find("take"), nullptr) << "stored before the task ended";
  });
  session_->step();  // 4 s: the task ends and the clip is stored
  ASSERT_EQ(session_->recording_count(), 1u);
  EXPECT_EQ(session_->recording_save_path(0), "take.glb");
  const Clip* clip = session_->recorded_clip(0);
  ASSERT_NE(clip, nullptr);
  EXPECT_EQ(clip, character.library.find("take"));
  // Every frame the task produced, 0 to 119/30 s: one rotation track and the root's translation.
  EXPECT_EQ(clip->bone_names, std::vector<std::string>{"Hips"});
  ASSERT_EQ(clip->tracks.size(), 2u);
  ASSERT_EQ(clip->tracks[0].key_count(), 120u);
  EXPECT_EQ(clip->tracks[1].target, TrackTarget::translation);
  for (const Frame& frame : captured) {
    EXPECT_LT(degrees_between(sampled_rotation(*clip, 0, frame.time), frame.hips), 1e-4)
        << "t = " << frame.time;
    const glm::vec4 p = sample_track(clip->tracks[1], static_cast<float>(frame.time));
    // The translation track is relative to where the character stands (the origin here).
    EXPECT_LT(glm::length(glm::dvec3(p.x, p.y, p.z) - frame.root), 1e-5) << "t = " << frame.time;
  }

  // Usable by playback at once: a playback task added now plays it from 5 s.
  add(play_task(plugins_, "take", 5, 10));
  size_t compared = 0;
  run_until(5.0 + 3.9, [&] {
    const double t = session_->time() - 5.0;
    if (t < -1e-9) return;
    const auto frame = std::min_element(captured.begin(), captured.end(), [&](auto& a, auto& b) {
      return std::fabs(a.time - t) < std::fabs(b.time - t);
    });
    ASSERT_LT(std::fabs(frame->time - t), 1e-6);
    EXPECT_LT(degrees_between(rotation("Hips"), frame->hips), 1e-3) << "t = " << t;
    ++compared;
  });
  EXPECT_EQ(compared, 118u);

  // Savable as glTF and BVH.
  const Clip* clips[] = {clip};
  auto glb = io::format_glb(character, clips);
  ASSERT_TRUE(glb) << glb.error().message;
  EXPECT_GT(glb.value().size(), 1000u);
  auto bvh = io::format_bvh(character, *clip);
  ASSERT_TRUE(bvh) << bvh.error().message;
  EXPECT_NE(bvh.value().find("Frames: 120"), std::string::npos);
}

// The same, planned as one run from the start (a task file, an order): the playback task is
// added before the clip exists, since the capture task's `record` declares it
// (LIVE_PARAM_HINT_NEW_CLIP), and finds it when it starts.
TEST_F(CaptureTest, APlaybackTaskOfTheSameRunPlaysAClipRecordedBeforeItStarts) {
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 2, "spacemouse_old_layout.replay");
  spec.params.find("record")->text = "take";
  add(spec);
  add(play_task(plugins_, "take", 3, 6));
  std::vector<Frame> captured;
  size_t compared = 0;
  run_until(4.9, [&] {
    const double t = session_->time();
    if (t < 2.0 - 1e-9) captured.push_back({t, rotation("Hips"), root()});
    if (t < 3.0 - 1e-9) return;
    const auto frame = std::min_element(captured.begin(), captured.end(), [&](auto& a, auto& b) {
      return std::fabs(a.time - (t - 3.0)) < std::fabs(b.time - (t - 3.0));
    });
    ASSERT_LT(std::fabs(frame->time - (t - 3.0)), 1e-6) << "t = " << t;
    EXPECT_LT(degrees_between(rotation("Hips"), frame->hips), 1e-3) << "t = " << t;
    ++compared;
  });
  EXPECT_EQ(compared, 58u);  // 3 s to 4.9 s: clip times 0 to 1.9 s
  // The capture did move the hips, so the comparison above compares motion.
  EXPECT_GT(degrees_between(captured.front().hips, captured.back().hips), 1.0);
}

// A playback task that would start before the recording is in the library is refused when it
// is added, with the recording task named; a clip that nothing records is refused as before.
TEST_F(CaptureTest, APlaybackTaskStartingBeforeItsRecordingEndsIsRefused) {
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 2, "spacemouse_old_layout.replay");
  spec.params.find("record")->text = "take";
  add(spec);
  TaskSpec play = play_task(plugins_, "take", 2, 6);
  auto early = session_->add_task(play);
  ASSERT_FALSE(early);
  EXPECT_EQ(early.error().where, "params.clip");
  EXPECT_EQ(early.error().message,
            "clip 'take' is recorded by task 'mouse' until 2 s; a task that plays it must start "
            "after that, found a start at 2 s");
  play.start = 3;
  play.params.find("clip")->text = "other take";
  auto unknown = session_->add_task(play);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().where, "params.clip");
  EXPECT_NE(unknown.error().message.find("found \"other take\""), std::string::npos)
      << unknown.error().message;
}

TEST_F(CaptureTest, ARecordButtonMakesOneClipPerTake) {
  // spacemouse_takes.replay: button 1 pressed at 1 s and 2 s, and at 3 s; the task ends at 4 s.
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 4, "spacemouse_takes.replay");
  spec.params.find("record")->text = "take";
  spec.params.find("record_button")->number = 0;
  add(spec);
  std::vector<Frame> captured;
  run_until(4.0, [&] { captured.push_back({session_->time(), rotation("Hips"), root()}); });
  ASSERT_EQ(session_->recording_count(), 2u);
  const Clip* first = session_->recorded_clip(0);
  const Clip* second = session_->recorded_clip(1);
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(first->name, "take");
  EXPECT_EQ(second->name, "take_2");
  // From 1 to 2 s inclusive: 31 frames; from 3 s to the task's last frame (119/30 s): 30.
  EXPECT_EQ(first->tracks[0].key_count(), 31u);
  EXPECT_EQ(second->tracks[0].key_count(), 30u);
  EXPECT_LT(degrees_between(sampled_rotation(*first, 0, 0.0), captured[30].hips), 1e-4);
  EXPECT_LT(degrees_between(sampled_rotation(*first, 0, 1.0), captured[60].hips), 1e-4);
  EXPECT_LT(degrees_between(sampled_rotation(*second, 0, 0.0), captured[90].hips), 1e-4);
  EXPECT_EQ(logged(LIVE_LOG_INFO, {"capture task 'mouse': take take begins at 1.000 s"}), 1u)
      << log_text();
  EXPECT_EQ(logged(LIVE_LOG_INFO, {"capture task 'mouse': take take ends at 2.000 s"}), 1u)
      << log_text();
}

TEST_F(CaptureTest, TheRecordingExtensionRefusesBadRequests) {
  start();
  const live_host* host = session_->host();
  const auto* recording =
      static_cast<const live_host_recording*>(host->get_extension(host, LIVE_HOST_RECORDING_ID));
  ASSERT_NE(recording, nullptr);
  const uint32_t bones[] = {0, 99};
  live_recording_request request{};
  request.bone_count = 1;
  request.bones = bones;
  request.clip = "take";
  request.start = 0;
  request.end = HUGE_VAL;
  uint32_t handle = 7;
  auto refused = [&](const live_recording_request& r) {
    live_error error{};
    EXPECT_EQ(recording->begin(host, &r, &handle, &error), LIVE_ERROR_INVALID_ARGUMENT);
    return std::string(error.message);
  };
  live_recording_request r = request;
  r.character = 3;
  EXPECT_EQ(refused(r), "the scene has no character 3");
  r = request;
  r.bone_count = 2;
  EXPECT_EQ(refused(r), "bones[1]: 99 is not a bone of 'humanoid' (it has 21)");
  r = request;
  r.clip = "walk";
  EXPECT_EQ(refused(r), "clip: character \"humanoid\" already has a clip named \"walk\"");
  r = request;
  r.save = "take.txt";
  EXPECT_EQ(refused(r), "save: expected a .glb or .bvh file name, found \"take.txt\"");
  r = request;
  r.end = -1;
  EXPECT_EQ(refused(r), "end: a recording needs 0 <= start < end");
  EXPECT_EQ(handle, 7u);

  live_error error{};
  ASSERT_EQ(recording->begin(host, &request, &handle, &error), LIVE_OK) << error.message;
  EXPECT_EQ(handle, 0u);
  bool stored = true;
  EXPECT_EQ(recording->is_stored(host, handle, &stored), LIVE_OK);
  EXPECT_FALSE(stored);
  run_until(0.5);
  EXPECT_EQ(recording->end(host, handle, session_->time(), &error), LIVE_OK);
  EXPECT_EQ(recording->end(host, handle, session_->time() + 5, &error), LIVE_OK);  // harmless
  session_->step();
  EXPECT_EQ(recording->is_stored(host, handle, &stored), LIVE_OK);
  EXPECT_TRUE(stored);
  // The frames 0 to 0.5 s: 16 keys.
  ASSERT_NE(session_->recorded_clip(0), nullptr);
  EXPECT_EQ(session_->recorded_clip(0)->tracks[0].key_count(), 16u);
  EXPECT_EQ(recording->end(host, 5, 1.0, &error), LIVE_ERROR_NOT_FOUND);
  EXPECT_STREQ(error.message, "end: there is no recording 5");
  EXPECT_EQ(recording->is_stored(host, 5, &stored), LIVE_ERROR_NOT_FOUND);
}

}  // namespace
}  // namespace live::test::capture
