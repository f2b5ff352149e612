// `live run` with orders, end to end: the README's main command (no tasks, no orders: walk to the
// red box, then grasp it), an order split in two, both languages giving the same animation,
// `live orders`, and the ways orders and scripts fail.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The default scene's objects (host/src/scene.cpp) and the contract's REACH (docs/orders.md).
const glm::dvec3 kRedBox(0.3, 1.0, 1.6);
const glm::dvec3 kChair(-1.2, 0.225, 1.5);
constexpr double kReach = 0.4;

double horizontal_distance(const glm::dvec3& a, const glm::dvec3& b) {
  return std::hypot(a.x - b.x, a.z - b.z);
}

TEST_F(CliTest, TheMainCommandWalksToTheRedBoxAndGraspsIt) {
  const ProcessResult result = live_ok({"run", "-o", "out"});
  EXPECT_TRUE(contains(result.stdout_text, "Orders (livescript):")) << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "\"walk to the red box\": walk stand"))
      << result.stdout_text;
  EXPECT_TRUE(contains(result.stdout_text, "\"grasp the red box\": grasp")) << result.stdout_text;
  const PoseTable poses = read_poses(work() / "out" / "poses.csv");
  // The walk stops in reach of the box: the hips REACH from it (the fade-out drifts a little).
  const long last = poses.last_frame();
  const glm::dvec3 hips = poses.at(last, "Hips").p;
  EXPECT_NEAR(horizontal_distance(hips, kRedBox), kReach, 0.06) << hips.x << " " << hips.z;
  // The hand on the box while the grasp holds it: the walk ends itself once it has arrived (its
  // KILL in the timeline), then the grasp order starts; its IK is fully in 0.5 s later and holds
  // until 2.5 s, so 1.5 s in it is at full weight.
  double walk_end = -1.0;
  const nlohmann::json timeline = read_json(work() / "out" / "timeline.json");
  for (const auto& task : timeline["tasks"])
    if (task["id"] == "walk")
      for (const auto& state : task["states"])
        if (state["state"] == "KILL") walk_end = state["from"].get<double>();
  ASSERT_GT(walk_end, 0.0) << "the walk ended";
  EXPECT_LT(walk_end, 4.0) << "the walk ended itself well before its bound";
  const long frame = static_cast<long>(std::ceil((walk_end + 1.5) * 30.0));
  const glm::dvec3 wrist = poses.at(frame, "RightHand").p;
  // The palm lies on the face that looks at the character, so the wrist is off that face by
  // about the hand's half thickness (3.5 cm), outside the box.
  const glm::dvec3 outside = glm::max(glm::abs(wrist - kRedBox) - glm::dvec3(0.1), glm::dvec3(0));
  EXPECT_GT(glm::length(outside), 0.02) << "wrist " << wrist.x << " " << wrist.y << " " << wrist.z;
  EXPECT_LT(glm::length(outside), 0.06) << "wrist " << wrist.x << " " << wrist.y << " " << wrist.z;
  // The run lasts until the grasp is over, plus 2 s.
  EXPECT_NEAR(poses.at(last, "Hips").time, walk_end + 3.0 + 2.0, 0.1);
}

TEST_F(CliTest, GoToTheChairAndSitDownEndsSeatedOnTheChair) {
  const ProcessResult result = live_ok(
      {"run", "-q", "--order", "Go to the chair and sit down.", "--duration", "6", "-o", "out"});
  const std::string summary = read_file(work() / "out" / "summary.txt");
  EXPECT_TRUE(contains(summary, "\"go to the chair\": walk stand")) << summary;
  EXPECT_TRUE(contains(summary, "\"sit down\": sit")) << summary;
  const PoseTable poses = read_poses(work() / "out" / "poses.csv");
  const glm::dvec3 hips = poses.at(poses.last_frame(), "Hips").p;
  EXPECT_LT(horizontal_distance(hips, kChair), 0.1) << hips.x << " " << hips.z;
  // The chair's seat is 0.45 m high; the hip joints sit a few centimetres above it.
  EXPECT_GT(hips.y, 0.45);
  EXPECT_LT(hips.y, 0.6);
}

TEST_F(CliTest, BothLanguagesGiveTheSameAnimation) {
  live_ok({"run", "-q", "--decision", "livescript", "--order", "walk to the red box", "--order",
           "wave", "-o", "a"});
  live_ok({"run", "-q", "--decision", "lua", "--order", "walk to the red box", "--order", "wave",
           "-o", "b"});
  const std::string a = read_file(work() / "a" / "poses.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, read_file(work() / "b" / "poses.csv"));
}

TEST_F(CliTest, OrdersListsWhatTheUnitUnderstands) {
  for (const char* unit : {"livescript", "lua"}) {
    const ProcessResult result = live_ok({"orders", "--decision", unit});
    for (const char* pattern : {"walk to <object>", "grasp <object>", "sit down", "wave"})
      EXPECT_TRUE(contains(result.stdout_text, std::string("  ") + pattern + "\n"))
          << unit << ": " << result.stdout_text;
  }
}

TEST_F(CliTest, AnOrderNoScriptKnowsFailsBeforeAnythingIsWritten) {
  const ProcessResult result = live({"run", "--order", "dance the tango", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "\"dance the tango\"")) << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, "walk to <object>")) << result.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "out"));
}

TEST_F(CliTest, ALaterOrderThatFailsKeepsTheRunSoFar) {
  const ProcessResult result = live(
      {"run", "--order", "walk to the red box", "--order", "walk to the blue box", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "blue box")) << result.stderr_text;
  // The walk that was computed is written, and the summary says what failed.
  EXPECT_GT(read_poses(work() / "out" / "poses.csv").last_frame(), 10);
  EXPECT_TRUE(contains(read_file(work() / "out" / "summary.txt"), "failed: "));
}

TEST_F(CliTest, AnUnknownDecisionUnitIsNamedWithTheOnesThereAre) {
  const ProcessResult result = live({"run", "--decision", "cobol", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "no decision unit 'cobol'")) << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, "livescript")) << result.stderr_text;
  EXPECT_TRUE(contains(result.stderr_text, "lua")) << result.stderr_text;
}

TEST_F(CliTest, AScriptWithASyntaxErrorNamesItsFileAndLine) {
  write_file(work() / "bad.lua", "live.order(\"jump\", function(o)\n  local = 3\nend)\n");
  const ProcessResult result =
      live({"run", "--decision", "lua", "--script", "bad.lua", "--order", "jump", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "bad.lua:2")) << result.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "out"));
}

TEST_F(CliTest, AnEndlessScriptIsStoppedAndNamed) {
  write_file(work() / "spin.lua", "live.order(\"spin\", function(o)\n  while true do end\nend)\n");
  const ProcessResult result =
      live({"run", "--decision", "lua", "--script", "spin.lua", "--order", "spin", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text, "spin.lua:2")) << result.stderr_text;
}

}  // namespace
}  // namespace live::test::cli
