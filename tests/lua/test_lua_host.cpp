// The lua plugin as the host runs it: DecisionUnit loads plugins/lua/orders.lua from beside the
// plugin, and each order of docs/orders.md gives exactly the contract's tasks, computed here
// from the default scene's own numbers (served by the host). Bad scripts and orders fail with
// the script's place and leave the host running. `live run --decision lua` and the validator.
#include <cmath>

#include "cli_test.hpp"
#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"

namespace live::test {
namespace {

// docs/orders.md.
constexpr double kReach = 0.4, kWalkFade = 0.3, kWalkBound = 6.0;
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

class LuaHostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    load_real_plugins(plugins_);
    for (const char* mcm : {"playback", "ik"})
      ASSERT_NE(plugins_.find_mcm(mcm).descriptor, nullptr) << mcm << " was not loaded";
    make(default_scene());
  }

  void make(Scene scene) {
    unit_.reset();
    session_ = std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{});
    auto created = DecisionUnit::create(*session_, plugins_, "lua");
    ASSERT_TRUE(created) << created.error().message;
    unit_ = std::move(created.value());
  }

  OrderOutcome run(const std::string& order, double now) {
    auto outcome = unit_->handle(order, now);
    EXPECT_TRUE(outcome) << (outcome ? "" : outcome.error().message);
    return outcome ? outcome.value() : OrderOutcome{};
  }

  const live_host_scene& scene() const {
    return *static_cast<const live_host_scene*>(
        session_->host()->get_extension(session_->host(), LIVE_HOST_SCENE_ID));
  }
  live_scene_character character() const {
    live_scene_character c{};
    EXPECT_EQ(scene().get_character(session_->host(), 0, &c), LIVE_OK);
    return c;
  }
  glm::dvec3 object(const std::string& name) const {
    return glm::dvec3(session_->scene().find_object(name)->position);
  }

  // The task's parameters: those given as listed, every other one at the MCM's default.
  void expect_params(const TaskSpec& task, const ParamSet& expected) {
    SCOPED_TRACE(task.id);
    ASSERT_EQ(task.params.values().size(), expected.values().size());
    for (size_t i = 0; i < expected.values().size(); ++i) {
      const ParamSet::Value &a = task.params.values()[i], &b = expected.values()[i];
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.type, b.type) << a.id;
      EXPECT_EQ(a.number, b.number) << a.id;
      EXPECT_EQ(a.text, b.text) << a.id;
      EXPECT_EQ(a.numbers, b.numbers) << a.id;
      EXPECT_EQ(a.texts, b.texts) << a.id;
    }
  }
  ParamSet defaults(const char* mcm) const {
    return ParamSet::defaults(*plugins_.find_mcm(mcm).descriptor);
  }

  static void expect_task(const TaskSpec& task, const std::string& id, const std::string& mcm,
                          const std::vector<std::string>& bones, double start, double end,
                          live_priority priority, double fade_in, double fade_out) {
    SCOPED_TRACE(id);
    EXPECT_EQ(task.id, id);
    EXPECT_EQ(task.mcm, mcm);
    EXPECT_EQ(task.bones, bones);
    EXPECT_DOUBLE_EQ(task.start, start);
    if (std::isinf(end)) {
      EXPECT_EQ(task.end, kOpenEnd);
    } else {
      EXPECT_DOUBLE_EQ(task.end, end);
    }
    EXPECT_EQ(task.priority, priority);
    EXPECT_EQ(task.weight.shape, LIVE_WEIGHT_CONSTANT);
    EXPECT_EQ(task.weight.value, 1.0);
    EXPECT_EQ(task.fade_in, fade_in);
    EXPECT_EQ(task.fade_out, fade_out);
    EXPECT_EQ(task.kill_at, kOpenEnd);
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<DecisionUnit> unit_;
};

TEST_F(LuaHostTest, TheUnitLoadsItsOrderLibraryFromBesideThePlugin) {
  EXPECT_EQ(unit_->descriptor().file_extension, std::string("lua"));
  EXPECT_EQ(unit_->orders(),
            (std::vector<std::string>{"walk to <object>", "go to <object>", "grasp <object>",
                                      "look at <object>", "sit down", "sit on <object>", "wave"}));
  EXPECT_TRUE(std::filesystem::exists(plugin_dir() / "scripts" / "orders.lua"));
  for (const OrderDiagnostic& d : unit_->diagnostics())
    ADD_FAILURE() << "loading the library said: " << d.text();
}

