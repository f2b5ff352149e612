// The idle the host keeps (live/host/idle.hpp): what a character description says of it ("idle":
// a clip, null, or any MCM with its parameters; the default for humanoid limbs), and the task
// add_idle_tasks() builds from that alone: base priority, from frame 0, open-ended, the first of
// its clips the library has; a clear refusal when the description names what is not there.
#include <gtest/gtest.h>

#include "live/host/character.hpp"
#include "live/host/humanoid.hpp"
#include "live/host/idle.hpp"
#include "live/host/scene.hpp"
#include "live/host/session.hpp"
#include "live_test.hpp"

namespace live {
namespace {

// ---------------------------------------------------------------------------------------------
// The description

TEST(IdleDescription, AClipNameIsPlaybackInPlaceOfThatClipAndRequired) {
  auto parsed = parse_character_description(R"({"idle": "Survey"})", "fox.character.json");
  ASSERT_TRUE(parsed) << parsed.error().message;
  ASSERT_TRUE(parsed.value().idle_given);
  ASSERT_TRUE(parsed.value().idle);
  const IdleDescription& idle = *parsed.value().idle;
  EXPECT_EQ(idle.mcm, "playback");
  EXPECT_EQ(idle.bones, std::vector<std::string>{"all"});
  EXPECT_EQ(idle.clips, std::vector<std::string>{"Survey"});
  EXPECT_EQ(idle.clip_param, "clip");
  EXPECT_TRUE(idle.required);
  EXPECT_EQ(idle.source, "fox.character.json");
  EXPECT_NE(idle.params.find("\"root_mode\": \"in_place\""), std::string::npos) << idle.params;
}

TEST(IdleDescription, NullIsNoIdleAndAnObjectNamesAnyMcm) {
  auto none = parse_character_description(R"({"idle": null})", "d.json");
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_TRUE(none.value().idle_given);
  EXPECT_FALSE(none.value().idle);
  auto other = parse_character_description(
      R"({"idle": {"mcm": "pose", "bones": ["arms", "Head"], "params": {"euler_deg": [0, 0, 5]}}})",
      "d.json");
  ASSERT_TRUE(other) << other.error().message;
  ASSERT_TRUE(other.value().idle);
  EXPECT_EQ(other.value().idle->mcm, "pose");
  EXPECT_EQ(other.value().idle->bones, (std::vector<std::string>{"arms", "Head"}));
  EXPECT_TRUE(other.value().idle->clips.empty());
  EXPECT_EQ(other.value().idle->params, R"({"euler_deg":[0,0,5]})");
  auto absent = parse_character_description("{}", "d.json");
  ASSERT_TRUE(absent);
  EXPECT_FALSE(absent.value().idle_given);
}

TEST(IdleDescription, EachDefectIsRefusedWithItsPlace) {
  const struct {
    const char* text;
    const char* where;
    const char* says;
  } cases[] = {
      {R"({"idle": 3})", "idle", "expected a clip name, null, or an object"},
      {R"({"idle": ""})", "idle", "expected a clip name, null or an object"},
      {R"({"idle": {"bones": "all"}})", "idle", "expected an \"mcm\""},
      {R"({"idle": {"mcm": "pose", "speed": 2}})", "idle.speed", "unknown key"},
      {R"({"idle": {"mcm": "pose", "bones": []}})", "idle.bones", "a bone or group name"},
      {R"({"idle": {"mcm": "pose", "params": [1]}})", "idle.params", "an object of parameters"},
  };
  for (const auto& c : cases) {
    auto parsed = parse_character_description(c.text, "d.json");
    ASSERT_FALSE(parsed) << c.text;
    EXPECT_EQ(parsed.error().where, c.where) << c.text;
    EXPECT_NE(parsed.error().message.find(std::string("d.json: ") + c.where + ": "),
              std::string::npos)
        << parsed.error().message;
    EXPECT_NE(parsed.error().message.find(c.says), std::string::npos) << parsed.error().message;
  }
}

TEST(IdleDescription, HumanoidLimbsGetTheLibrarysIdleClipByDefault) {
  ImportedModel model;
  model.source = "humanoid.glb";
  model.skeleton = humanoid_settings();
  model.skeleton.groups.clear();  // guessed from the names: the humanoid's limbs
  auto built = build_character(model, nullptr);
  ASSERT_TRUE(built) << built.error().message;
  ASSERT_TRUE(built.value()->idle);
  EXPECT_EQ(built.value()->idle->clips, std::vector<std::string>{"idle"});
  EXPECT_FALSE(built.value()->idle->required) << "no idle clip: no idle, no error";
  // Without the limbs (a box, a tail) there is no default.
  ImportedModel box;
  box.source = "box.glb";
  box.skeleton.bones = {BoneSettings{"Root", "", glm::vec3(0.0f)},
                        BoneSettings{"Lid", "Root", glm::vec3(0.0f, 0.2f, 0.0f)}};
  auto plain = build_character(box, nullptr);
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_FALSE(plain.value()->idle);
  // The built-in humanoid: `idle`, else `stand`.
  const auto humanoid = make_humanoid_character();
  ASSERT_TRUE(humanoid->idle);
  EXPECT_EQ(humanoid->idle->clips, (std::vector<std::string>{"idle", "stand"}));
}

// ---------------------------------------------------------------------------------------------
// The task

class IdleTasks : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("playback").descriptor, nullptr);
  }
  std::unique_ptr<Session> session(Scene scene) const {
    return std::make_unique<Session>(std::move(scene), plugins_, SessionSettings{},
                                     [](live_log_level, const std::string&) {});
  }
  PluginRegistry plugins_;
};

