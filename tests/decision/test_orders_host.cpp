// The host side of the decision unit: order text normalised and split, the scene extension
// scripts plan with, the built-in humanoid's clips, the root that stays where a walk left it, and
// the kills an order's script sends, as the outcome reports them.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "live/host/humanoid.hpp"
#include "live/host/orders.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

TEST(NormalizeOrder, TrimsLowersAndDropsTheFinalStop) {
  EXPECT_EQ(normalize_order("  Walk to the  Red Box. "), "walk to the red box");
  EXPECT_EQ(normalize_order("wave!"), "wave");
  EXPECT_EQ(normalize_order("\tsit\n down"), "sit down");
  EXPECT_EQ(normalize_order(""), "");
}

TEST(SplitOrder, SplitsAtAndAndThen) {
  EXPECT_EQ(split_order("go to the chair and sit down"),
            (std::vector<std::string>{"go to the chair", "sit down"}));
  // Each part as written: the unit gets it so, with its normalised form beside it.
  EXPECT_EQ(split_order("Walk to the  Red Box, then grasp the red box and wave."),
            (std::vector<std::string>{"Walk to the  Red Box", "grasp the red box", "wave"}));
  EXPECT_EQ(split_order("put ZYX and\n  Head"), (std::vector<std::string>{"put ZYX", "Head"}));
  EXPECT_TRUE(split_order("walk to the red box").empty());
  // An empty part is no order: nothing to split into.
  EXPECT_TRUE(split_order("wave and ").empty());
}

class SceneExtensionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("playback").descriptor, nullptr);
    session_ = std::make_unique<Session>(default_scene(), plugins_, SessionSettings{});
    scene_ = static_cast<const live_host_scene*>(
        session_->host()->get_extension(session_->host(), LIVE_HOST_SCENE_ID));
    ASSERT_NE(scene_, nullptr);
  }

  TaskSpec walk(double start, double end, double heading_deg) const {
    TaskSpec spec;
    spec.id = "walk";
    spec.mcm = "playback";
    spec.bones = {"all"};
    spec.start = start;
    spec.end = end;
    spec.params = ParamSet::defaults(*plugins_.find_mcm("playback").descriptor);
    spec.params.find("clip")->text = "walk";
    spec.params.find("cyclic")->number = 1;
    spec.params.find("root_motion")->number = 1;
    spec.params.find("heading_deg")->number = heading_deg;
    return spec;
  }

  live_scene_character character() const {
    live_scene_character c{};
    EXPECT_EQ(scene_->get_character(session_->host(), 0, &c), LIVE_OK);
    return c;
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
  const live_host_scene* scene_ = nullptr;
};

