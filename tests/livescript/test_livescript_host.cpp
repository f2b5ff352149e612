// The livescript plugin through the host: DecisionUnit on the default scene loads the shipped
// library from beside the plugin, each order of docs/orders.md gives the contract's tasks with
// the numbers the host serves, and bad scripts, bad orders and refused tasks come back with the
// script's file, line and column while the session goes on.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kReach = 0.4, kWalkFade = 0.3, kWalkBound = 6.0;  // docs/orders.md, "Constants"

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class LivescriptHostTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    for (const char* mcm : {"playback", "ik"}) {
      ASSERT_NE(plugins_.find_mcm(mcm).descriptor, nullptr) << mcm << " was not loaded";
    }
    session_ = std::make_unique<Session>(default_scene(), plugins_, SessionSettings{});
    auto created = DecisionUnit::create(*session_, plugins_, "livescript");
    ASSERT_TRUE(created) << created.error().message;
    unit_ = std::move(created.value());
  }

  const live_host* host() const { return session_->host(); }
  const live_host_scene& scene() const {
    return *static_cast<const live_host_scene*>(host()->get_extension(host(), LIVE_HOST_SCENE_ID));
  }
  // What the script reads, as the host serves it (floats widened to doubles).
  glm::dvec3 character_position() const {
    live_scene_character c{};
    EXPECT_EQ(scene().get_character(host(), 0, &c), LIVE_OK);
    return glm::dvec3(c.position.x, c.position.y, c.position.z);
  }
  glm::dvec3 object_position(const char* name) const {
    live_scene_object object{};
    EXPECT_EQ(host()->find_object(host(), name, &object), LIVE_OK) << name;
    return glm::dvec3(object.position.x, object.position.y, object.position.z);
  }
  live_clip_summary clip(const char* name) const {
    live_clip_summary summary{};
    EXPECT_EQ(scene().get_clip_summary(host(), 0, name, &summary), LIVE_OK) << name;
    return summary;
  }

  static const ParamSet::Value& param(const TaskSpec& task, const char* id) {
    const ParamSet::Value* value = task.params.find(id);
    EXPECT_NE(value, nullptr) << task.id << " has no parameter " << id;
    static const ParamSet::Value none;
    return value != nullptr ? *value : none;
  }

  // The index of the session's task of this id, or -1.
  int task_index(const std::string& id) const {
    const Scheduler& scheduler = session_->scheduler(0);
    for (uint32_t t = 0; t < scheduler.task_count(); ++t) {
      if (scheduler.task_spec(t).id == id) return static_cast<int>(t);
    }
    return -1;
  }
  const TaskSpec* session_task(const std::string& id) const {
    const int index = task_index(id);
    return index < 0 ? nullptr : &session_->scheduler(0).task_spec(index);
  }
  live_task_state state(const std::string& id) const {
    return session_->scheduler(0).task_state(task_index(id));
  }
  // Steps the session (30 frames a second) until its last computed frame is at `time`.
  void step_to(double time) {
    while (session_->frames_computed() == 0 || session_->time() < time - 1e-9)
      session_->step();
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<DecisionUnit> unit_;
};

TEST_F(LivescriptHostTest, TheUnitLoadsTheLibraryShippedBesideThePlugin) {
  const std::filesystem::path shipped = test::plugin_dir() / "scripts" / "orders.live";
  ASSERT_TRUE(std::filesystem::exists(shipped));
  EXPECT_EQ(read_text(shipped), read_text(test::source_dir() / "plugins/livescript/orders.live"));
  EXPECT_EQ(unit_->descriptor().file_extension, std::string("live"));
  EXPECT_EQ(unit_->orders(),
            (std::vector<std::string>{"walk to <object>", "go to <object>", "grasp <object>",
                                      "look at <object>", "sit down", "sit on <object>", "wave"}));
  EXPECT_TRUE(unit_->diagnostics().empty());
}

