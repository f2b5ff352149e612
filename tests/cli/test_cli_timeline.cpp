// `live run --timeline`: the JSON the GUI and scripts read. Its documented shape, and the paper's
// Figure 5 exactly: every task's states and who won the bone when.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

using nlohmann::json;

struct State {
  std::string state;
  double from;
  double to;
};

struct Winners {
  double from;
  double to;
  std::vector<std::string> tasks;
};

std::vector<State> states_of(const json& task) {
  std::vector<State> states;
  for (const json& s : task["states"]) {
    states.push_back(
        {s["state"].get<std::string>(), s["from"].get<double>(), s["to"].get<double>()});
  }
  return states;
}

const json* find_by(const json& array, const char* key, const std::string& value) {
  for (const json& item : array) {
    if (item.contains(key) && item[key] == value) return &item;
  }
  return nullptr;
}

void expect_states(const json& timeline, const std::string& id,
                   const std::vector<State>& expected) {
  const json* task = find_by(timeline["tasks"], "id", id);
  ASSERT_NE(task, nullptr) << id;
  const std::vector<State> found = states_of(*task);
  ASSERT_EQ(found.size(), expected.size()) << id << ": " << (*task)["states"].dump();
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(found[i].state, expected[i].state) << id << " state " << i;
    EXPECT_DOUBLE_EQ(found[i].from, expected[i].from) << id << " " << found[i].state;
    EXPECT_DOUBLE_EQ(found[i].to, expected[i].to) << id << " " << found[i].state;
  }
}

// The documented shape, and intervals that tile the run: each task's states follow each other
// without gap from 0 to the end, each bone's winners do not overlap.
void expect_shape(const json& timeline) {
  ASSERT_TRUE(timeline.is_object());
  for (const char* key : {"fps", "duration", "blend_mode", "tasks", "bones"}) {
    ASSERT_TRUE(timeline.contains(key)) << key;
  }
  const double duration = timeline["duration"].get<double>();
  ASSERT_TRUE(timeline["tasks"].is_array());
  for (const json& task : timeline["tasks"]) {
    for (const char* key : {"id", "mcm", "priority", "start", "end", "states"}) {
      ASSERT_TRUE(task.contains(key)) << key << " in " << task.dump();
    }
    EXPECT_TRUE(task["id"].is_string());
    EXPECT_TRUE(task["mcm"].is_string());
    EXPECT_TRUE(task["priority"] == "base" || task["priority"] == "low" ||
                task["priority"] == "medium" || task["priority"] == "high");
    EXPECT_TRUE(task["start"].is_number());
    EXPECT_TRUE(task["end"].is_number() || task["end"].is_null()) << "null when open";
    ASSERT_TRUE(task["states"].is_array());
    ASSERT_FALSE(task["states"].empty());
    double previous_to = 0.0;
    for (const json& s : task["states"]) {
      ASSERT_TRUE(s.is_object());
      ASSERT_EQ(s.size(), 3u) << s.dump();
      const std::string state = s["state"].get<std::string>();
      EXPECT_TRUE(state == "WAIT" || state == "START" || state == "RUN" || state == "STANDBY" ||
                  state == "KILL")
          << state;
      EXPECT_DOUBLE_EQ(s["from"].get<double>(), previous_to) << task["id"] << " " << state;
      EXPECT_LE(s["from"].get<double>(), s["to"].get<double>());
      previous_to = s["to"].get<double>();
    }
    EXPECT_EQ(task["states"].back()["state"], "KILL") << task["id"];
    EXPECT_DOUBLE_EQ(previous_to, duration) << task["id"];
  }
  ASSERT_TRUE(timeline["bones"].is_array());
  for (const json& bone : timeline["bones"]) {
    for (const char* key : {"character", "bone", "winners"})
      ASSERT_TRUE(bone.contains(key)) << key;
    double previous_to = 0.0;
    for (const json& w : bone["winners"]) {
      EXPECT_GE(w["from"].get<double>(), previous_to) << bone["bone"];
      EXPECT_LT(w["from"].get<double>(), w["to"].get<double>()) << bone["bone"];
      ASSERT_TRUE(w["tasks"].is_array());
      EXPECT_FALSE(w["tasks"].empty());
      for (const json& id : w["tasks"]) {
        EXPECT_NE(find_by(timeline["tasks"], "id", id.get<std::string>()), nullptr) << id;
      }
      previous_to = w["to"].get<double>();
    }
  }
}

