// Task files: what parses, and the one message a bad file gets (file, JSON path, expected, found).
#include <gtest/gtest.h>

#include "live/host/demo.hpp"
#include "live/host/task_file.hpp"
#include "live_test.hpp"

namespace live {
namespace {

class TaskFileTest : public ::testing::Test {
 protected:
  void SetUp() override { test::load_real_plugins(plugins_); }

  Result<TaskFile> parse(const std::string& text) {
    return parse_task_file(text, "tasks.json", plugins_);
  }
  std::string refusal(const std::string& text) {
    auto file = parse(text);
    EXPECT_FALSE(file) << "accepted: " << text;
    return file ? std::string() : file.error().message;
  }
  static std::string one_task(const std::string& fields) {
    return R"({"tasks": [{"mcm": "pose", "bones": ["Head"], )" + fields + "}]}";
  }

  PluginRegistry plugins_;
};

TEST_F(TaskFileTest, ReadsEveryField) {
  auto file = parse(R"({
    "blend_mode": "euler", "euler_order": "ZYX",
    "tasks": [{ "id": "t1", "mcm": "pose", "bones": ["RightForeArm", "legs"], "start": 2,
                "end": 30, "priority": "medium", "fade_in": 0.5, "fade_out": 1.5, "kill_at": 20,
                "character": "humanoid",
                "weight": { "shape": "keys", "keys": [[0, 1], [1, 3]] },
                "params": { "euler_deg": [30, 0, -10], "order": "YXZ",
                            "keys": [[0, 1, 2, 3], [1, 4, 5, 6]] } },
              { "mcm": "pose", "bones": "Head" }]})");
  ASSERT_TRUE(file) << file.error().message;
  EXPECT_EQ(file.value().blend_mode, BlendMode::euler);
  EXPECT_EQ(file.value().euler_order, EulerOrder::ZYX);
  ASSERT_EQ(file.value().tasks.size(), 2u);
  const TaskSpec& t = file.value().tasks[0];
  EXPECT_EQ(t.id, "t1");
  EXPECT_EQ(t.bones, (std::vector<std::string>{"RightForeArm", "legs"}));
  EXPECT_EQ(t.start, 2.0);
  EXPECT_EQ(t.end, 30.0);
  EXPECT_EQ(t.priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(t.fade_in, 0.5);
  EXPECT_EQ(t.fade_out, 1.5);
  EXPECT_EQ(t.kill_at, 20.0);
  EXPECT_EQ(t.character, "humanoid");
  EXPECT_EQ(t.weight.shape, LIVE_WEIGHT_KEYS);
  ASSERT_EQ(t.weight.keys.size(), 2u);
  EXPECT_EQ(t.params.find("euler_deg")->numbers, (std::vector<double>{30, 0, -10}));
  EXPECT_EQ(t.params.find("order")->text, "YXZ");
  EXPECT_EQ(t.params.find("keys")->numbers, (std::vector<double>{0, 1, 2, 3, 1, 4, 5, 6}));
  // Defaults: the next task's id, an open end, low priority, constant weight, the declared
  // parameter defaults in declaration order.
  const TaskSpec& d = file.value().tasks[1];
  EXPECT_EQ(d.id, "t2");
  EXPECT_TRUE(std::isinf(d.end));
  EXPECT_EQ(d.priority, LIVE_PRIORITY_LOW);
  EXPECT_EQ(d.weight.shape, LIVE_WEIGHT_CONSTANT);
  EXPECT_EQ(d.params.values().size(), 3u);
  EXPECT_EQ(d.params.values()[0].id, "euler_deg");
  EXPECT_EQ(d.params.find("order")->text, "XYZ");
}

TEST_F(TaskFileTest, EachRefusalNamesThePlaceWhatWasExpectedAndWhatWasFound) {
  EXPECT_EQ(refusal(one_task(R"("priority": "urgent")")),
            R"(tasks.json: tasks[0].priority: expected low, medium or high, found "urgent")");
  EXPECT_EQ(refusal(one_task(R"("start": 5, "end": 1)")),
            "tasks.json: tasks[0].end: expected an end after the start (5), found 1");
  EXPECT_EQ(refusal(one_task(R"("start": -1)")),
            "tasks.json: tasks[0].start: expected a number in [0, 1000000], found -1");
  EXPECT_EQ(
      refusal(one_task(R"("weight": {"shape": "triangle"})")),
      R"(tasks.json: tasks[0].weight.shape: expected constant, rise, ease_in, bell or keys, found "triangle")");
  EXPECT_EQ(refusal(one_task(R"("priorty": "low")")),
            "tasks.json: tasks[0].priorty: unknown key; expected one of id, description, mcm, "
            "character, bones, start, end, priority, weight, fade_in, fade_out, kill_at, params");
  EXPECT_EQ(refusal(one_task(R"("params": {"euler_deg": [400, 0, 0]})")),
            "tasks.json: tasks[0].params.euler_deg: the number at index 0: expected a value in "
            "[-360, 360] deg, found 400");
  EXPECT_EQ(refusal(one_task(R"("params": {"euler_deg": [1, 2]})")),
            "tasks.json: tasks[0].params.euler_deg: expected 3 numbers, found 2 numbers");
  EXPECT_EQ(refusal(one_task(R"("params": {"order": "XXY"})")),
            "tasks.json: tasks[0].params.order: expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, "
            "found \"XXY\"");
  EXPECT_EQ(refusal(one_task(R"("params": {"speed": 2})")),
            "tasks.json: tasks[0].params.speed: MCM 'pose' has no such parameter; it declares "
            "euler_deg, order, keys");
  EXPECT_EQ(refusal(one_task(R"("params": {"order": 3})")),
            "tasks.json: tasks[0].params.order: expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, "
            "found 3");
  EXPECT_EQ(refusal(one_task(R"("weight": {"shape": "bell"})")),
            "tasks.json: tasks[0].weight.shape: the shape \"bell\" is placed on the task's "
            "normalised time, so the task needs an \"end\"");
  EXPECT_EQ(
      refusal(R"({"tasks": [{"mcm": "dance", "bones": ["Head"]}]})"),
      R"(tasks.json: tasks[0].mcm: expected one of the loaded MCMs (capture, dynamics, ik, plant, locomotion, playback, pose), found "dance")");
  EXPECT_EQ(refusal(R"({"tasks": [{"id": "a", "mcm": "pose", "bones": "Head"},
                                   {"id": "a", "mcm": "pose", "bones": "Head"}]})"),
            R"(tasks.json: tasks[1].id: expected an id no other task has, found "a")");
  EXPECT_EQ(refusal(R"({"task": []})"),
            "tasks.json: task: unknown key; expected one of description, blend_mode, euler_order, "
            "tasks, record");
}