TEST_F(LuaHostTest, WalkToAndGoToAreTheContractsWalkThenStand) {
  for (const char* object_name : {"red box", "chair"}) {
    for (const char* verb : {"walk to the ", "Go to  "}) {
      make(default_scene());
      const std::string order = std::string(verb) + object_name;
      SCOPED_TRACE(order);
      const double now = 1.5;
      const OrderOutcome outcome = run(order, now);
      ASSERT_EQ(outcome.tasks.size(), 3u);
      // docs/orders.md, step by step.
      const live_scene_character c = character();
      const glm::dvec3 o = object(object_name);
      const double dx = o.x - double(c.position.x);
      const double dz = o.z - double(c.position.z);
      const double distance = std::sqrt(dx * dx + dz * dz);
      live_clip_summary walk{};
      ASSERT_EQ(scene().get_clip_summary(session_->host(), 0, "walk", &walk), LIVE_OK);
      const live_vec3 d = walk.root_displacement;
      const double speed = std::sqrt(double(d.x) * d.x + double(d.z) * d.z) / walk.duration;
      const double walk_bound = kWalkBound + 2 * distance / speed;
      ASSERT_GT(distance - kReach, 0.0);

      const TaskSpec& w = outcome.tasks[0];
      expect_task(w, "walk", "locomotion", {"all"}, now, now + walk_bound, LIVE_PRIORITY_MEDIUM,
                  0.0, kWalkFade);
      ParamSet walk_params = defaults("locomotion");
      walk_params.find("goal_object")->text = object_name;
      walk_params.find("stop_distance")->number = kReach;
      expect_params(w, walk_params);

      const TaskSpec& s = outcome.tasks[1];
      expect_task(s, "stand", "playback", {"legs", "upper_body"}, now, kOpenEnd, LIVE_PRIORITY_LOW,
                  0.0, 0.0);
      ParamSet stand_params = defaults("playback");
      stand_params.find("clip")->text = "stand";
      expect_params(s, stand_params);

      const TaskSpec& p = outcome.tasks[2];
      expect_task(p, "plant", "plant", {"legs"}, now, kOpenEnd, LIVE_PRIORITY_HIGH, 0.0, 0.0);
      expect_params(p, defaults("plant"));
    }
  }
}

TEST_F(LuaHostTest, AWalkWithinReachMakesNoTaskAndSaysSo) {
  Scene scene = default_scene();
  SceneObject& box = scene.objects[1];
  ASSERT_EQ(box.name, "red box");
  // 0.3 m from where the character stands (0.3 < REACH).
  box.position = glm::vec3(scene.characters[0].position) + glm::vec3(0.3f, 0.85f, 0.0f);
  make(std::move(scene));
  const OrderOutcome outcome = run("walk to the red box", 0.0);
  EXPECT_TRUE(outcome.tasks.empty());
  ASSERT_EQ(outcome.diagnostics.size(), 1u);
  EXPECT_EQ(outcome.diagnostics[0].level, LIVE_LOG_INFO);
  EXPECT_EQ(outcome.diagnostics[0].message, "already within reach of red box");
  EXPECT_EQ(std::filesystem::path(outcome.diagnostics[0].file).filename(), "orders.lua");
}

TEST_F(LuaHostTest, GraspPutsThePalmOnTheSurfaceWithIk) {
  const OrderOutcome outcome = run("grasp the red box", 2.0);
  ASSERT_EQ(outcome.tasks.size(), 1u);
  expect_task(outcome.tasks[0], "grasp", "ik", {"spine", "right_arm"}, 2.0, 5.0, LIVE_PRIORITY_HIGH,
              0.5, 0.5);
  ParamSet grasp = defaults("ik");
  grasp.find("chain")->texts = {"Spine", "RightHand"};
  grasp.find("goal_object")->text = "red box";
  grasp.find("contact")->text = "surface";
  grasp.find("effector_offset")->numbers = {-0.085, 0, 0};
  grasp.find("joint_weights")->numbers = {0.1, 0.2, 0.5, 1, 1, 1};
  grasp.find("threshold")->number = 0.005;
  expect_params(outcome.tasks[0], grasp);
}

TEST_F(LuaHostTest, LookAtAimsTheHead) {
  const OrderOutcome outcome = run("look at the chair", 0.0);
  ASSERT_EQ(outcome.tasks.size(), 1u);
  expect_task(outcome.tasks[0], "look", "ik", {"Chest", "head"}, 0.0, 3.0, LIVE_PRIORITY_HIGH, 0.5,
              0.5);
  ParamSet look = defaults("ik");
  look.find("chain")->texts = {"Chest", "Head"};
  look.find("goal_object")->text = "chair";
  look.find("aim_axis")->numbers = {0, 0, 1};
  look.find("effector_offset")->numbers = {0, 0.1, 0.05};
  look.find("joint_weights")->numbers = {0.2, 0.5, 1};
  expect_params(outcome.tasks[0], look);
}

