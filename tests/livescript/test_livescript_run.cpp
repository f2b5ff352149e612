// Running livescript orders on a scene given as data: the shipped library's orders give the
// contract's tasks (docs/orders.md), field by field, with the formulas computed here; the
// language's arithmetic, texts, conditions, tasks and kills; and run-time errors reported at the
// script line that asked.
#include <cmath>
#include <string>

#include "livescript_test.hpp"

namespace live::livescript::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct OrderRun {
  Outcome outcome = Outcome::no_match;
  SceneData scene;
};

OrderRun run(const std::string& source, const std::string& order, SceneData scene = round_scene()) {
  Library library;
  Diagnostics diagnostics;
  EXPECT_TRUE(library.load("t.live", source, diagnostics))
      << (diagnostics.all.empty() ? "" : diagnostics.all[0].text());
  OrderRun result;
  result.scene = std::move(scene);
  result.outcome = library.handle(order, result.scene);
  return result;
}

OrderRun run_library(const std::string& order, SceneData scene = round_scene()) {
  Library library;
  Diagnostics diagnostics;
  EXPECT_TRUE(library.load("orders.live", order_library(), diagnostics));
  OrderRun result;
  result.scene = std::move(scene);
  result.outcome = library.handle(order, result.scene);
  return result;
}

// The line of orders.live holding `line_part`, and the column of `token` in it.
std::pair<uint32_t, uint32_t> library_place(const std::string& line_part,
                                            const std::string& token) {
  const std::string text = order_library();
  uint32_t line = 1;
  for (size_t begin = 0; begin < text.size(); ++line) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string content = text.substr(begin, end - begin);
    if (content.find(line_part) != std::string::npos) {
      const size_t column = content.find(token);
      EXPECT_NE(column, std::string::npos) << token << " in " << content;
      return {line, static_cast<uint32_t>(column + 1)};
    }
    begin = end + 1;
  }
  ADD_FAILURE() << "no line of orders.live holds " << line_part;
  return {0, 0};
}

void expect_diagnostic(const Diagnostic& d, live_log_level level, std::pair<uint32_t, uint32_t> at,
                       const std::string& message, const std::string& file = "orders.live") {
  EXPECT_EQ(d.level, level);
  EXPECT_EQ(d.file, file);
  EXPECT_EQ(d.line, at.first);
  EXPECT_EQ(d.column, at.second);
  EXPECT_EQ(d.message, message);
}

void expect_text(const TaskRequest& task, const std::string& id, const std::string& text) {
  const ParamValue* param = find_param(task, id);
  ASSERT_NE(param, nullptr) << id;
  EXPECT_EQ(param->type, LIVE_PARAM_STRING) << id;
  EXPECT_EQ(param->text, text) << id;
}
void expect_number(const TaskRequest& task, const std::string& id, double number) {
  const ParamValue* param = find_param(task, id);
  ASSERT_NE(param, nullptr) << id;
  EXPECT_EQ(param->type, LIVE_PARAM_FLOAT) << id;
  EXPECT_EQ(param->number, number) << id;
}
void expect_bool(const TaskRequest& task, const std::string& id, bool value) {
  const ParamValue* param = find_param(task, id);
  ASSERT_NE(param, nullptr) << id;
  EXPECT_EQ(param->type, LIVE_PARAM_BOOL) << id;
  EXPECT_EQ(param->number, value ? 1.0 : 0.0) << id;
}
void expect_names(const TaskRequest& task, const std::string& id,
                  const std::vector<std::string>& names) {
  const ParamValue* param = find_param(task, id);
  ASSERT_NE(param, nullptr) << id;
  EXPECT_EQ(param->type, LIVE_PARAM_STRING_LIST) << id;
  EXPECT_EQ(param->texts, names) << id;
}

// The defaults docs/orders.md gives every task unless said otherwise.
void expect_defaults_but(const TaskRequest& task) {
  EXPECT_EQ(task.character, "");
  EXPECT_EQ(task.weight_shape, LIVE_WEIGHT_CONSTANT);
  EXPECT_EQ(task.weight_value, 1.0);
  EXPECT_TRUE(task.weight_keys.empty());
}

// ---- the order library

