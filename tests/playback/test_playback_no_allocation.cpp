// Nothing allocates per frame in the playback plugin: Session::step over frames where playback
// tasks run cyclic clips across their wraps (closed and open cycles), with root motion, an init
// time, the closest entry, STANDBY and RUN again, and their end.
//
// The global allocation functions are replaced and exported (ENABLE_EXPORTS) as in
// tests/unit/test_no_allocation.cpp, so the plugin loaded at run time allocates through them.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "live/host/session.hpp"
#include "live/io/load.hpp"
#include "live_test.hpp"

#include "counting_allocator.hpp"

namespace live {
namespace {

TaskSpec playback(const PluginRegistry& plugins, const std::string& id, const std::string& clip,
                  double start, double end, live_priority priority) {
  TaskSpec spec;
  spec.id = id;
  spec.mcm = "playback";
  spec.bones = {"all"};
  spec.start = start;
  spec.end = end;
  spec.priority = priority;
  spec.params = ParamSet::defaults(*plugins.find_mcm("playback").descriptor);
  spec.params.find("clip")->text = clip;
  spec.params.find("cyclic")->number = 1;
  return spec;
}

TEST(PlaybackNoAllocation, SteppingAllocatesNothingOnceTheTasksHaveStarted) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  ASSERT_NE(plugins.find_mcm("playback").descriptor, nullptr);
  // The Fox (Walk, Run) and the makehuman walk's clips on the Fox: most of its bones unmatched.
  auto fox = io::load_character((test::data_dir() / "gltf/Fox.glb").string());
  ASSERT_TRUE(fox) << fox.error().message;
  Scene scene;
  scene.source = "test";
  SceneCharacter c;
  c.name = "fox";
  c.model = "Fox.glb";
  c.character = fox.value();
  c.skeleton = c.character->skeleton;
  c.rest_root_translation = c.character->rest_root_translation;
  scene.characters.push_back(c);
  SceneObject box;
  box.name = "red box";
  box.size = glm::vec3(0.2f);
  box.position = glm::vec3(3, 0, 1);
  scene.objects.push_back(box);
  Session session(std::move(scene), plugins, SessionSettings{},
                  [](live_log_level, const std::string&) {});
  TaskSpec walk = playback(plugins, "walk", "Walk", 0, 9, LIVE_PRIORITY_LOW);
  walk.params.find("root_motion")->number = 1;
  walk.params.find("heading_object")->text = "red box";
  walk.params.find("init_time")->number = 0.5;
  TaskSpec run = playback(plugins, "run", "Run", 0, 9, LIVE_PRIORITY_LOW);
  run.params.find("entry")->text = "closest";
  run.params.find("speed")->number = -1.5;
  TaskSpec cover = playback(plugins, "cover", "Survey", 0, 4, LIVE_PRIORITY_HIGH);
  cover.params.find("cyclic")->number = 0;
  cover.fade_out = 1.0;
  for (const TaskSpec* spec : {&walk, &run, &cover}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  session.step();  // frame 0: every task starts (and allocates its state)
  const long before = g_allocations.load();
  int changes = 0;
  for (int frame = 1; frame < 300; ++frame) {  // 10 s: many wraps, STANDBY -> RUN, the end
    session.step();
    changes += static_cast<int>(session.scheduler(0).events().size());
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GE(changes, 4) << "the frames covered RUN, STANDBY and KILL transitions";
}

// The root modes: an in-place idle under everything (STANDBY while a walk hides it, RUN again,
// its steps read from the previous pose every frame) and a sit warped onto a root goal.
TEST(PlaybackNoAllocation, RootModesAllocateNothingOnceTheTasksHaveStarted) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  Session session(default_scene(), plugins, SessionSettings{},
                  [](live_log_level, const std::string&) {});
  TaskSpec idle = playback(plugins, "idle", "walk", 0, kOpenEnd, LIVE_PRIORITY_BASE);
  idle.params.find("root_motion")->number = 1;
  idle.params.find("root_mode")->text = "in_place";
  TaskSpec walk = playback(plugins, "walk", "walk", 0, 3, LIVE_PRIORITY_MEDIUM);
  walk.params.find("root_motion")->number = 1;
  walk.fade_out = 0.5;
  TaskSpec sit = playback(plugins, "sit", "sit", 0, 9, LIVE_PRIORITY_HIGH);
  sit.params.find("cyclic")->number = 0;
  sit.params.find("root_motion")->number = 1;
  sit.params.find("root_goal_object")->text = "chair";
  sit.params.find("root_goal_heading")->numbers = {90.0};
  sit.kill_at = 0.2;  // it starts at frame 0 with the others, then leaves the idle alone
  sit.fade_out = 0.5;
  for (const TaskSpec* spec : {&idle, &walk, &sit}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  session.step();
  std::vector<live_task_state> idle_states;
  idle_states.reserve(16);  // the test's own record, not counted
  const long before = g_allocations.load();
  for (int frame = 1; frame < 200; ++frame) {
    session.step();
    for (const TaskEvent& e : session.scheduler(0).events())
      if (e.task == 0) idle_states.push_back(e.to);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(idle_states, (std::vector<live_task_state>{LIVE_TASK_STANDBY, LIVE_TASK_RUN}));
}

}  // namespace
}  // namespace live