TEST_F(SceneExtensionTest, TheCharacterStandsAtTheOriginFacingPlusZAtRest) {
  const live_host* host = session_->host();
  EXPECT_EQ(scene_->character_count(host), 1u);
  const live_scene_character c = character();
  EXPECT_STREQ(c.name, "humanoid");
  EXPECT_EQ(c.position.x, 0.0f);
  EXPECT_EQ(c.position.y, 0.0f);
  EXPECT_EQ(c.position.z, 0.0f);
  EXPECT_EQ(c.heading_deg, 0.0);
  EXPECT_FLOAT_EQ(static_cast<float>(c.root_height), kHumanoidRootHeight.y);
  EXPECT_EQ(c.bone_count, 21u);
  uint32_t index = 7;
  EXPECT_EQ(scene_->find_character(host, "humanoid", &index), LIVE_OK);
  EXPECT_EQ(index, 0u);
  EXPECT_EQ(scene_->find_character(host, "nobody", &index), LIVE_ERROR_NOT_FOUND);
  live_scene_character none{};
  EXPECT_EQ(scene_->get_character(host, 1, &none), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(scene_->get_character(host, 0, nullptr), LIVE_ERROR_INVALID_ARGUMENT);
}

TEST_F(SceneExtensionTest, ClipSummariesGiveTheDurationAndTheRootsTravel) {
  const live_host* host = session_->host();
  live_clip_summary walk{};
  ASSERT_EQ(scene_->get_clip_summary(host, 0, "walk", &walk), LIVE_OK);
  // humanoid_clips.cpp: one cycle of 1.1 s that moves the root 1.4 m along +Z.
  EXPECT_STREQ(walk.name, "walk");
  EXPECT_NEAR(walk.duration, 1.1, 1e-6);
  EXPECT_NEAR(walk.root_displacement.x, 0.0, 1e-6);
  EXPECT_NEAR(walk.root_displacement.y, 0.0, 1e-6);
  EXPECT_NEAR(walk.root_displacement.z, 1.4, 1e-5);
  live_clip_summary sit{};
  ASSERT_EQ(scene_->get_clip_summary(host, 0, "sit", &sit), LIVE_OK);
  EXPECT_NEAR(sit.duration, 2.0, 1e-6);
  EXPECT_NEAR(sit.root_displacement.z, -0.4, 1e-5);
  EXPECT_NEAR(sit.root_displacement.y, 0.51 - 0.95, 1e-5);
  live_clip_summary wave{};
  ASSERT_EQ(scene_->get_clip_summary(host, 0, "wave", &wave), LIVE_OK);
  EXPECT_EQ(wave.root_displacement.z, 0.0f);  // no root track
  live_clip_summary none{};
  EXPECT_EQ(scene_->get_clip_summary(host, 0, "moonwalk", &none), LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(scene_->get_clip_summary(host, 3, "walk", &none), LIVE_ERROR_NOT_FOUND);
}

TEST_F(SceneExtensionTest, AfterAWalkTheRootStaysWhereItWasLeftAndTheHeadingFollows) {
  // Walk towards +X (heading 90) for 2 s, then nothing drives the root.
  ASSERT_TRUE(session_->add_task(walk(0.0, 2.0, 90.0)));
  glm::vec3 at_end(0.0f);
  glm::quat rotation_at_end(1, 0, 0, 0);
  while (session_->frames_computed() < 121) {  // to 4 s at 30 fps
    session_->step();
    const Pose& pose = session_->scheduler(0).pose();
    if (std::fabs(session_->time() - 2.0) < 1e-9) {
      at_end = pose.root_translation;
      rotation_at_end = to_glm(pose.local_rotations[0]);
    }
    if (session_->time() > 2.0 + 1e-9) {
      // The frame after the end and every frame on: exactly the last pose of the root.
      EXPECT_EQ(pose.root_translation, at_end) << "at " << session_->time();
      EXPECT_EQ(to_glm(pose.local_rotations[0]), rotation_at_end) << "at " << session_->time();
    }
  }
  // The task's last frame is at 2 s - 1/30 (at its end it is over): 1.4 m per 1.1 s along +X.
  EXPECT_NEAR(at_end.x, (2.0 - 1.0 / 30.0) * 1.4 / 1.1, 1e-3);
  EXPECT_NEAR(at_end.z, 0.0, 0.02);
  const live_scene_character c = character();
  EXPECT_NEAR(c.position.x, at_end.x, 1e-6);
  EXPECT_EQ(c.position.y, 0.0f);
  // The walk's hips sway by a few degrees about the heading.
  EXPECT_NEAR(c.heading_deg, 90.0, 8.0);
}

// A kill an order's script sends is in its outcome, with the task's session id and ref and the
// absolute time (the order's time plus the script's offset), for a task of the session and one
// of the order's own; and the session did take it.
TEST(OrderKills, AnOrderThatKillsATaskListsTheKillWithItsExactTime) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  ASSERT_NE(plugins.find_mcm("pose").descriptor, nullptr);
  Session session(default_scene(), plugins, SessionSettings{});
  TaskSpec lean;
  lean.id = "lean";
  lean.mcm = "pose";
  lean.bones = {"spine"};
  lean.start = 0.0;
  lean.end = HUGE_VAL;
  lean.params = ParamSet::defaults(*plugins.find_mcm("pose").descriptor);
  auto lean_ref = session.add_task(lean);
  ASSERT_TRUE(lean_ref) << lean_ref.error().message;
  while (session.time() < 1.0)
    session.step();

  auto created = DecisionUnit::create(session, plugins, "livescript");
  ASSERT_TRUE(created) << created.error().message;
  DecisionUnit& unit = *created.value();
  ASSERT_TRUE(unit.load_script("kills.live",
                               "order \"stop leaning\"\n"
                               "  task hold: pose  bones head  start 0  end open\n"
                               "  kill lean at 0.5\n"
                               "  kill hold at 1.25\n"
                               "end\n"));
  // Not on a frame, so that a time rounded to frames would show.
  const double now = 1.01;
  auto outcome = unit.handle("Stop leaning.", now);
  ASSERT_TRUE(outcome) << outcome.error().message;
  ASSERT_EQ(outcome.value().tasks.size(), 1u);
  const std::vector<OrderKill>& kills = outcome.value().kills;
  ASSERT_EQ(kills.size(), 2u);
  EXPECT_EQ(kills[0].task, "lean");
  EXPECT_EQ(kills[0].ref.character, lean_ref.value().character);
  EXPECT_EQ(kills[0].ref.task, lean_ref.value().task);
  EXPECT_DOUBLE_EQ(kills[0].time, now + 0.5);
  EXPECT_EQ(kills[1].task, outcome.value().tasks[0].id);
  EXPECT_EQ(kills[1].ref.task, outcome.value().refs[0].task);
  EXPECT_DOUBLE_EQ(kills[1].time, now + 1.25);

  // The session took them: lean runs until its kill, hold until its own.
  const Scheduler& scheduler = session.scheduler(lean_ref.value().character);
  while (session.time() < now + 0.4)
    session.step();
  EXPECT_EQ(scheduler.task_state(lean_ref.value().task), LIVE_TASK_RUN);
  while (session.time() < now + 2.0)
    session.step();
  EXPECT_EQ(scheduler.task_state(lean_ref.value().task), LIVE_TASK_KILL);
  EXPECT_EQ(scheduler.task_state(outcome.value().refs[0].task), LIVE_TASK_KILL);
}

// A kill of a task no one knows fails the order, naming the task, and reports no kill.
TEST(OrderKills, AKillOfAnUnknownTaskFailsTheOrderNamingIt) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Session session(default_scene(), plugins, SessionSettings{});
  auto created = DecisionUnit::create(session, plugins, "livescript");
  ASSERT_TRUE(created) << created.error().message;
  ASSERT_TRUE(created.value()->load_script("kills.live",
                                           "order \"stop nobody\"\n"
                                           "  kill nobody at 0\n"
                                           "end\n"));
  auto outcome = created.value()->handle("stop nobody", 0.0);
  ASSERT_FALSE(outcome);
  EXPECT_NE(outcome.error().message.find("nobody"), std::string::npos) << outcome.error().message;
}