TEST(LivescriptOrders, WalkToAnObjectWalksWithLocomotionOverAStand) {
  for (const char* order : {"walk to the red box", "walk to red box", "go to the red box",
                            "  Walk to the  Red Box. "}) {
    SCOPED_TRACE(order);
    const OrderRun result = run_library(order);
    ASSERT_EQ(result.outcome, Outcome::done);
    EXPECT_TRUE(result.scene.diagnostics.empty());
    ASSERT_EQ(result.scene.tasks.size(), 3u);
    // docs/orders.md, in its order: the character at (1, 0, 2), the box at (3, 0.25, 6), the
    // walk clip 1.2 s long moving (0.3, 0, 1.2).
    const double dx = 3.0 - 1.0, dz = 6.0 - 2.0;
    const double distance = std::sqrt(dx * dx + dz * dz);
    const double speed = std::sqrt(0.3 * 0.3 + 1.2 * 1.2) / 1.2;
    const double walk_bound = 6 + 2 * distance / speed;
    const TaskRequest& walk = result.scene.tasks[0];
    expect_defaults_but(walk);
    EXPECT_EQ(walk.name, "walk");
    EXPECT_EQ(walk.mcm, "locomotion");
    EXPECT_EQ(walk.bones, (std::vector<std::string>{"all"}));
    EXPECT_EQ(walk.start, 0.0);
    EXPECT_EQ(walk.end, walk_bound);
    // 6 + 2 sqrt(20) / (sqrt(1.53) / 1.2) by hand
    EXPECT_NEAR(walk.end, 14.6772, 1e-4);
    EXPECT_EQ(walk.after, "");
    EXPECT_EQ(walk.priority, LIVE_PRIORITY_MEDIUM);
    EXPECT_EQ(walk.fade_in, 0.0);
    EXPECT_EQ(walk.fade_out, 0.3);
    EXPECT_EQ(walk.params.size(), 2u);
    expect_text(walk, "goal_object", "red box");
    expect_number(walk, "stop_distance", 0.4);

    const TaskRequest& stand = result.scene.tasks[1];
    expect_defaults_but(stand);
    EXPECT_EQ(stand.name, "stand");
    EXPECT_EQ(stand.mcm, "playback");
    EXPECT_EQ(stand.bones, (std::vector<std::string>{"legs", "upper_body"}));
    EXPECT_EQ(stand.after, "");
    EXPECT_EQ(stand.start, 0.0);
    EXPECT_EQ(stand.end, HUGE_VAL);
    EXPECT_EQ(stand.priority, LIVE_PRIORITY_LOW);
    EXPECT_EQ(stand.fade_in, 0.0);
    EXPECT_EQ(stand.fade_out, 0.0);
    EXPECT_EQ(stand.params.size(), 1u);
    expect_text(stand, "clip", "stand");

    // Over both, the feet held where they land, open-ended like the stand.
    const TaskRequest& plant = result.scene.tasks[2];
    expect_defaults_but(plant);
    EXPECT_EQ(plant.name, "plant");
    EXPECT_EQ(plant.mcm, "plant");
    EXPECT_EQ(plant.bones, (std::vector<std::string>{"legs"}));
    EXPECT_EQ(plant.start, 0.0);
    EXPECT_EQ(plant.end, HUGE_VAL);
    EXPECT_EQ(plant.priority, LIVE_PRIORITY_HIGH);
    EXPECT_EQ(plant.fade_in, 0.0);
    EXPECT_EQ(plant.fade_out, 0.0);
    EXPECT_TRUE(plant.params.empty());
  }
}

TEST(LivescriptOrders, WalkComputesTheContractsFormulasInTheirOrderBitForBit) {
  // Numbers whose last bits depend on the order of the operations.
  SceneData scene = round_scene();
  scene.character->position = {0.1, 0, 0.7};
  scene.objects[1].position = {2.3, 0.25, -4.9};
  scene.clips[0] = {"walk", 1.0333333333333334, {0.0123, 0.01, 1.4567}};
  const OrderRun result = run_library("walk to the red box", scene);
  ASSERT_EQ(result.scene.tasks.size(), 3u);
  const double dx = 2.3 - 0.1;
  const double dz = -4.9 - 0.7;
  const double distance = std::sqrt(dx * dx + dz * dz);
  const double speed = std::sqrt(0.0123 * 0.0123 + 1.4567 * 1.4567) / 1.0333333333333334;
  EXPECT_EQ(result.scene.tasks[0].end, 6 + 2 * distance / speed);
}

TEST(LivescriptOrders, WalkWithinReachSaysSoAndMakesNoTask) {
  SceneData scene = round_scene();
  scene.character->position = {3, 0, 5.7};  // 0.3 m from the box's centre: within 0.4
  const OrderRun result = run_library("walk to the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::done);
  EXPECT_TRUE(result.scene.tasks.empty());
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_INFO,
                    library_place("info \"already within reach", "info"),
                    "already within reach of red box");
}

