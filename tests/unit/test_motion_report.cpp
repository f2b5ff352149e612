// The motion report's plumbing: the tasks it reads from a timeline (when each started and ended,
// the bones it won, its figures), timeline.json read back as it was written, and the report of
// a session whose task reported a figure.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "live/host/humanoid.hpp"
#include "live/host/motion_report.hpp"
#include "live/host/timeline.hpp"
#include "live_test.hpp"

namespace live {
namespace {

TaskTimeline timeline_task(const std::string& id, const std::string& character,
                           std::vector<StateInterval> states, double end = kOpenEnd) {
  TaskTimeline task;
  task.id = id;
  task.mcm = "pose";
  task.character = character;
  task.end = end;
  task.fade_in = 0.25;
  task.fade_out = 0.5;
  task.states = std::move(states);
  return task;
}

TEST(MotionTasks, StartEndBonesAndFiguresFromTheTimeline) {
  const auto skeleton = builtin_humanoid();
  std::vector<TaskTimeline> tasks = {
      // Started at 1 s, killed at 2 s: a KILL before the last frame (4 s) ends it.
      timeline_task("early", "ann",
                    {{LIVE_TASK_WAIT, 0, 1},
                     {LIVE_TASK_START, 1, 1.1},
                     {LIVE_TASK_RUN, 1.1, 2},
                     {LIVE_TASK_KILL, 2, 4}},
                    3.0),
      // Ended by the run's end: its KILL on the last frame is not its own.
      timeline_task("open", "ann",
                    {{LIVE_TASK_START, 0, 0.1}, {LIVE_TASK_RUN, 0.1, 4}, {LIVE_TASK_KILL, 4, 4}}),
      // Never started.
      timeline_task("late", "ann", {{LIVE_TASK_WAIT, 0, 4}, {LIVE_TASK_KILL, 4, 4}}),
      timeline_task("bobs", "bob", {{LIVE_TASK_START, 0, 0.1}})};
  tasks[0].metrics = {{"error_m", 0.01}, {"aim_error_deg", 2.0}};
  auto won = [](double from, double to, std::vector<std::string> ids) {
    WinnerInterval interval;
    interval.from = from;
    interval.to = to;
    interval.tasks = std::move(ids);
    return interval;
  };
  const BoneTimeline head{"ann", "Head", {won(0, 1, {"open"}), won(1, 2, {"open", "early"})}};
  const BoneTimeline arm{"ann", "LeftArm", {won(1, 2, {"early"})}};
  const BoneTimeline bobs_arm{"bob", "RightArm", {won(0, 4, {"early"})}};
  const BoneTimeline* bones[] = {&head, &arm, &bobs_arm};

  const std::vector<MotionTask> read = motion_tasks(tasks, bones, "ann", *skeleton, 4.0);
  ASSERT_EQ(read.size(), 3u) << "only ann's";
  const uint32_t head_bone = *skeleton->find_bone("Head");
  const uint32_t arm_bone = *skeleton->find_bone("LeftArm");
  EXPECT_EQ(read[0].id, "early");
  EXPECT_EQ(read[0].start, 1.0);
  EXPECT_EQ(read[0].end, 2.0);
  EXPECT_EQ(read[0].planned_end, 3.0);
  EXPECT_EQ(read[0].fade_in, 0.25);
  EXPECT_EQ(read[0].fade_out, 0.5);
  EXPECT_EQ(read[0].bones, (std::vector<uint32_t>{head_bone, arm_bone}));
  // Sorted by name, as a JSON object keeps them.
  EXPECT_EQ(read[0].figures, (std::vector<std::pair<std::string, double>>{{"aim_error_deg", 2.0},
                                                                          {"error_m", 0.01}}));
  EXPECT_EQ(read[1].start, 0.0);
  EXPECT_EQ(read[1].end, kOpenEnd);
  EXPECT_EQ(read[1].bones, (std::vector<uint32_t>{head_bone}));
  EXPECT_EQ(read[2].start, kOpenEnd);
  EXPECT_TRUE(read[2].bones.empty());
}

TEST(TimelineJson, ReadsBackWhatTheRecorderWrote) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Session session(default_scene(), plugins, SessionSettings{});
  TaskSpec wave =
      test::pose_task(plugins, "wave", {"RightArm"}, 0.5, 2, LIVE_PRIORITY_MEDIUM, {0, 0, 60});
  wave.fade_in = 0.25;
  wave.fade_out = 0.5;
  wave.kill_at = 1.5;
  ASSERT_TRUE(session.add_task(wave));
  ASSERT_TRUE(session.add_task(
      test::pose_task(plugins, "hold", {"Head"}, 0, kOpenEnd, LIVE_PRIORITY_LOW, {10, 0, 0})));
  const live_host* host = session.host();
  const auto* metric = static_cast<const live_host_task_metric*>(
      host->get_extension(host, LIVE_HOST_TASK_METRIC_ID));
  ASSERT_EQ(metric->set_task_metric(host, "wave", "error_m", 0.125), LIVE_OK);
  TimelineRecorder timeline(session);
  for (int frame = 0; frame < 90; ++frame) {
    session.step();
    timeline.record();
  }
  session.finish();
  timeline.finish(session.time());

