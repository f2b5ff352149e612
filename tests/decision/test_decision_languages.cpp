// The order library (docs/orders.md) in both script languages: every order gives the same task
// set under livescript and lua, field by field, and the fields are the contract's, computed here
// from the default scene's own numbers. Bad orders are refused alike, with a message.
#include <gtest/gtest.h>

#include <cmath>

#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

constexpr const char* kUnits[] = {"livescript", "lua"};
constexpr double kReach = 0.4, kWalkFade = 0.3, kWalkBound = 6.0;

class DecisionLanguagesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    for (const char* mcm : {"playback", "ik"})
      ASSERT_NE(plugins_.find_mcm(mcm).descriptor, nullptr) << mcm << " was not loaded";
  }

  // One order on a fresh default scene (or `scene`) under `unit`.
  Result<OrderOutcome> run(const char* unit, const std::string& order,
                           Scene scene = default_scene()) {
    sessions_.push_back(std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{}));
    auto created = DecisionUnit::create(*sessions_.back(), plugins_, unit);
    EXPECT_TRUE(created) << (created ? "" : created.error().message);
    if (!created) return Error{"no unit"};
    units_.push_back(std::move(created.value()));
    return units_.back()->handle(order, 0.0);
  }

  // Both languages; fails the test when either refuses.
  std::vector<OrderOutcome> both(const std::string& order) {
    std::vector<OrderOutcome> outcomes;
    for (const char* unit : kUnits) {
      auto outcome = run(unit, order);
      EXPECT_TRUE(outcome) << unit << ": " << (outcome ? "" : outcome.error().message);
      outcomes.push_back(outcome ? outcome.value() : OrderOutcome{});
    }
    return outcomes;
  }

  // The playback walk clip's speed as scripts compute it: the summary's numbers.
  double walk_speed() {
    Session session(default_scene(), plugins_, SessionSettings{});
    const auto* scene = static_cast<const live_host_scene*>(
        session.host()->get_extension(session.host(), LIVE_HOST_SCENE_ID));
    live_clip_summary walk{};
    EXPECT_EQ(scene->get_clip_summary(session.host(), 0, "walk", &walk), LIVE_OK);
    const double dx = walk.root_displacement.x, dz = walk.root_displacement.z;
    return std::sqrt(dx * dx + dz * dz) / walk.duration;
  }

  static glm::dvec3 object_position(const std::string& name) {
    return glm::dvec3(default_scene().find_object(name)->position);
  }

  PluginRegistry plugins_;
  std::vector<std::unique_ptr<Session>> sessions_;
  std::vector<std::unique_ptr<DecisionUnit>> units_;
};

void expect_same_params(const ParamSet& a, const ParamSet& b, const std::string& task) {
  ASSERT_EQ(a.values().size(), b.values().size()) << task;
  for (size_t i = 0; i < a.values().size(); ++i) {
    const ParamSet::Value &x = a.values()[i], &y = b.values()[i];
    EXPECT_EQ(x.id, y.id) << task;
    EXPECT_DOUBLE_EQ(x.number, y.number) << task << " " << x.id;
    EXPECT_EQ(x.text, y.text) << task << " " << x.id;
    EXPECT_EQ(x.texts, y.texts) << task << " " << x.id;
    ASSERT_EQ(x.numbers.size(), y.numbers.size()) << task << " " << x.id;
    for (size_t k = 0; k < x.numbers.size(); ++k)
      EXPECT_DOUBLE_EQ(x.numbers[k], y.numbers[k]) << task << " " << x.id;
  }
}

void expect_same_tasks(const OrderOutcome& a, const OrderOutcome& b) {
  ASSERT_EQ(a.tasks.size(), b.tasks.size()) << a.order;
  for (size_t i = 0; i < a.tasks.size(); ++i) {
    const TaskSpec &x = a.tasks[i], &y = b.tasks[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.mcm, y.mcm) << x.id;
    EXPECT_EQ(x.character, y.character) << x.id;
    EXPECT_EQ(x.bones, y.bones) << x.id;
    EXPECT_DOUBLE_EQ(x.start, y.start) << x.id;
    EXPECT_DOUBLE_EQ(x.end, y.end) << x.id;
    EXPECT_EQ(x.priority, y.priority) << x.id;
    EXPECT_EQ(x.weight.shape, y.weight.shape) << x.id;
    EXPECT_DOUBLE_EQ(x.weight.value, y.weight.value) << x.id;
    EXPECT_EQ(x.weight.keys, y.weight.keys) << x.id;
    EXPECT_DOUBLE_EQ(x.fade_in, y.fade_in) << x.id;
    EXPECT_DOUBLE_EQ(x.fade_out, y.fade_out) << x.id;
    EXPECT_EQ(x.kill_at, y.kill_at) << x.id;
    expect_same_params(x.params, y.params, x.id);
  }
}