TEST_F(CliTest, TimelineOfFigure5HasItsStatesAndWinnersExactly) {
  const ProcessResult result = live_ok({"run", "-q", "--tasks", task_fixture("figure5.json"),
                                        "--timeline", "fig5.json", "-o", "out"});
  EXPECT_FALSE(fs::exists(work() / "out/timeline.json")) << "--timeline replaces it";
  const json timeline = read_json(work() / "fig5.json");
  expect_shape(timeline);
  EXPECT_EQ(timeline["fps"].get<double>(), 30.0);
  EXPECT_EQ(timeline["duration"].get<double>(), 32.0);
  EXPECT_EQ(timeline["blend_mode"], "euler");
  // The paper's three tasks, then the host's idle under them (base priority, the whole run).
  ASSERT_EQ(timeline["tasks"].size(), 4u);
  EXPECT_EQ(timeline["tasks"][3]["id"], "idle");
  EXPECT_EQ(timeline["tasks"][3]["priority"], "base");
  expect_states(timeline, "idle",
                {{"START", 0, 0.033333}, {"RUN", 0.033333, 32}, {"KILL", 32, 32}});

  const json& task2 = timeline["tasks"][1];
  EXPECT_EQ(task2["id"], "task2");
  EXPECT_EQ(task2["mcm"], "pose");
  EXPECT_EQ(task2["priority"], "medium");
  EXPECT_EQ(task2["start"].get<double>(), 10.0);
  EXPECT_EQ(task2["end"].get<double>(), 30.0);

  // START lasts one frame (1/30 s, written to the microsecond); task 1 is in STANDBY for as long
  // as the medium tasks hold its only bone; KILL lasts from the end to the end of the run.
  expect_states(timeline, "task1",
                {{"WAIT", 0, 2},
                 {"START", 2, 2.033333},
                 {"RUN", 2.033333, 10},
                 {"STANDBY", 10, 30},
                 {"KILL", 30, 32}});
  expect_states(
      timeline, "task2",
      {{"WAIT", 0, 10}, {"START", 10, 10.033333}, {"RUN", 10.033333, 30}, {"KILL", 30, 32}});
  expect_states(
      timeline, "task3",
      {{"WAIT", 0, 20}, {"START", 20, 20.033333}, {"RUN", 20.033333, 30}, {"KILL", 30, 32}});

  // The idle drives every bone; on the forearm it shows only where no task of Figure 5 does, so
  // the paper's three intervals are as they were without it.
  ASSERT_EQ(timeline["bones"].size(), static_cast<size_t>(kHumanoidBones));
  const json* found = find_by(timeline["bones"], "bone", "RightForeArm");
  ASSERT_NE(found, nullptr);
  const json& bone = *found;
  EXPECT_EQ(bone["character"], "humanoid");
  const std::vector<Winners> expected = {{0, 2, {"idle"}},
                                         {2, 10, {"task1"}},
                                         {10, 20, {"task2"}},
                                         {20, 30, {"task2", "task3"}},
                                         {30, 32, {"idle"}}};
  ASSERT_EQ(bone["winners"].size(), expected.size()) << bone["winners"].dump();
  for (size_t i = 0; i < expected.size(); ++i) {
    const json& w = bone["winners"][i];
    EXPECT_DOUBLE_EQ(w["from"].get<double>(), expected[i].from) << i;
    EXPECT_DOUBLE_EQ(w["to"].get<double>(), expected[i].to) << i;
    EXPECT_EQ(w["tasks"].get<std::vector<std::string>>(), expected[i].tasks) << i;
  }
}

TEST_F(CliTest, TimelineOfTheDemoHasTheDocumentedShape) {
  live_ok({"run", "--tasks", "builtin:demo", "-q", "--timeline", "demo.json"});
  const json timeline = read_json(work() / "demo.json");
  expect_shape(timeline);
  ASSERT_EQ(timeline["tasks"].size(), 9u) << "the demo's eight tasks and the host's idle";
  // The open-ended lean has no end; it waits in STANDBY while the high-priority bow holds the
  // spine, and comes back to RUN.
  const json* lean = find_by(timeline["tasks"], "id", "lean");
  ASSERT_NE(lean, nullptr);
  EXPECT_TRUE((*lean)["end"].is_null());
  std::vector<std::string> sequence;
  for (const State& s : states_of(*lean))
    sequence.push_back(s.state);
  EXPECT_EQ(sequence, (std::vector<std::string>{"START", "RUN", "STANDBY", "RUN", "KILL"}));
  const json* spine = find_by(timeline["bones"], "bone", "Spine");
  ASSERT_NE(spine, nullptr);
  std::vector<std::vector<std::string>> winners;
  for (const json& w : (*spine)["winners"])
    winners.push_back(w["tasks"]);
  // Under the lean's fade-in, its first second, the idle shows through.
  EXPECT_EQ(winners, (std::vector<std::vector<std::string>>{{"idle"},
                                                            {"lean", "idle"},
                                                            {"lean"},
                                                            {"lean", "bow"},
                                                            {"bow"},
                                                            {"lean", "bow"},
                                                            {"lean"}}));
}

// A base task (the lowest priority) is a task like any other in timeline.json, and has its own
// lane, below low, in timeline.svg.
TEST_F(CliTest, TimelineShowsABaseTaskWithItsPriorityAndItsOwnLane) {
  // Without the host's idle, another base task on every bone, which would average with it.
  write_file(work() / "base.json", R"({"idle": false, "tasks": [
      {"id": "stance", "mcm": "pose", "bones": "all", "end": 4, "priority": "base",
       "params": {"euler_deg": [0, 0, 10]}},
      {"id": "look", "mcm": "pose", "bones": "Head", "start": 1, "end": 3,
       "params": {"euler_deg": [0, 30, 0]}}]})");
  live_ok({"run", "-q", "--tasks", "base.json", "-o", "out"});
  const json timeline = read_json(work() / "out/timeline.json");
  expect_shape(timeline);
  const json* stance = find_by(timeline["tasks"], "id", "stance");
  ASSERT_NE(stance, nullptr);
  EXPECT_EQ((*stance)["priority"], "base");
  // The head is the low task's while it runs, the base's around it.
  const json* head = find_by(timeline["bones"], "bone", "Head");
  ASSERT_NE(head, nullptr);
  std::vector<std::vector<std::string>> winners;
  for (const json& w : (*head)["winners"])
    winners.push_back(w["tasks"]);
  EXPECT_EQ(winners, (std::vector<std::vector<std::string>>{{"stance"}, {"look"}, {"stance"}}));
  const std::string svg = read_file(work() / "out/timeline.svg");
  const size_t low = svg.find(">priority low<");
  const size_t base = svg.find(">priority base<");
  ASSERT_NE(low, std::string::npos);
  ASSERT_NE(base, std::string::npos);
  EXPECT_GT(base, low) << "the base lane comes below the low one";
}

}  // namespace
}  // namespace live::test::cli