TEST_F(IdleTasks, TheHumanoidPlaysStandInPlaceAtBasePriorityFromFrameZero) {
  auto s = session(default_scene());
  auto added = add_idle_tasks(*s, plugins_);
  ASSERT_TRUE(added) << added.error().message;
  ASSERT_EQ(added.value().size(), 1u);
  const TaskSpec& idle = s->scheduler(0).task_spec(added.value()[0].task);
  EXPECT_EQ(idle.id, "idle");
  EXPECT_EQ(idle.mcm, "playback");
  EXPECT_EQ(idle.priority, LIVE_PRIORITY_BASE);
  EXPECT_EQ(idle.start, 0.0);
  EXPECT_TRUE(std::isinf(idle.end));
  EXPECT_EQ(idle.bones, std::vector<std::string>{"all"});
  EXPECT_EQ(idle.params.find("clip")->text, "stand") << "the library has no idle clip yet";
  EXPECT_EQ(idle.params.find("cyclic")->number, 1.0);
  EXPECT_EQ(idle.params.find("root_mode")->text, "in_place");
  s->step();
  EXPECT_EQ(s->scheduler(0).task_state(added.value()[0].task), LIVE_TASK_START);
  s->step();
  EXPECT_EQ(s->scheduler(0).task_state(added.value()[0].task), LIVE_TASK_RUN);
}

TEST_F(IdleTasks, AnIdleClipInTheLibraryIsPreferredAndIdsStayUnique) {
  Scene scene = default_scene();
  Clip idle_clip = *scene.characters[0].character->library.find("stand");
  idle_clip.name = "idle";
  ASSERT_TRUE(scene.characters[0].character->library.add(std::move(idle_clip)));
  auto s = session(std::move(scene));
  // A task of the run already called "idle".
  ASSERT_TRUE(s->add_task(
      test::pose_task(plugins_, "idle", {"Head"}, 0, 5, LIVE_PRIORITY_LOW, {0, 10, 0})));
  auto added = add_idle_tasks(*s, plugins_);
  ASSERT_TRUE(added) << added.error().message;
  const TaskSpec& idle = s->scheduler(0).task_spec(added.value()[0].task);
  EXPECT_EQ(idle.id, "idle-2");
  EXPECT_EQ(idle.params.find("clip")->text, "idle");
}

TEST_F(IdleTasks, ADescriptionNamingAnotherMcmGetsThatMcm) {
  Scene scene = default_scene();
  auto described = parse_character_description(
      R"({"idle": {"mcm": "pose", "bones": "arms", "params": {"euler_deg": [0, 0, 30]}}})",
      "bob.character.json");
  ASSERT_TRUE(described) << described.error().message;
  scene.characters[0].character->idle = described.value().idle;
  auto s = session(std::move(scene));
  auto added = add_idle_tasks(*s, plugins_);
  ASSERT_TRUE(added) << added.error().message;
  const TaskSpec& idle = s->scheduler(0).task_spec(added.value()[0].task);
  EXPECT_EQ(idle.mcm, "pose");
  EXPECT_EQ(idle.params.find("euler_deg")->numbers, (std::vector<double>{0, 0, 30}));
  s->step();
  const uint32_t arm = *s->scene().characters[0].skeleton->find_bone("LeftArm");
  EXPECT_LT(test::angle_between(s->scheduler(0).pose().local_rotations[arm],
                                test::from_degrees(0, 0, 30)),
            1e-6);
}

TEST_F(IdleTasks, NoneForNullAndNoneWhenTheDefaultClipsAreMissing) {
  Scene scene = default_scene();
  scene.characters[0].character->idle.reset();  // "idle": null
  auto s = session(std::move(scene));
  auto added = add_idle_tasks(*s, plugins_);
  ASSERT_TRUE(added);
  EXPECT_TRUE(added.value().empty());
  // The humanoid of a scene file, whose library is empty: its default finds no clip.
  Scene bare = default_scene();
  bare.characters[0].character->library = ClipLibrary();
  auto t = session(std::move(bare));
  auto none = add_idle_tasks(*t, plugins_);
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_TRUE(none.value().empty());
  EXPECT_EQ(t->scheduler(0).task_count(), 0u);
}

TEST_F(IdleTasks, ANamedClipTheLibraryLacksOrARefusedTaskIsAClearError) {
  Scene scene = default_scene();
  scene.characters[0].character->idle = playback_idle({"breathe"}, true, "bob.character.json");
  auto s = session(std::move(scene));
  auto added = add_idle_tasks(*s, plugins_);
  ASSERT_FALSE(added);
  const std::string& message = added.error().message;
  EXPECT_NE(message.find("the idle of character 'humanoid' (described by bob.character.json)"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("\"breathe\""), std::string::npos) << message;
  EXPECT_NE(message.find("--no-idle"), std::string::npos) << message;

  Scene other = default_scene();
  IdleDescription unknown;
  unknown.mcm = "breathing";
  unknown.source = "bob.character.json";
  other.characters[0].character->idle = unknown;
  auto t = session(std::move(other));
  auto refused = add_idle_tasks(*t, plugins_);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("idle.mcm"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("\"breathing\""), std::string::npos)
      << refused.error().message;
}

}  // namespace
}  // namespace live