TEST_F(LivescriptHostTest, WalkToTheRedBoxGivesTheContractsTasksFromTheHostsNumbers) {
  // docs/orders.md, in its order, from what the host serves the script.
  const glm::dvec3 box = object_position("red box"), at = character_position();
  const live_clip_summary walk_clip = clip("walk");
  const double dx = box.x - at.x;
  const double dz = box.z - at.z;
  const double distance = std::sqrt(dx * dx + dz * dz);
  const double rx = walk_clip.root_displacement.x, rz = walk_clip.root_displacement.z;
  const double speed = std::sqrt(rx * rx + rz * rz) / walk_clip.duration;
  const double walk_bound = kWalkBound + 2 * distance / speed;
  ASSERT_GT(distance - kReach, 0.0);

  const double now = 1.5;
  auto outcome = unit_->handle("Walk to the Red Box.", now);
  ASSERT_TRUE(outcome) << outcome.error().message;
  ASSERT_EQ(outcome.value().tasks.size(), 3u);
  const TaskSpec &walk = outcome.value().tasks[0], &stand = outcome.value().tasks[1],
                 &plant = outcome.value().tasks[2];
  EXPECT_EQ(walk.id, "walk");
  EXPECT_EQ(walk.mcm, "locomotion");
  EXPECT_EQ(walk.character, "");
  EXPECT_EQ(walk.bones, (std::vector<std::string>{"all"}));
  EXPECT_EQ(walk.start, now);
  EXPECT_EQ(walk.end, now + walk_bound);
  EXPECT_EQ(walk.priority, LIVE_PRIORITY_MEDIUM);
  EXPECT_EQ(walk.weight.shape, LIVE_WEIGHT_CONSTANT);
  EXPECT_EQ(walk.weight.value, 1.0);
  EXPECT_EQ(walk.fade_in, 0.0);
  EXPECT_EQ(walk.fade_out, kWalkFade);
  EXPECT_EQ(param(walk, "goal_object").text, "red box");
  EXPECT_EQ(param(walk, "stop_distance").number, kReach);
  EXPECT_EQ(param(walk, "facing").text, "goal");  // not given: the declared default

  EXPECT_EQ(stand.id, "stand");
  EXPECT_EQ(stand.bones, (std::vector<std::string>{"legs", "upper_body"}));
  // Under the walk from its start: the walk ends itself and fades into it.
  EXPECT_EQ(stand.start, now);
  EXPECT_TRUE(std::isinf(stand.end));
  EXPECT_EQ(stand.priority, LIVE_PRIORITY_LOW);
  EXPECT_EQ(stand.fade_in, 0.0);
  EXPECT_EQ(stand.fade_out, 0.0);
  EXPECT_EQ(param(stand, "clip").text, "stand");
  EXPECT_EQ(param(stand, "cyclic").number, 0.0);

  // Over both, the feet held where they land (the plant MCM's defaults).
  EXPECT_EQ(plant.id, "plant");
  EXPECT_EQ(plant.mcm, "plant");
  EXPECT_EQ(plant.bones, (std::vector<std::string>{"legs"}));
  EXPECT_EQ(plant.start, now);
  EXPECT_TRUE(std::isinf(plant.end));
  EXPECT_EQ(plant.priority, LIVE_PRIORITY_HIGH);
  EXPECT_EQ(param(plant, "contact_height").number, 0.02);

  // The second walk's names are made unique by the host.
  auto again = unit_->handle("go to the red box", now);
  ASSERT_TRUE(again) << again.error().message;
  ASSERT_EQ(again.value().tasks.size(), 3u);
  EXPECT_EQ(again.value().tasks[0].id, "walk-2");
  EXPECT_EQ(again.value().tasks[1].id, "stand-2");
  EXPECT_EQ(again.value().tasks[2].id, "plant-2");
  EXPECT_EQ(again.value().tasks[1].start, stand.start);
}

