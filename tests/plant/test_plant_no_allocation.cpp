// Nothing allocates per frame in the plant MCM: the real plugin's evaluate() inside Session::step,
// with the built-in walk under a plant task on the legs (contacts starting, held and released,
// the metrics reported every frame). And the figures it reports (live.host.task-metric/1).
//
// This executable replaces the global operator new and exports it (ENABLE_EXPORTS), so the
// plugins loaded at run time allocate through it too and are counted.
#include <gtest/gtest.h>

#include <memory>

#include "live/host/session.hpp"
#include "live_test.hpp"

#include "counting_allocator.hpp"

namespace live {
namespace {

TaskSpec walk_task(const PluginRegistry& plugins) {
  TaskSpec spec;
  spec.id = "walk";
  spec.mcm = "playback";
  spec.bones = {"lower_body", "arms"};
  spec.start = 0;
  spec.end = 8;
  spec.priority = LIVE_PRIORITY_MEDIUM;
  spec.params = ParamSet::defaults(*plugins.find_mcm("playback").descriptor);
  spec.params.find("clip")->text = "walk";
  spec.params.find("cyclic")->number = 1;
  spec.params.find("root_motion")->number = 1;
  spec.params.find("init_time")->number = 0.4;
  return spec;
}

TaskSpec plant_task(const PluginRegistry& plugins) {
  TaskSpec spec;
  spec.id = "plant";
  spec.mcm = "plant";
  spec.bones = {"legs"};
  spec.start = 0;
  spec.end = 8;
  spec.priority = LIVE_PRIORITY_HIGH;
  spec.params = ParamSet::defaults(*plugins.find_mcm("plant").descriptor);
  return spec;
}

double metric(const Session& session, const std::string& task, const std::string& name) {
  const Session::TaskMetrics* metrics = session.task_metrics(task);
  if (metrics == nullptr) return -1.0;
  for (const auto& [id, value] : *metrics)
    if (id == name) return value;
  return -1.0;
}

// The default scene at 60 fps with the built-in walk under a plant task on the legs.
class PlantSession : public ::testing::Test {
 protected:
  void SetUp() override {
    test::load_real_plugins(plugins_);
    ASSERT_NE(plugins_.find_mcm("plant").descriptor, nullptr);
    SessionSettings settings;
    settings.fps = 60;
    session_ = std::make_unique<Session>(default_scene(), plugins_, settings);
    for (const TaskSpec& spec : {walk_task(plugins_), plant_task(plugins_)}) {
      auto added = session_->add_task(spec);
      ASSERT_TRUE(added) << added.error().message;
    }
  }

  PluginRegistry plugins_;
  std::unique_ptr<Session> session_;
};

TEST_F(PlantSession, SteppingAWalkUnderAPlantTaskAllocatesNothingAfterItsStart) {
  Session& session = *session_;
  session.step();  // frame 0: the tasks start, allocate their state and name their metrics
  const long before = g_allocations.load();
  for (int frame = 1; frame < 300; ++frame)
    session.step();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST_F(PlantSession, ReportsItsContactsAndItsLargestLockError) {
  Session& session = *session_;
  for (int frame = 0; frame < 120; ++frame)
    session.step();
  const double contacts_at_2s = metric(session, "plant", "contacts");
  for (int frame = 120; frame < 300; ++frame)
    session.step();
  // Two steps a 1.1 s cycle, a heel and a toe contact each: about 18 in 5 s, and more over time.
  EXPECT_GE(metric(session, "plant", "contacts"), 14.0);
  EXPECT_GT(metric(session, "plant", "contacts"), contacts_at_2s);
  // The largest distance of a planted joint from its lock: a few millimetres (the rigid foot's
  // pitch shared between heel and toe), never more than the release error.
  const double lock_error = metric(session, "plant", "lock_error_m");
  EXPECT_GE(lock_error, 0.0);
  EXPECT_LT(lock_error, 0.03);
}

}  // namespace
}  // namespace live