TEST(LivescriptOrders, GraspPutsThePalmOnTheSurfaceWithIk) {
  const OrderRun result = run_library("grasp the red box");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  const TaskRequest& grasp = result.scene.tasks[0];
  expect_defaults_but(grasp);
  EXPECT_EQ(grasp.name, "grasp");
  EXPECT_EQ(grasp.mcm, "ik");
  EXPECT_EQ(grasp.bones, (std::vector<std::string>{"spine", "right_arm"}));
  EXPECT_EQ(grasp.start, 0.0);
  EXPECT_EQ(grasp.end, 3.0);
  EXPECT_EQ(grasp.priority, LIVE_PRIORITY_HIGH);
  EXPECT_EQ(grasp.fade_in, 0.5);
  EXPECT_EQ(grasp.fade_out, 0.5);
  EXPECT_EQ(grasp.params.size(), 6u);
  expect_names(grasp, "chain", {"Spine", "RightHand"});
  expect_text(grasp, "goal_object", "red box");
  expect_text(grasp, "contact", "surface");
  const ParamValue* palm = find_param(grasp, "effector_offset");
  ASSERT_NE(palm, nullptr);
  EXPECT_EQ(palm->type, LIVE_PARAM_FLOAT_ARRAY);
  EXPECT_EQ(palm->numbers, (std::vector<double>{-0.085, 0, 0}));
  const ParamValue* weights = find_param(grasp, "joint_weights");
  ASSERT_NE(weights, nullptr);
  EXPECT_EQ(weights->numbers, (std::vector<double>{0.1, 0.2, 0.5, 1, 1, 1}));
  expect_number(grasp, "threshold", 0.005);
}

TEST(LivescriptOrders, LookAtAimsTheHeadWithIk) {
  const OrderRun result = run_library("look at the chair");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  const TaskRequest& look = result.scene.tasks[0];
  expect_defaults_but(look);
  EXPECT_EQ(look.name, "look");
  EXPECT_EQ(look.mcm, "ik");
  EXPECT_EQ(look.bones, (std::vector<std::string>{"Chest", "head"}));
  EXPECT_EQ(look.start, 0.0);
  EXPECT_EQ(look.end, 3.0);
  EXPECT_EQ(look.priority, LIVE_PRIORITY_HIGH);
  EXPECT_EQ(look.fade_in, 0.5);
  EXPECT_EQ(look.fade_out, 0.5);
  EXPECT_EQ(look.params.size(), 5u);
  expect_names(look, "chain", {"Chest", "Head"});
  expect_text(look, "goal_object", "chair");
  const ParamValue* axis = find_param(look, "aim_axis");
  ASSERT_NE(axis, nullptr);
  EXPECT_EQ(axis->numbers, (std::vector<double>{0, 0, 1}));
  const ParamValue* offset = find_param(look, "effector_offset");
  ASSERT_NE(offset, nullptr);
  EXPECT_EQ(offset->type, LIVE_PARAM_FLOAT_ARRAY);
  EXPECT_EQ(offset->numbers, (std::vector<double>{0, 0.1, 0.05}));
  const ParamValue* weights = find_param(look, "joint_weights");
  ASSERT_NE(weights, nullptr);
  EXPECT_EQ(weights->numbers, (std::vector<double>{0.2, 0.5, 1}));
}