TEST_F(LivescriptHostTest, GraspLookSitAndWaveGiveTheContractsTasks) {
  auto grasp = unit_->handle("grasp the red box", 0.0);
  ASSERT_TRUE(grasp) << grasp.error().message;
  ASSERT_EQ(grasp.value().tasks.size(), 1u);
  const TaskSpec& ik = grasp.value().tasks[0];
  EXPECT_EQ(ik.mcm, "ik");
  EXPECT_EQ(ik.start, 0.0);
  EXPECT_EQ(ik.end, 3.0);
  EXPECT_EQ(param(ik, "chain").texts, (std::vector<std::string>{"Spine", "RightHand"}));
  EXPECT_EQ(param(ik, "goal_object").text, "red box");
  EXPECT_EQ(param(ik, "contact").text, "surface");
  EXPECT_EQ(param(ik, "effector_offset").numbers, (std::vector<double>{-0.085, 0, 0}));
  EXPECT_EQ(param(ik, "threshold").number, 0.005);
  EXPECT_EQ(param(ik, "max_iterations").number, 150.0);  // the declared default

  auto look = unit_->handle("look at the chair", 0.0);
  ASSERT_TRUE(look) << look.error().message;
  ASSERT_EQ(look.value().tasks.size(), 1u);
  EXPECT_EQ(param(look.value().tasks[0], "aim_axis").numbers, (std::vector<double>{0, 0, 1}));
  EXPECT_EQ(param(look.value().tasks[0], "effector_offset").numbers,
            (std::vector<double>{0, 0.1, 0.05}));
  EXPECT_EQ(param(look.value().tasks[0], "chain").texts,
            (std::vector<std::string>{"Chest", "Head"}));

  // Towards the chair (the sit clip steps backwards), from where the character stands.
  const glm::dvec3 chair = object_position("chair"), at = character_position();
  const double heading = std::atan2(chair.x - at.x, chair.z - at.z) * (180.0 / kPi);
  for (const char* order : {"sit down", "sit on the chair"}) {
    auto sit = unit_->handle(order, 0.0);
    ASSERT_TRUE(sit) << sit.error().message;
    ASSERT_EQ(sit.value().tasks.size(), 1u);
    EXPECT_EQ(param(sit.value().tasks[0], "heading_deg").number, heading) << order;
    EXPECT_EQ(sit.value().tasks[0].bones, std::vector<std::string>{"all"});
    EXPECT_TRUE(std::isinf(sit.value().tasks[0].end));
  }

  auto wave = unit_->handle("wave!", 2.0);
  ASSERT_TRUE(wave) << wave.error().message;
  ASSERT_EQ(wave.value().tasks.size(), 1u);
  EXPECT_EQ(wave.value().tasks[0].start, 2.0);
  EXPECT_EQ(wave.value().tasks[0].end, 2.0 + 3.6);
  EXPECT_EQ(wave.value().tasks[0].fade_out, 0.4);
}

TEST_F(LivescriptHostTest, ABadScriptIsRefusedWithItsFileLineAndColumnAndTheUnitGoesOn) {
  const Status loaded = unit_->load_script("mine.live", "order \"jump\"\n  let h = \nend\n");
  ASSERT_FALSE(loaded);
  // "  let h = " is 10 characters: its end of line is column 11.
  EXPECT_EQ(loaded.error().message,
            "mine.live:2:11: expected a value (a number, a text in quotes, a name, '(' or '['), "
            "found the end of the line");
  ASSERT_FALSE(unit_->diagnostics().empty());
  EXPECT_EQ(unit_->diagnostics().back().line, 2u);
  EXPECT_EQ(unit_->diagnostics().back().column, 11u);
  EXPECT_EQ(unit_->orders().size(), 7u);
  auto wave = unit_->handle("wave", 0.0);
  EXPECT_TRUE(wave) << wave.error().message;
}

TEST_F(LivescriptHostTest, ARunTimeErrorFailsTheOrderAtItsLineAndTheSessionGoesOn) {
  ASSERT_TRUE(unit_->load_script("extra.live",
                                 "order \"jump\"\n"
                                 "  let h = clip(\"jump\").duration\n"
                                 "  task jump: playback bones all end h with clip \"jump\"\n"
                                 "end\n"));
  EXPECT_EQ(unit_->orders().size(), 8u);
  auto jump = unit_->handle("jump", 0.0);
  ASSERT_FALSE(jump);
  EXPECT_EQ(jump.error().message,
            "order \"jump\": extra.live:2:16: expected a clip of the first character's library, "
            "found \"jump\"");
  EXPECT_EQ(session_->scheduler(0).task_count(), 0u);
  session_->step();
  auto wave = unit_->handle("wave", session_->time());
  EXPECT_TRUE(wave) << wave.error().message;
}

TEST_F(LivescriptHostTest, ATaskTheHostRefusesFailsTheOrderAtItsLineAndNothingOfItRuns) {
  ASSERT_TRUE(unit_->load_script("extra.live",
                                 "order \"shake\"\n"
                                 "  task fine: playback bones head end 2 with clip \"wave\"\n"
                                 "  task broken: playback bones tail end 2 with clip \"wave\"\n"
                                 "end\n"
                                 "order \"spin\"\n"
                                 "  task spin: playback bones all end 1 with clip \"walk\", "
                                 "cyclic 1\n"
                                 "end\n"));
  auto shake = unit_->handle("shake", 0.0);
  ASSERT_FALSE(shake);
  const std::string& message = shake.error().message;
  EXPECT_EQ(
      message.rfind("order \"shake\": extra.live:3:3: the host refused the task \"broken\": ", 0),
      0u)
      << message;
  EXPECT_NE(message.find("tail"), std::string::npos) << message;
  // The task the order had added before is killed at once: it never runs.
  ASSERT_GE(task_index("fine"), 0);
  step_to(0.0);
  EXPECT_EQ(state("fine"), LIVE_TASK_KILL);

  // A number is no boolean: the host converts by the declared type and says which parameter.
  auto spin = unit_->handle("spin", 0.0);
  ASSERT_FALSE(spin);
  EXPECT_EQ(spin.error().message.rfind("order \"spin\": extra.live:6:3: ", 0), 0u)
      << spin.error().message;
  EXPECT_NE(spin.error().message.find("cyclic"), std::string::npos) << spin.error().message;
  EXPECT_NE(spin.error().message.find("true or false"), std::string::npos) << spin.error().message;
}