// The unit reads the order as written: the bone "Head" arrives as "Head" (normalised, "head"
// would be no bone of the humanoid), and the outcome keeps both forms.
TEST(OrderText, AUnitGetsTheOrderAsWrittenBesideItsNormalisedForm) {
  PluginRegistry plugins;
  ASSERT_TRUE(plugins.load_file(test::test_plugin_dir() / "mcm_and_unit.so"));
  Session session(default_scene(), plugins, SessionSettings{});
  auto created = DecisionUnit::create(session, plugins, "still_unit");
  ASSERT_TRUE(created) << created.error().message;
  auto outcome = created.value()->handle("  Hold Head  still.", 0.0);
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome.value().text, "  Hold Head  still.");
  EXPECT_EQ(outcome.value().order, "hold head still");
  ASSERT_EQ(outcome.value().tasks.size(), 1u);
  EXPECT_EQ(outcome.value().tasks[0].id, "still");  // named after its MCM
  EXPECT_EQ(outcome.value().tasks[0].bones, std::vector<std::string>{"Head"});
}

// A place in the order itself (no script) is shown as its line and column.
TEST(OrderText, ADiagnosticAboutTheOrderShowsItsLineAndColumn) {
  OrderDiagnostic d;
  d.line = 3;
  d.column = 7;
  d.message = "malformed JSON";
  EXPECT_EQ(d.text(), "line 3, column 7: malformed JSON");
  d.file = "orders.live";
  EXPECT_EQ(d.text(), "orders.live:3:7: malformed JSON");
  d = OrderDiagnostic{};
  d.message = "no place";
  EXPECT_EQ(d.text(), "no place");
}

TEST(HumanoidClips, AreValidAndTheCyclesClose) {
  const std::vector<Clip> clips = make_humanoid_clips();
  ASSERT_EQ(clips.size(), 5u);
  std::vector<std::string> names;
  for (const Clip& clip : clips) {
    names.push_back(clip.name);
    EXPECT_TRUE(clip.validate()) << clip.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"walk", "stand", "sit", "reach", "wave"}));
  // A cyclic clip's last key repeats its first on every rotation track, so playback's period is
  // the key span and the wrap has no jump.
  for (const Clip* cycle : {&clips[0], &clips[4]}) {
    for (const Track& track : cycle->tracks) {
      if (track.target != TrackTarget::rotation) continue;
      const size_t last = (track.key_count() - 1) * 4;
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(track.values[k], track.values[last + k], 1e-6)
            << cycle->name << " " << cycle->bone_names[track.bone];
    }
  }
}

TEST(HumanoidClips, TheDefaultScenesHumanoidHasThem) {
  const Scene scene = default_scene();
  EXPECT_EQ(scene.characters[0].character->library.names(),
            (std::vector<std::string>{"walk", "stand", "sit", "reach", "wave"}));
}

}  // namespace
}  // namespace live