TEST_F(LuaHostTest, SitDownAndSitOnTravelBackwardsTowardsTheSeat) {
  for (const auto& [order, seat] :
       {std::pair<std::string, std::string>{"sit down", "chair"}, {"sit on the stand", "stand"}}) {
    make(default_scene());
    SCOPED_TRACE(order);
    const OrderOutcome outcome = run(order, 0.0);
    ASSERT_EQ(outcome.tasks.size(), 1u);
    expect_task(outcome.tasks[0], "sit", "playback", {"all"}, 0.0, kOpenEnd, LIVE_PRIORITY_MEDIUM,
                0.0, 0.0);
    const live_scene_character c = character();
    const glm::dvec3 o = object(seat);
    const double heading =
        std::atan2(o.x - double(c.position.x), o.z - double(c.position.z)) * kDegreesPerRadian;
    ParamSet sit = defaults("playback");
    sit.find("clip")->text = "sit";
    sit.find("init_time")->number = 0.6;
    sit.find("root_motion")->number = 1;
    sit.find("heading_deg")->number = heading;
    expect_params(outcome.tasks[0], sit);
  }
}

TEST_F(LuaHostTest, WaveIsACyclicWaveOfTheRightArm) {
  const OrderOutcome outcome = run("Wave!", 0.25);
  ASSERT_EQ(outcome.tasks.size(), 1u);
  expect_task(outcome.tasks[0], "wave", "playback", {"right_arm"}, 0.25, 3.85, LIVE_PRIORITY_MEDIUM,
              0.0, 0.4);
  ParamSet wave = defaults("playback");
  wave.find("clip")->text = "wave";
  wave.find("cyclic")->number = 1;
  wave.find("init_time")->number = 0.4;
  expect_params(outcome.tasks[0], wave);
}

// The same words as livescript's (the SDK's message), and no place in the order library.
TEST_F(LuaHostTest, AMissingObjectIsNamedWithTheScenesObjectsAndTheClosest) {
  auto outcome = unit_->handle("walk to the Blue Box", 0.0);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().message,
            "order \"walk to the Blue Box\": expected an object of the scene (stand, red box, "
            "chair), found \"blue box\": did you mean \"red box\"?");
}

TEST_F(LuaHostTest, ABadScriptFailsItsOrderAndTheHostRunsOn) {
  const Status syntax = unit_->load_script("bad.lua", "x = = 1\n");
  ASSERT_FALSE(syntax);
  EXPECT_EQ(syntax.error().message, "bad.lua:1:5: unexpected symbol near '='");

  ASSERT_TRUE(unit_->load_script("spin.lua",
                                 "live.order('spin', function()\n  while true do end\nend)\n"
                                 "live.order('bad wave', function()\n"
                                 "  live.task{name = 'w', mcm = 'playback', bones = 'right_arm', "
                                 "params = {clip = 'wave', speed = 99}}\nend)\n"));
  auto spun = unit_->handle("spin", 0.0);
  ASSERT_FALSE(spun);
  EXPECT_EQ(spun.error().message,
            "order \"spin\": spin.lua:2: the order did not finish within 10000000 steps (an "
            "endless loop?)");
  // The host's refusal of a parameter, at the line of the live.task that asked.
  auto refused = unit_->handle("bad wave", 0.0);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("spin.lua:5: live.task: "), std::string::npos)
      << refused.error().message;
  EXPECT_NE(refused.error().message.find("speed"), std::string::npos) << refused.error().message;

  // The unit and the session go on.
  const OrderOutcome wave = run("wave", 0.0);
  ASSERT_EQ(wave.tasks.size(), 1u);
  for (int frame = 0; frame < 10; ++frame)
    session_->step();
  EXPECT_EQ(session_->frame(), 9u);
}

using LuaCliTest = cli::CliTest;

TEST_F(LuaCliTest, LiveRunsOrdersThroughTheLuaUnit) {
  const ProcessResult result = live({"run", "-q", "--decision", "lua", "--order", "wave",
                                     "--duration", "1", "--fps", "10", "-o", "out"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const ProcessResult bad = live({"run", "-q", "--decision", "lua", "--order", "walk to the teapot",
                                  "--duration", "1", "-o", "out2"});
  EXPECT_EQ(bad.exit_code, 1) << bad.describe();
  EXPECT_NE(bad.stderr_text.find("error: order \"walk to the teapot\": expected an object of the "
                                 "scene (stand, red box, chair), found \"teapot\"\n"),
            std::string::npos)
      << bad.stderr_text;
}

TEST_F(LuaCliTest, LuaPluginPassesTheValidator) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "lua.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("PASSED: ", 0), 0u) << result.stdout_text;
  EXPECT_EQ(result.stdout_text.find("  FAIL "), std::string::npos) << result.stdout_text;
}

}  // namespace
}  // namespace live::test
