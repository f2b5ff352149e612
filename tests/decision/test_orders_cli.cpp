// `live run` with orders, end to end: the README's main command (no tasks, no orders: walk to the
// red box, then grasp it), an order split in two, both languages giving the same animation,
// `live orders`, and the ways orders and scripts fail.
#include <csignal>

#include "cli_test.hpp"

namespace live::test::cli {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Help text with its line wrapping undone: every run of white space one space.
std::string unwrapped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool space = c == ' ' || c == '\n';
    if (space && !out.empty() && out.back() == ' ') continue;
    out += space ? ' ' : c;
  }
  return out;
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
  // Each part of the order as written (the unit got it so): its capital kept, its '.' not.
  EXPECT_TRUE(contains(summary, "\"Go to the chair\": walk stand")) << summary;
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

// A 120 KB order is named in a line a person can read: cut, with its length.
TEST_F(CliTest, ALongOrderIsShortenedInItsMessageWithItsLength) {
  std::string order = "walk to the ";
  while (order.size() < 120000)
    order += "very ";
  order += "red box";
  const ProcessResult result = live({"run", "--order", order, "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.stderr_text.substr(0, 600);
  const std::string first_line = result.stderr_text.substr(0, result.stderr_text.find('\n'));
  EXPECT_EQ(first_line.rfind("error: order \"walk to the very very ", 0), 0u) << first_line;
  EXPECT_TRUE(contains(first_line, "...\" (" + std::to_string(order.size()) + " bytes): "))
      << first_line;
  EXPECT_LT(first_line.size(), 400u) << first_line;
}

// The message named the order twice when the host refused a task, and cut a reason
// longer than the ABI's 512-byte error: the order once, the reason whole.
TEST_F(CliTest, ARefusedTaskNamesTheOrderOnceAndGivesTheWholeReason) {
  const std::string bone(600, 'x');
  write_file(work() / "refused.lua",
             "live.order('reach far', function(o)\n"
             "  live.task{name = 'r', mcm = 'playback', bones = {'right_arm', string.rep('x', "
             "600)}, params = {clip = 'wave'}}\nend)\n"
             "live.order('pose it', function(o)\n"
             "  live.task{mcm = 'pose', bones = 'Head', params = {order = 'zyx'}}\nend)\n");
  const ProcessResult far = live(
      {"run", "--decision", "lua", "--script", "refused.lua", "--order", "reach far", "-o", "out"});
  EXPECT_EQ(far.exit_code, 1) << far.describe();
  EXPECT_EQ(far.stderr_text,
            "error: order \"reach far\": refused.lua:2: live.task: task 'r': bones[1]: expected "
            "a bone or group of 'humanoid', found \"" +
                bone + "\"\n");
  const ProcessResult pose = live(
      {"run", "--decision", "lua", "--script", "refused.lua", "--order", "Pose it", "-o", "out"});
  EXPECT_EQ(pose.exit_code, 1) << pose.describe();
  EXPECT_EQ(pose.stderr_text,
            "error: order \"Pose it\": refused.lua:5: live.task: task 'pose'.params.order: "
            "expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, found \"zyx\"\n");
}

// --decision takes any unit a loaded plugin offers, and the help says which those are.
TEST_F(CliTest, TheDecisionHelpNamesTheLoadedUnits) {
  for (const char* command : {"run", "orders"}) {
    const ProcessResult plain = live_ok({command, "--help"});
    EXPECT_TRUE(contains(unwrapped(plain.stdout_text),
                         "any unit of the loaded plugins (here livescript or lua)"))
        << plain.stdout_text;
    const ProcessResult more =
        live_ok({command, "--help", "--plugin-path",
                 (live::test::test_plugin_dir() / "good_unit_c.so").string()});
    EXPECT_TRUE(contains(unwrapped(more.stdout_text), "(here good_unit_c, livescript or lua)"))
        << more.stdout_text;
  }
  // And a unit of such a plugin runs its orders.
  const ProcessResult nod = live_ok({"run", "-q", "--plugin-path",
                                     (live::test::test_plugin_dir() / "good_unit_c.so").string(),
                                     "--decision", "good_unit_c", "--order", "Nod", "-o", "out"});
  EXPECT_TRUE(contains(read_file(work() / "out" / "summary.txt"), "\"Nod\": nod"));
}

// The units, as `live` meets them outside the validator: each says what went wrong.
TEST_F(CliTest, ABrokenUnitIsNamedWithWhatItDid) {
  const auto plugin = [](const char* name) {
    return fs::canonical(live::test::test_plugin_dir() / (std::string(name) + ".so")).string();
  };
  // A unit that aborts in handle_order still ends the run, but names the call and the plugin.
  const std::string aborts = plugin("unit_abort_in_order");
  const ProcessResult aborted = live({"run", "--plugin-path", aborts, "--decision",
                                      "unit_abort_in_order", "--order", "Nod", "-o", "out"});
  EXPECT_EQ(aborted.exit_code, -SIGABRT) << aborted.describe();
  EXPECT_TRUE(contains(aborted.stderr_text,
                       "error: the plugin crashed with SIGABRT during handle_order of the "
                       "decision unit 'unit_abort_in_order' (order \"Nod\") (" +
                           aborts + "); `live plugin validate " + aborts + "` names the fault\n"))
      << aborted.describe();
  // create() returned NULL and said nothing: the host says so.
  const ProcessResult silent =
      live({"run", "--plugin-path", plugin("unit_create_null_silently"), "--decision",
            "unit_create_null_silently", "--order", "nod", "-o", "out"});
  EXPECT_EQ(silent.exit_code, 1) << silent.describe();
  EXPECT_EQ(silent.stderr_text,
            "error: --decision: decision unit 'unit_create_null_silently' could not be created: "
            "its factory returned NULL and gave no reason\n");
  // order_count() says 5, get_order() gives none: `live orders` says so instead of listing
  // nothing in silence.
  const ProcessResult lies = live({"orders", "--plugin-path", plugin("unit_order_count_lies"),
                                   "--decision", "unit_order_count_lies"});
  EXPECT_EQ(lies.exit_code, 0) << lies.describe();
  EXPECT_TRUE(contains(lies.stderr_text,
                       "warning: the unit_order_count_lies unit says it knows 5 orders but "
                       "get_order() gives 0; `live plugin validate` names the fault\n"))
      << lies.describe();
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