const ParamSet::Value& param(const TaskSpec& task, const char* id) {
  const ParamSet::Value* value = task.params.find(id);
  EXPECT_NE(value, nullptr) << task.id << " has no parameter " << id;
  static const ParamSet::Value none;
  return value != nullptr ? *value : none;
}

TEST_F(DecisionLanguagesTest, EveryOrderGivesTheSameTasksInBothLanguages) {
  for (const char* order :
       {"walk to the red box", "go to the chair", "Walk to the stand.", "grasp the red box",
        "look at the chair", "sit down", "sit on the chair", "wave"}) {
    SCOPED_TRACE(order);
    const std::vector<OrderOutcome> outcomes = both(order);
    ASSERT_EQ(outcomes.size(), 2u);
    EXPECT_FALSE(outcomes[0].tasks.empty());
    expect_same_tasks(outcomes[0], outcomes[1]);
  }
}

TEST_F(DecisionLanguagesTest, WalkToTheRedBoxIsTheContractsWalkOverAStand) {
  const glm::dvec3 box = object_position("red box");
  const double distance = std::sqrt(box.x * box.x + box.z * box.z);  // from the origin
  const double walk_bound = kWalkBound + 2 * distance / walk_speed();
  for (const OrderOutcome& outcome : both("walk to the red box")) {
    ASSERT_EQ(outcome.tasks.size(), 3u);
    const TaskSpec &walk = outcome.tasks[0], &stand = outcome.tasks[1], &plant = outcome.tasks[2];
    EXPECT_EQ(walk.id, "walk");
    EXPECT_EQ(walk.mcm, "locomotion");
    EXPECT_EQ(walk.bones, (std::vector<std::string>{"all"}));
    EXPECT_EQ(walk.start, 0.0);
    EXPECT_NEAR(walk.end, walk_bound, 1e-9);
    EXPECT_EQ(walk.priority, LIVE_PRIORITY_MEDIUM);
    EXPECT_EQ(walk.weight.shape, LIVE_WEIGHT_CONSTANT);
    EXPECT_EQ(walk.weight.value, 1.0);
    EXPECT_EQ(walk.fade_in, 0.0);
    EXPECT_DOUBLE_EQ(walk.fade_out, kWalkFade);
    EXPECT_EQ(param(walk, "goal_object").text, "red box");
    EXPECT_DOUBLE_EQ(param(walk, "stop_distance").number, kReach);

    EXPECT_EQ(stand.id, "stand");
    EXPECT_EQ(stand.bones, (std::vector<std::string>{"legs", "upper_body"}));
    EXPECT_EQ(stand.start, 0.0);
    EXPECT_TRUE(std::isinf(stand.end));
    EXPECT_EQ(stand.priority, LIVE_PRIORITY_LOW);
    EXPECT_EQ(stand.fade_in, 0.0);
    EXPECT_EQ(param(stand, "clip").text, "stand");

    EXPECT_EQ(plant.id, "plant");
    EXPECT_EQ(plant.mcm, "plant");
    EXPECT_EQ(plant.bones, (std::vector<std::string>{"legs"}));
    EXPECT_EQ(plant.start, 0.0);
    EXPECT_TRUE(std::isinf(plant.end));
    EXPECT_EQ(plant.priority, LIVE_PRIORITY_HIGH);
  }
}