TEST_F(LivescriptHostTest, TasksChainAfterEachOtherAndAFailingKillTakesTheOrderBack) {
  ASSERT_TRUE(unit_->load_script("extra.live",
                                 "order \"greet\"\n"
                                 "  task first: playback bones right_arm start 0.25 end 2,\n"
                                 "      with clip \"wave\", cyclic true\n"
                                 "  task second: playback bones right_arm after first,\n"
                                 "      start -0.5 end 1 fade_in 0.5 with clip \"reach\"\n"
                                 "  task third: playback bones left_arm end 10 with clip \"wave\"\n"
                                 "  kill third at 1.5\n"
                                 "  kill nobody\n"
                                 "end\n"));
  auto greet = unit_->handle("greet", 0.0);
  ASSERT_FALSE(greet);  // the last kill names no task
  EXPECT_EQ(greet.error().message,
            "order \"greet\": extra.live:8:3: the host refused to kill \"nobody\": kill: no task "
            "named 'nobody'");
  // What ran before the failing line: first from 0.25 to 2, second from 2 - 0.5 to 2 + 1.
  const TaskSpec* first = session_task("first");
  const TaskSpec* second = session_task("second");
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(first->start, 0.25);
  EXPECT_EQ(first->end, 2.0);
  EXPECT_EQ(second->start, 1.5);
  EXPECT_EQ(second->end, 3.0);
  // The failed order took back all three at once, before the kill at 1.5 the script asked for.
  step_to(1.0);
  for (const char* id : {"first", "second", "third"})
    EXPECT_EQ(state(id), LIVE_TASK_KILL) << id;
}

TEST_F(LivescriptHostTest, AKillAtATimeReachesTheSession) {
  ASSERT_TRUE(unit_->load_script("extra.live",
                                 "order \"brief wave\"\n"
                                 "  task w: playback bones right_arm end 10 with clip \"wave\"\n"
                                 "  kill w at 1.5\n"
                                 "end\n"));
  auto outcome = unit_->handle("brief wave", 0.0);
  ASSERT_TRUE(outcome) << outcome.error().message;
  ASSERT_GE(task_index("w"), 0);
  // Without a fade-out, the wave runs up to the kill at 1.5 s and is over after it.
  step_to(1.4);
  EXPECT_EQ(state("w"), LIVE_TASK_RUN);
  step_to(1.6);
  EXPECT_EQ(state("w"), LIVE_TASK_KILL);
}

// The order named what the scene lacks: the message says what the scene has and which is
// closest, and no place in the script (which did nothing wrong).
TEST_F(LivescriptHostTest, AnUnknownObjectIsRefusedWithTheScenesObjectsAndTheClosest) {
  auto outcome = unit_->handle("walk to the Blue Box", 0.0);
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().message,
            "order \"walk to the Blue Box\": expected an object of the scene (stand, red box, "
            "chair), found \"blue box\": did you mean \"red box\"?");
  EXPECT_FALSE(unit_->not_understood());
}

TEST_F(LivescriptHostTest, AnOrderOfTwoIsNotUnderstoodSoThatTheHostSplitsIt) {
  auto outcome = unit_->handle("go to the chair and sit down", 0.0);
  ASSERT_FALSE(outcome);
  EXPECT_TRUE(unit_->not_understood());
  OrderQueue queue(*unit_);
  queue.push("go to the chair and sit down");
  auto started = queue.update(0.0);
  ASSERT_TRUE(started) << started.error().message;
  ASSERT_EQ(queue.history().size(), 1u);
  EXPECT_EQ(queue.history()[0].order, "go to the chair");
}

}  // namespace
}  // namespace live