TEST_F(TaskFileTest, ANumberTooLargeForADoubleIsMalformedJsonAtItsPlace) {
  // 1e999 starts at column 26 of line 2.
  EXPECT_EQ(refusal("{\"tasks\": [\n  {\"mcm\": \"pose\", \"end\": 1e999}]}"),
            "tasks.json:2:26: malformed JSON: number overflow parsing '1e999'");
}

TEST_F(TaskFileTest, MalformedJsonGivesLineAndColumn) {
  // The second comma of line 3 is at column 20.
  const std::string message = refusal("{\n  \"tasks\": [\n    {\"mcm\": \"pose\",, }\n  ]\n}");
  EXPECT_EQ(message.rfind("tasks.json:3:20: malformed JSON: ", 0), 0u) << message;
}

TEST_F(TaskFileTest, AddingToASessionNamesTheRefusedField) {
  auto file = parse(R"({"tasks": [{"mcm": "pose", "bones": ["Head"]},
                                   {"mcm": "pose", "bones": ["Head", "Tail"]}]})");
  ASSERT_TRUE(file) << file.error().message;
  Session session(default_scene(), plugins_, SessionSettings{});
  auto added = add_tasks(session, file.value());
  ASSERT_FALSE(added);
  EXPECT_EQ(
      added.error().message,
      "tasks.json: tasks[1].bones[1]: expected a bone or group of 'humanoid', found \"Tail\"");

  auto keys = parse(one_task(R"("params": {"keys": [[0, 0, 0, 0], [0, 1, 1, 1]]}, "end": 4)"));
  ASSERT_TRUE(keys) << keys.error().message;
  Session other(default_scene(), plugins_, SessionSettings{});
  added = add_tasks(other, keys.value());
  ASSERT_FALSE(added);
  EXPECT_EQ(added.error().message,
            "tasks.json: tasks[0].params.keys: MCM 'pose' refused: the key at index 1: expected u "
            "above the previous key's 0, found 0");
}

TEST_F(TaskFileTest, TheEmbeddedDemoIsAValidTaskFile) {
  auto file = parse_task_file(embedded_demo_tasks(), kEmbeddedDemoName, plugins_);
  ASSERT_TRUE(file) << file.error().message;
  Session session(default_scene(), plugins_, SessionSettings{});
  auto added = add_tasks(session, file.value());
  ASSERT_TRUE(added) << added.error().message;
  EXPECT_GE(added.value().size(), 6u);
}

}  // namespace
}  // namespace live