TEST_F(DecisionLanguagesTest, GraspPutsThePalmOnTheSurfaceWithTheSpineHelping) {
  for (const OrderOutcome& outcome : both("grasp the red box")) {
    ASSERT_EQ(outcome.tasks.size(), 1u);
    const TaskSpec& grasp = outcome.tasks[0];
    EXPECT_EQ(grasp.id, "grasp");
    EXPECT_EQ(grasp.mcm, "ik");
    EXPECT_EQ(grasp.bones, (std::vector<std::string>{"spine", "right_arm"}));
    EXPECT_DOUBLE_EQ(grasp.start, 0.0);
    EXPECT_EQ(grasp.end, 3.0);
    EXPECT_EQ(grasp.priority, LIVE_PRIORITY_HIGH);
    EXPECT_DOUBLE_EQ(grasp.fade_in, 0.5);
    EXPECT_DOUBLE_EQ(grasp.fade_out, 0.5);
    EXPECT_EQ(param(grasp, "chain").texts, (std::vector<std::string>{"Spine", "RightHand"}));
    EXPECT_EQ(param(grasp, "goal_object").text, "red box");
    EXPECT_EQ(param(grasp, "contact").text, "surface");
    EXPECT_DOUBLE_EQ(param(grasp, "threshold").number, 0.005);
    EXPECT_EQ(param(grasp, "effector_offset").numbers, (std::vector<double>{-0.085, 0, 0}));
    EXPECT_EQ(param(grasp, "joint_weights").numbers, (std::vector<double>{0.1, 0.2, 0.5, 1, 1, 1}));
  }
}

TEST_F(DecisionLanguagesTest, LookAtAimsTheHeadOverTheChestAndNeck) {
  for (const OrderOutcome& outcome : both("look at the chair")) {
    ASSERT_EQ(outcome.tasks.size(), 1u);
    const TaskSpec& look = outcome.tasks[0];
    EXPECT_EQ(look.mcm, "ik");
    EXPECT_EQ(look.bones, (std::vector<std::string>{"Chest", "head"}));
    EXPECT_EQ(param(look, "chain").texts, (std::vector<std::string>{"Chest", "Head"}));
    EXPECT_EQ(param(look, "aim_axis").numbers, (std::vector<double>{0, 0, 1}));
    EXPECT_EQ(param(look, "effector_offset").numbers, (std::vector<double>{0, 0.1, 0.05}));
    EXPECT_EQ(param(look, "joint_weights").numbers, (std::vector<double>{0.2, 0.5, 1}));
    EXPECT_EQ(param(look, "goal_object").text, "chair");
  }
}

TEST_F(DecisionLanguagesTest, SitDownTurnsItsBackToTheChair) {
  const glm::dvec3 chair = object_position("chair");
  // From the origin: the direction of travel, towards the chair (the clip steps backwards).
  const double heading = std::atan2(chair.x - 0.0, chair.z - 0.0) * 180.0 / M_PI;
  for (const char* order : {"sit down", "sit on the chair"}) {
    for (const OrderOutcome& outcome : both(order)) {
      ASSERT_EQ(outcome.tasks.size(), 1u) << order;
      const TaskSpec& sit = outcome.tasks[0];
      EXPECT_EQ(sit.bones, (std::vector<std::string>{"all"}));
      EXPECT_TRUE(std::isinf(sit.end));
      EXPECT_EQ(sit.priority, LIVE_PRIORITY_MEDIUM);
      EXPECT_EQ(param(sit, "clip").text, "sit");
      EXPECT_DOUBLE_EQ(param(sit, "init_time").number, 0.6);
      EXPECT_EQ(param(sit, "root_motion").number, 1.0);
      EXPECT_NEAR(param(sit, "heading_deg").number, heading, 1e-9) << order;
    }
  }
}

TEST_F(DecisionLanguagesTest, WaveIsThreeCyclesOnTheRightArm) {
  for (const OrderOutcome& outcome : both("wave")) {
    ASSERT_EQ(outcome.tasks.size(), 1u);
    EXPECT_DOUBLE_EQ(outcome.tasks[0].end, 3.6);
    EXPECT_EQ(param(outcome.tasks[0], "cyclic").number, 1.0);
    EXPECT_EQ(param(outcome.tasks[0], "clip").text, "wave");
  }
}

TEST_F(DecisionLanguagesTest, AWalkAlreadyInReachMakesNoTaskAndSaysSo) {
  Scene near = default_scene();
  for (SceneObject& object : near.objects)
    if (object.name == "red box") object.position = glm::vec3(0.3f, 1.0f, 0.2f);  // 0.36 m away
  for (const char* unit : kUnits) {
    auto outcome = run(unit, "walk to the red box", near);
    ASSERT_TRUE(outcome) << unit << ": " << outcome.error().message;
    EXPECT_TRUE(outcome.value().tasks.empty()) << unit;
    bool said = false;
    for (const OrderDiagnostic& d : outcome.value().diagnostics)
      said |= d.level == LIVE_LOG_INFO &&
              d.message.find("already within reach of red box") != std::string::npos;
    EXPECT_TRUE(said) << unit;
  }
}