TEST(LivescriptOrders, SitDownSitsOnTheChairTravellingTowardsIt) {
  const OrderRun result = run_library("sit down");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  const TaskRequest& sit = result.scene.tasks[0];
  expect_defaults_but(sit);
  EXPECT_EQ(sit.name, "sit");
  EXPECT_EQ(sit.mcm, "playback");
  EXPECT_EQ(sit.bones, std::vector<std::string>{"all"});
  EXPECT_EQ(sit.start, 0.0);
  EXPECT_EQ(sit.end, HUGE_VAL);
  EXPECT_EQ(sit.priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(sit.fade_in, 0.0);
  EXPECT_EQ(sit.fade_out, 0.0);
  EXPECT_EQ(sit.params.size(), 4u);
  expect_text(sit, "clip", "sit");
  expect_number(sit, "init_time", 0.6);
  expect_bool(sit, "root_motion", true);
  // The character at (1, 0, 2), the chair at (-1, 0.45, 0.5): it travels (backwards) towards the
  // chair, atan2(-2, -1.5), -126.87 degrees (a 3-4-5 triangle).
  expect_number(sit, "heading_deg", std::atan2(-2.0, -1.5) * (180.0 / kPi));
  EXPECT_NEAR(find_param(sit, "heading_deg")->number, -126.869897646, 1e-9);
}

TEST(LivescriptOrders, SitOnAnObjectSitsOnThatOne) {
  const OrderRun result = run_library("sit on the red box");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  // From the character at (1, 0, 2) to the box at (3, 0.25, 6): (2, 4).
  expect_number(result.scene.tasks[0], "heading_deg", std::atan2(2.0, 4.0) * (180.0 / kPi));
  EXPECT_NEAR(find_param(result.scene.tasks[0], "heading_deg")->number, 26.565051177, 1e-9);
}

TEST(LivescriptOrders, WaveWavesTheRightArm) {
  const OrderRun result = run_library("wave");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  const TaskRequest& wave = result.scene.tasks[0];
  expect_defaults_but(wave);
  EXPECT_EQ(wave.name, "wave");
  EXPECT_EQ(wave.mcm, "playback");
  EXPECT_EQ(wave.bones, std::vector<std::string>{"right_arm"});
  EXPECT_EQ(wave.start, 0.0);
  EXPECT_EQ(wave.end, 3.6);
  EXPECT_EQ(wave.priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(wave.fade_in, 0.0);
  EXPECT_EQ(wave.fade_out, 0.4);
  EXPECT_EQ(wave.params.size(), 3u);
  expect_text(wave, "clip", "wave");
  expect_bool(wave, "cyclic", true);
  expect_number(wave, "init_time", 0.4);
}

// An unknown object is the order's fault: no script place, the scene's objects instead, and the
// closest one when there is one.
TEST(LivescriptOrders, AnUnknownObjectIsAnErrorNamingItWithTheScenesObjects) {
  const OrderRun result = run_library("walk to the teapot");
  EXPECT_EQ(result.outcome, Outcome::failed);
  EXPECT_TRUE(result.scene.tasks.empty());
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR, {0, 0},
                    "expected an object of the scene (stand, red box, chair), found \"teapot\"",
                    "");
}

TEST(LivescriptOrders, AMisspeltObjectIsAnsweredWithTheClosestName) {
  for (const auto& [order, closest] : {std::pair{"walk to the red bx", "red box"},
                                       {"grasp the box", "red box"},
                                       {"look at the Chiar", "chair"}}) {
    const OrderRun result = run_library(order);
    EXPECT_EQ(result.outcome, Outcome::failed) << order;
    ASSERT_EQ(result.scene.diagnostics.size(), 1u) << order;
    const std::string& message = result.scene.diagnostics[0].message;
    EXPECT_EQ(message.substr(message.find(": did you mean")),
              std::string(": did you mean \"") + closest + "\"?")
        << message;
    EXPECT_EQ(message.rfind("expected an object of the scene (stand, red box, chair), found ", 0),
              0u)
        << message;
  }
}

TEST(LivescriptOrders, TwoOrdersJoinedByAndAreLeftToTheHostToSplit) {
  for (const char* order : {"go to the chair and sit down", "walk to the red box, then wave"}) {
    const OrderRun result = run_library(order);
    EXPECT_EQ(result.outcome, Outcome::no_match) << order;
    EXPECT_TRUE(result.scene.diagnostics.empty()) << order;
    EXPECT_TRUE(result.scene.tasks.empty()) << order;
  }
}

TEST(LivescriptOrders, AnObjectWhoseNameHoldsAndIsStillFound) {
  SceneData scene = round_scene();
  scene.objects.push_back({"salt and pepper", {1, 1, 3}, {0.1, 0.1, 0.1}, "box"});
  const OrderRun result = run_library("look at the salt and pepper", scene);
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  expect_text(result.scene.tasks[0], "goal_object", "salt and pepper");
}

TEST(LivescriptOrders, AnOrderNoPatternMatchesIsNoMatch) {
  for (const char* order : {"dance", "", "walk to", "wave wave", "sit"}) {
    const OrderRun result = run_library(order);
    EXPECT_EQ(result.outcome, Outcome::no_match) << order;
    EXPECT_TRUE(result.scene.diagnostics.empty()) << order;
  }
}

TEST(LivescriptOrders, SitDownWithoutAChairIsAnErrorNamingIt) {
  SceneData scene = round_scene();
  scene.objects.pop_back();
  const OrderRun result = run_library("sit down", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR, {0, 0},
                    "expected an object of the scene (stand, red box), found \"chair\"", "");
}

TEST(LivescriptOrders, AMissingClipIsAnErrorAtTheLineThatAsksForIt) {
  SceneData scene = round_scene();
  scene.clips.erase(scene.clips.begin());  // no walk
  const OrderRun result = run_library("walk to the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  EXPECT_TRUE(result.scene.tasks.empty());
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR,
                    library_place("let d = clip(", "\"walk\""),
                    "expected a clip of the first character's library, found \"walk\"");
}

TEST(LivescriptOrders, ASceneWithoutACharacterIsAnErrorAtItsFirstUse) {
  SceneData scene = round_scene();
  scene.character.reset();
  const OrderRun result = run_library("walk to the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR,
                    library_place("let dx =", "character"),
                    "expected a character in the scene, found none");
}

TEST(LivescriptOrders, AWalkClipThatDoesNotMoveIsADivisionByZeroAtItsLine) {
  SceneData scene = round_scene();
  scene.clips[0].root_displacement = {0, 0, 0};  // speed 0
  const OrderRun result = run_library("walk to the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR,
                    library_place("let walk_bound =", "/"),
                    "expected a divisor other than 0 after '/', found 0 (division by zero)");
}

TEST(LivescriptOrders, ATaskTheHostRefusesIsAnErrorAtItsLine) {
  SceneData scene = round_scene();
  scene.judge = [](const TaskRequest& task) -> std::optional<Refusal> {
    if (task.name == "stand") return Refusal{"bones[0]: no bone or group 'legs'", ""};
    return std::nullopt;
  };
  const OrderRun result = run_library("walk to the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.tasks.size(), 1u);  // the walk, which the host will take back
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR,
                    library_place("task stand:", "task"),
                    "the host refused the task \"stand\": bones[0]: no bone or group 'legs'");
}

TEST(LivescriptOrders, ARefusalNamingAParameterPointsAtIt) {
  SceneData scene = round_scene();
  scene.judge = [](const TaskRequest&) -> std::optional<Refusal> {
    return Refusal{"expected \"point\" or \"surface\", found \"surface\"", "contact"};
  };
  const OrderRun result = run_library("grasp the red box", scene);
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  expect_diagnostic(result.scene.diagnostics[0], LIVE_LOG_ERROR,
                    library_place("contact \"surface\"", "contact"),
                    "the host refused the task \"grasp\": expected \"point\" or \"surface\", "
                    "found \"surface\"");
}

TEST(LivescriptOrders, RunningAnOrderTwiceGivesTheSameTasks) {
  Library library;
  Diagnostics diagnostics;
  ASSERT_TRUE(library.load("orders.live", order_library(), diagnostics));
  SceneData first = round_scene(), second = round_scene();
  ASSERT_EQ(library.handle("walk to the chair", first), Outcome::done);
  ASSERT_EQ(library.handle("walk to the chair", second), Outcome::done);
  ASSERT_EQ(first.tasks.size(), 3u);
  ASSERT_EQ(second.tasks.size(), 3u);
  EXPECT_EQ(first.tasks[0].end, second.tasks[0].end);
  EXPECT_EQ(first.tasks[1].after, second.tasks[1].after);
  EXPECT_EQ(first.tasks[2].name, second.tasks[2].name);
}

// ---- the language

// The messages an order says, in order.
std::vector<std::string> messages(const OrderRun& result) {
  std::vector<std::string> out;
  for (const Diagnostic& d : result.scene.diagnostics)
    out.push_back(d.message);
  return out;
}

TEST(LivescriptLanguage, ArithmeticFollowsThePrecedenceOfMathematics) {
  const OrderRun result =
      run("order \"go\"\n"
          "  info 1 + 2 * 3 - -4 / 2\n"  // 1 + 6 + 2
          "  info (1 + 2) * 3\n"
          "  info 2 * -3\n"
          "  info 10 / 4 / 5\n"  // left to right: 0.5
          "  info 7 - 2 - 1\n"
          "  info 1.5e3 + 2E-1\n"
          "end\n",
          "go");
  EXPECT_EQ(result.outcome, Outcome::done);
  EXPECT_EQ(messages(result), (std::vector<std::string>{"9", "9", "-6", "0.5", "4", "1500.2"}));
}

TEST(LivescriptLanguage, TextsJoinWithTextsNumbersAndTruthValues) {
  const OrderRun result =
      run("order \"go\"\n"
          "  info \"a\" + \"b\"\n"
          "  info \"x = \" + (0.1 + 0.2)\n"  // nine significant digits
          "  info 1 / 3 + \" s\"\n"
          "  info \"ok: \" + (1 < 2)\n"
          "  info \"say \\\"hi\\\"\\tnow\"\n"
          "  warn \"careful\"\n"
          "end\n",
          "go");
  EXPECT_EQ(messages(result), (std::vector<std::string>{"ab", "x = 0.3", "0.333333333 s",
                                                        "ok: true", "say \"hi\"\tnow", "careful"}));
  EXPECT_EQ(result.scene.diagnostics[0].level, LIVE_LOG_INFO);
  EXPECT_EQ(result.scene.diagnostics[5].level, LIVE_LOG_WARNING);
  EXPECT_EQ(result.scene.diagnostics[5].line, 7u);
  EXPECT_EQ(result.scene.diagnostics[5].column, 3u);
}

TEST(LivescriptLanguage, FunctionsComputeWhatTheirNamesSay) {
  const OrderRun result =
      run("order \"go\"\n"
          "  info sqrt(16)\n"
          "  info atan2(1, 1)\n"  // degrees
          "  info atan2(0, -1)\n"
          "  info min(3, 1, 2) + max(3, 1, 2)\n"
          "  info abs(-2.5)\n"
          "  info sin(30) + cos(60)\n"  // degrees: 0.5 + 0.5
          "end\n",
          "go");
  EXPECT_EQ(messages(result), (std::vector<std::string>{"4", "45", "180", "4", "2.5", "1"}));
}

TEST(LivescriptLanguage, TheSceneIsReadThroughItsFields) {
  const OrderRun result =
      run("order \"look at <object>\"\n"
          "  info object.name + \" \" + object.shape + \" \" + object.size.y + \" \" + "
          "object.position.z\n"
          "  let c = character\n"
          "  info c.name + \" \" + c.position.x + \" \" + c.heading + \" \" + c.root_height\n"
          "  let w = clip(\"walk\")\n"
          "  info w.name + \" \" + w.duration + \" \" + w.root_displacement.z\n"
          "  info object(\"chair\").position.x\n"
          "  info [4, 5, 6].y\n"
          "end\n",
          "look at the red box");
  EXPECT_EQ(result.outcome, Outcome::done);
  // round_scene(): the box 0.5 m high at z 6; the character at x 1, heading 0, root 0.95 m; the
  // walk 1.2 s long moving 1.2 m in z; the chair at x -1.
  EXPECT_EQ(messages(result), (std::vector<std::string>{"red box box 0.5 6", "humanoid 1 0 0.95",
                                                        "walk 1.2 1.2", "-1", "5"}));
}

TEST(LivescriptLanguage, ConditionsChooseTheirBranch) {
  const std::string source =
      "const LIMIT = 2\n"
      "order \"check\"\n"
      "  let d = object(\"red box\").position.z\n"
      "  if d > LIMIT * 4\n"
      "    info \"far\"\n"
      "  else if d > LIMIT and not (d == 5)\n"
      "    info \"middle\"\n"
      "  else if d == 5\n"
      "    info \"five\"\n"
      "  else\n"
      "    info \"near\"\n"
      "  end\n"
      // `and` and `or` do not look further once they know: no division by zero.
      "  if false and 1 / 0 > 0\n"
      "    info \"never\"\n"
      "  end\n"
      "  if true or 1 / 0 > 0\n"
      "    info \"short\"\n"
      "  end\n"
      "  if \"a\" != \"b\" and true == true\n"
      "    info \"texts differ\"\n"
      "  end\n"
      "end\n";
  for (const auto& [z, said] : std::vector<std::pair<double, std::string>>{
           {9, "far"}, {6, "middle"}, {5, "five"}, {1, "near"}}) {
    SceneData scene = round_scene();
    scene.objects[1].position.z = z;
    const OrderRun result = run(source, "check", scene);
    EXPECT_EQ(result.outcome, Outcome::done);
    EXPECT_EQ(messages(result), (std::vector<std::string>{said, "short", "texts differ"})) << z;
  }
}

TEST(LivescriptLanguage, StopEndsTheOrderAndErrorFailsIt) {
  const OrderRun stopped =
      run("order \"go\"\n  info \"one\"\n  if true\n    stop\n  end\n  info \"two\"\nend\n", "go");
  EXPECT_EQ(stopped.outcome, Outcome::done);
  EXPECT_EQ(messages(stopped), std::vector<std::string>{"one"});

  const OrderRun failed =
      run("order \"go\"\n  task a: pose bones head\n  error \"no way: \" + 3\n  task b: pose bones "
          "head\nend\n",
          "go");
  EXPECT_EQ(failed.outcome, Outcome::failed);
  ASSERT_EQ(failed.scene.diagnostics.size(), 1u);
  EXPECT_EQ(failed.scene.diagnostics[0].level, LIVE_LOG_ERROR);
  EXPECT_EQ(failed.scene.diagnostics[0].text(), "t.live:3:3: no way: 3");
  EXPECT_EQ(failed.scene.tasks.size(), 1u);
}

TEST(LivescriptLanguage, LetsOfSiblingBlocksMayShareANameAndVanishAfterTheirBlock) {
  const OrderRun result =
      run("order \"go\"\n"
          "  if true\n    let a = 1\n    info a\n  else\n    let a = 2\n    info a\n  end\n"
          "  if false\n    let a = \"x\"\n  end\n"
          "  let a = 3\n  info a\n"
          "end\n",
          "go");
  EXPECT_EQ(messages(result), (std::vector<std::string>{"1", "3"}));
}

TEST(LivescriptLanguage, EveryTaskFieldReachesTheRequest) {
  const OrderRun result = run(
      "order \"go\"\n"
      "  task one: pose  bones \"head\", neck  start 1  end 2.5  priority high  weight bell 0.5,\n"
      "      fade_in 0.25, fade_out 0.125  character \"humanoid\"\n"
      "  task two: \"pose\"  bones head  after one  start -0.5  end open  weight keys [0, 0, 0.5, "
      "1, 1, 0.25]\n"
      "  task three: pose bones head weight 0.75\n"
      "  task four: pose bones head weight rise 2\n"
      "  task five: pose bones head weight ease_in priority medium\n"
      "  task six: pose bones head weight constant\n"
      "end\n",
      "go");
  ASSERT_EQ(result.outcome, Outcome::done)
      << (result.scene.diagnostics.empty() ? "" : result.scene.diagnostics[0].text());
  ASSERT_EQ(result.scene.tasks.size(), 6u);
  const TaskRequest& one = result.scene.tasks[0];
  EXPECT_EQ(one.mcm, "pose");
  EXPECT_EQ(one.bones, (std::vector<std::string>{"head", "neck"}));
  EXPECT_EQ(one.start, 1.0);
  EXPECT_EQ(one.end, 2.5);
  EXPECT_EQ(one.priority, LIVE_PRIORITY_HIGH);
  EXPECT_EQ(one.weight_shape, LIVE_WEIGHT_BELL);
  EXPECT_EQ(one.weight_value, 0.5);
  EXPECT_EQ(one.fade_in, 0.25);
  EXPECT_EQ(one.fade_out, 0.125);
  EXPECT_EQ(one.character, "humanoid");
  EXPECT_TRUE(one.params.empty());
  const TaskRequest& two = result.scene.tasks[1];
  EXPECT_EQ(two.after, "one");
  EXPECT_EQ(two.start, -0.5);
  EXPECT_EQ(two.end, HUGE_VAL);
  EXPECT_EQ(two.priority, LIVE_PRIORITY_LOW);
  EXPECT_EQ(two.weight_shape, LIVE_WEIGHT_KEYS);
  EXPECT_EQ(two.weight_keys, (std::vector<double>{0, 0, 0.5, 1, 1, 0.25}));
  EXPECT_EQ(result.scene.tasks[2].weight_shape, LIVE_WEIGHT_CONSTANT);
  EXPECT_EQ(result.scene.tasks[2].weight_value, 0.75);
  EXPECT_EQ(result.scene.tasks[3].weight_shape, LIVE_WEIGHT_RISE);
  EXPECT_EQ(result.scene.tasks[3].weight_value, 2.0);
  EXPECT_EQ(result.scene.tasks[4].weight_shape, LIVE_WEIGHT_EASE_IN);
  EXPECT_EQ(result.scene.tasks[4].weight_value, 1.0);
  EXPECT_EQ(result.scene.tasks[4].priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(result.scene.tasks[5].weight_shape, LIVE_WEIGHT_CONSTANT);
  EXPECT_EQ(result.scene.tasks[5].weight_value, 1.0);
}

TEST(LivescriptLanguage, ParametersAreTypedFromTheirValues) {
  const OrderRun result =
      run("order \"go\"\n"
          "  task t: pose bones head with n 1.5, b false, s \"x\" + 1, v [1, -2, 3 * 2],\n"
          "      l [\"a\", \"b\"]\n"
          "      with last 2\n"  // a line that begins with `with` goes on with the task
          "end\n",
          "go");
  ASSERT_EQ(result.outcome, Outcome::done)
      << (result.scene.diagnostics.empty() ? "" : result.scene.diagnostics[0].text());
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  const TaskRequest& task = result.scene.tasks[0];
  ASSERT_EQ(task.params.size(), 6u);
  EXPECT_EQ(task.params[0].id, "n");
  expect_number(task, "n", 1.5);
  expect_bool(task, "b", false);
  expect_text(task, "s", "x1");
  const ParamValue* v = find_param(task, "v");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->type, LIVE_PARAM_FLOAT_ARRAY);
  EXPECT_EQ(v->numbers, (std::vector<double>{1, -2, 6}));
  expect_names(task, "l", {"a", "b"});
  expect_number(task, "last", 2);
}

TEST(LivescriptLanguage, StatementsGoOnAfterACommaAnOpenParenthesisOrBeforeWith) {
  const OrderRun result =
      run("order \"go\",\n"
          "      \"leave\"\n"
          "  let a = min(1,\n"
          "              2)\n"
          "  let b = (a +\n"
          "           1)\n"
          "  task t: pose  bones head,\n"
          "      # a comment between continued lines\n"
          "      neck\n"
          "\n"
          "      with x a, y b\n"
          "  info \"after\"\n"
          "end\n",
          "leave");
  ASSERT_EQ(result.outcome, Outcome::done)
      << (result.scene.diagnostics.empty() ? "" : result.scene.diagnostics[0].text());
  ASSERT_EQ(result.scene.tasks.size(), 1u);
  EXPECT_EQ(result.scene.tasks[0].bones, (std::vector<std::string>{"head", "neck"}));
  expect_number(result.scene.tasks[0], "x", 1);
  expect_number(result.scene.tasks[0], "y", 2);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  EXPECT_EQ(result.scene.diagnostics[0].line, 12u);
}

TEST(LivescriptLanguage, KillKillsATaskNowOrLater) {
  const OrderRun result =
      run("order \"go\"\n  task a: pose bones head\n  kill a\n  kill \"walk-2\" at 1 + 0.5\nend\n",
          "go");
  ASSERT_EQ(result.outcome, Outcome::done);
  ASSERT_EQ(result.scene.kills.size(), 2u);
  EXPECT_EQ(result.scene.kills[0].name, "a");
  EXPECT_EQ(result.scene.kills[0].time, 0.0);
  EXPECT_EQ(result.scene.kills[1].name, "walk-2");
  EXPECT_EQ(result.scene.kills[1].time, 1.5);
}

struct BadRun {
  std::string name;
  std::string body;  // the lines of `order "go"`, from line 2
  uint32_t line;
  uint32_t column;
  std::string message;
};

void PrintTo(const BadRun& bad, std::ostream* out) {
  *out << bad.name;
}

class BadRuns : public ::testing::TestWithParam<BadRun> {};

TEST_P(BadRuns, FailWithOneErrorAtTheirLineAndColumn) {
  const BadRun& bad = GetParam();
  const OrderRun result = run("order \"go\"\n" + bad.body + "end\n", "go");
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  const Diagnostic& error = result.scene.diagnostics[0];
  EXPECT_EQ(error.level, LIVE_LOG_ERROR);
  EXPECT_EQ(error.file, "t.live");
  EXPECT_EQ(error.line, bad.line);
  EXPECT_EQ(error.column, bad.column);
  EXPECT_EQ(error.message, bad.message);
}

INSTANTIATE_TEST_SUITE_P(
    Livescript, BadRuns,
    ::testing::Values(
        BadRun{"UnknownObject", "  let a = 1\n  let o = object(\"tea\" + \"pot\")\n", 3, 18,
               "expected an object of the scene, found \"teapot\""},
        BadRun{"UnknownClip", "  info clip(\"run\").duration\n", 2, 13,
               "expected a clip of the first character's library, found \"run\""},
        BadRun{"DivisionByZero", "  let z = 0\n  info 1 / z\n", 3, 10,
               "expected a divisor other than 0 after '/', found 0 (division by zero)"},
        BadRun{"SquareRootOfANegative", "  info sqrt(1 - 2)\n", 2, 13,
               "expected a number of 0 or more for sqrt(), found -1"},
        BadRun{"Overflow", "  info 1e308 * 10\n", 2, 14,
               "expected a finite number from '*', found inf"},
        BadRun{"NegativeFade", "  task t: pose bones head fade_in 1 - 2\n", 2, 35,
               "expected a fade of 0 s or more, found -1"},
        BadRun{"NegativeWeight", "  task t: pose bones head weight -1\n", 2, 34,
               "expected a weight of 0 or more, found -1"},
        BadRun{"KeysNotRising",
               "  task t: pose bones head end 1 weight keys [0, 0, 0.5, 1, 0.5, 0]\n", 2, 45,
               "expected weight keys (u, weight) with u rising in [0, 1] and weights of 0 or "
               "more, found (0.5, 0) as key 3"},
        BadRun{"TaskNameTwice", "  task t: pose bones head\n  task t: pose bones neck\n", 3, 3,
               "expected a new task name in this order, found \"t\", which the task at 2:3 has"}),
    [](const auto& info) { return info.param.name; });

TEST(LivescriptLanguage, AnOrderStopsAfterItsStepBudget) {
  // 6000 lets of ten ones: each is one statement and 19 operations (10 ones, 9 sums), so the
  // budget of 100000 steps is spent by the 5000th and the 5001st, on line 5002, stops.
  std::string source = "order \"go\"\n";
  for (int i = 0; i < 6000; ++i)
    source += "  let a" + std::to_string(i) + " = 1+1+1+1+1+1+1+1+1+1\n";
  source += "  task never: pose bones head\nend\n";
  ASSERT_LE(source.size(), kMaxScriptBytes);
  const OrderRun result = run(source, "go");
  EXPECT_EQ(result.outcome, Outcome::failed);
  EXPECT_TRUE(result.scene.tasks.empty());
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  EXPECT_EQ(result.scene.diagnostics[0].text(),
            "t.live:5002:3: expected an order to take 100000 steps (statements and operations) "
            "at most, found more: it stops here");
}

TEST(LivescriptLanguage, TextsStopGrowingAtTheirLimit) {
  // A text that doubles each line passes 65536 characters on the 8th doubling of 512.
  std::string source = "order \"go\"\n  let t0 = \"" + std::string(512, 'x') + "\"\n";
  for (int i = 1; i <= 10; ++i) {
    source += "  let t" + std::to_string(i) + " = t" + std::to_string(i - 1) + " + t" +
              std::to_string(i - 1) + "\n";
  }
  source += "end\n";
  const OrderRun result = run(source, "go");
  EXPECT_EQ(result.outcome, Outcome::failed);
  ASSERT_EQ(result.scene.diagnostics.size(), 1u);
  // 512 * 2^7 = 65536 is allowed; t8 would be 131072, on line 10: "  let t8 = t7 + t7".
  EXPECT_EQ(result.scene.diagnostics[0].text(),
            "t.live:10:15: expected a text of 65536 characters at most, found 131072");
}

}  // namespace
}  // namespace live::livescript::test