  const std::string json = timeline.to_json();
  auto read = parse_timeline_json(json, "timeline.json");
  ASSERT_TRUE(read) << read.error().message;
  const TimelineFile& file = read.value();
  EXPECT_EQ(file.fps, 30.0);
  ASSERT_EQ(file.tasks.size(), 2u);
  const TaskTimeline& w = file.tasks[0];
  EXPECT_EQ(w.id, "wave");
  EXPECT_EQ(w.mcm, "pose");
  EXPECT_EQ(w.character, "humanoid");
  EXPECT_EQ(w.priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(w.start, 0.5);
  EXPECT_EQ(w.end, 2.0);
  EXPECT_EQ(w.fade_in, 0.25);
  EXPECT_EQ(w.fade_out, 0.5);
  EXPECT_EQ(w.kill_at, 1.5);
  EXPECT_EQ(w.metrics, (std::vector<std::pair<std::string, double>>{{"error_m", 0.125}}));
  EXPECT_EQ(file.tasks[1].end, kOpenEnd);
  EXPECT_EQ(file.tasks[1].kill_at, kOpenEnd);
  // The states, as the recorder kept them (the JSON leaves out empty intervals but a KILL).
  const TaskTimeline& kept = timeline.tasks()[0];
  std::vector<StateInterval> shown;
  for (const StateInterval& s : kept.states)
    if (s.to > s.from || s.state == LIVE_TASK_KILL) shown.push_back(s);
  ASSERT_EQ(w.states.size(), shown.size());
  for (size_t i = 0; i < shown.size(); ++i) {
    EXPECT_EQ(w.states[i].state, shown[i].state) << i;
    EXPECT_NEAR(w.states[i].from, shown[i].from, 1e-6) << i;
  }
  const std::vector<const BoneTimeline*> driven = timeline.driven_bones();
  ASSERT_EQ(file.bones.size(), driven.size());
  for (size_t b = 0; b < driven.size(); ++b) {
    EXPECT_EQ(file.bones[b].bone, driven[b]->bone);
    ASSERT_EQ(file.bones[b].winners.size(), driven[b]->winners.size());
    for (size_t i = 0; i < driven[b]->winners.size(); ++i)
      EXPECT_EQ(file.bones[b].winners[i].tasks, driven[b]->winners[i].tasks);
  }

  // The report of this session lists the wave's figure, and its boundaries at the kill.
  std::vector<const BoneTimeline*> bones = driven;
  const Scene scene = default_scene();
  std::vector<MotionFrames> frames(1);
  frames[0].bone_count = 21;
  frames[0].local_rotations.assign(90 * 21, kIdentityQuat);
  frames[0].world_positions.assign(90 * 21, kHumanoidRootHeight);
  auto report = make_motion_report(scene, 30.0, frames, file.tasks, bones);
  ASSERT_TRUE(report) << report.error().message;
  const auto root = nlohmann::json::parse(motion_report_json(report.value()));
  ASSERT_EQ(root["characters"].size(), 1u);
  const auto& tasks = root["characters"][0]["tasks"];
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0]["figures"]["error_m"], 0.125);
  EXPECT_TRUE(tasks[1]["figures"].empty());
  EXPECT_TRUE(motion_summary(report.value()).find("    task wave: error_m = 0.125\n") !=
              std::string::npos)
      << motion_summary(report.value());
}

TEST(TimelineJson, RefusesWhatItCannotReadWithItsPlace) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"[]", "t.json: expected an object, found an array of 0"},
      {R"({"bones": []})", "t.json: tasks: expected an array, found null"},
      {R"({"tasks": [{"id": "a"}], "bones": []})", "t.json: tasks[0]: expected the key \"mcm\""},
      {R"({"tasks": [{"id": "a", "mcm": "pose", "character": "c", "priority": "urgent"}],
           "bones": []})",
       "t.json: tasks[0].priority: expected low, medium or high, found \"urgent\""},
      {R"({"tasks": [{"id": "a", "mcm": "pose", "character": "c", "priority": "low",
                      "start": -1, "end": null, "states": []}], "bones": []})",
       "t.json: tasks[0].start: expected a number in [0, 1e+09], found -1"},
      {R"({"tasks": [{"id": "a", "mcm": "pose", "character": "c", "priority": "low",
                      "start": 0, "end": null, "states": [], "metrics": {"e": "x"}}],
           "bones": []})",
       "t.json: tasks[0].metrics.e: expected a number, found \"x\""},
      {R"({"tasks": [], "bones": [{"character": "c", "bone": "b", "winners": [{"from": 0}]}]})",
       "t.json: bones[0].winners[0]: expected the key \"to\""},
  };
  for (const auto& c : cases) {
    auto read = parse_timeline_json(c.text, "t.json");
    ASSERT_FALSE(read) << c.text;
    EXPECT_EQ(read.error().message, c.message);
  }
}

}  // namespace
}  // namespace live