TEST_F(DecisionLanguagesTest, AnUnknownObjectIsRefusedNamingIt) {
  for (const char* unit : kUnits) {
    auto outcome = run(unit, "walk to the blue box");
    ASSERT_FALSE(outcome) << unit;
    EXPECT_NE(outcome.error().message.find("blue box"), std::string::npos)
        << unit << ": " << outcome.error().message;
    // Nothing of a refused order is left to run.
    EXPECT_EQ(sessions_.back()->scheduler(0).task_count(), 0u) << unit;
  }
}

// Swapping the units changes no word: the message is the SDK's, with the scene's objects and
// the closest name, and no place in either order library.
TEST_F(DecisionLanguagesTest, AMisspeltObjectGetsTheSameAnswerInBothLanguages) {
  std::vector<std::string> messages;
  for (const char* unit : kUnits) {
    auto outcome = run(unit, "Grasp the Red Bx");
    ASSERT_FALSE(outcome) << unit;
    messages.push_back(outcome.error().message);
  }
  EXPECT_EQ(messages[0],
            "order \"Grasp the Red Bx\": expected an object of the scene (stand, red box, "
            "chair), found \"red bx\": did you mean \"red box\"?");
  EXPECT_EQ(messages[1], messages[0]);
}

TEST_F(DecisionLanguagesTest, AnOrderNoScriptKnowsListsTheOnesThereAre) {
  for (const char* unit : kUnits) {
    auto outcome = run(unit, "dance the tango");
    ASSERT_FALSE(outcome) << unit;
    EXPECT_TRUE(units_.back()->not_understood()) << unit;
    const std::string& message = outcome.error().message;
    EXPECT_NE(message.find("dance the tango"), std::string::npos) << message;
    EXPECT_NE(message.find("walk to <object>"), std::string::npos) << message;
  }
}

TEST_F(DecisionLanguagesTest, BothListTheSameOrders) {
  std::vector<std::vector<std::string>> lists;
  for (const char* unit : kUnits) {
    Session session(default_scene(), plugins_, SessionSettings{});
    auto created = DecisionUnit::create(session, plugins_, unit);
    ASSERT_TRUE(created) << created.error().message;
    lists.push_back(created.value()->orders());
  }
  EXPECT_EQ(lists[0], lists[1]);
  EXPECT_EQ(lists[0],
            (std::vector<std::string>{"walk to <object>", "go to <object>", "grasp <object>",
                                      "look at <object>", "sit down", "sit on <object>", "wave"}));
}

TEST_F(DecisionLanguagesTest, OrdersInSequenceStartWhenTheFiniteTasksBeforeThemEnd) {
  for (const char* unit : kUnits) {
    Session session(default_scene(), plugins_, SessionSettings{});
    auto created = DecisionUnit::create(session, plugins_, unit);
    ASSERT_TRUE(created) << created.error().message;
    OrderQueue queue(*created.value());
    queue.push("go to the chair and sit down");
    ASSERT_TRUE(queue.update(0.0));
    ASSERT_EQ(queue.history().size(), 1u);
    EXPECT_EQ(queue.history()[0].order, "go to the chair");
    const double walk_bound = queue.history()[0].tasks[0].end;
    const TaskRef walk = queue.history()[0].refs[0];
    double walk_end = -1.0, sit_start = -1.0;
    for (int frame = 0; frame < 30 * 12 && sit_start < 0.0; ++frame) {
      session.step();
      if (walk_end < 0.0 &&
          session.scheduler(walk.character).task_state(walk.task) == LIVE_TASK_KILL)
        walk_end = session.time();
      auto started = queue.update((frame + 1) / 30.0);
      ASSERT_TRUE(started) << started.error().message;
      if (started.value()) sit_start = (frame + 1) / 30.0;
    }
    ASSERT_EQ(queue.history().size(), 2u) << unit;
    EXPECT_EQ(queue.history()[1].order, "sit down");
    // The walk ends itself once it has arrived, before its bound: the sit comes at the first
    // frame after it is over.
    ASSERT_GT(walk_end, 0.0);
    EXPECT_LT(walk_end, walk_bound);
    EXPECT_GE(sit_start, walk_end);
    EXPECT_LT(sit_start, walk_end + 2.0 / 30.0);
    EXPECT_TRUE(queue.done());
  }
}

}  // namespace
}  // namespace live
