// Nothing allocates per frame in the capture MCM: its evaluate() inside Session::step, for a 3D
// mouse replay and a two-sensor tracker replay, once the tasks have started.
//
// This executable replaces the global operator new and exports it (ENABLE_EXPORTS), so the
// plugin loaded at run time allocates through it too and is counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <string>

#include "live/host/session.hpp"
#include "live_test.hpp"

#include "counting_allocator.hpp"

namespace live {
namespace {

TEST(CaptureNoAllocation, SteppingASessionWithCaptureTasksAllocatesNothingAfterTheirStart) {
  PluginRegistry plugins;
  test::load_real_plugins(plugins);
  ASSERT_NE(plugins.find_mcm("capture").descriptor, nullptr);
  Session session(default_scene(), plugins, SessionSettings{},
                  [](live_log_level, const std::string&) {});
  const std::string data = LIVE_CAPTURE_DATA_DIR;
  TaskSpec mouse;
  mouse.id = "mouse";
  mouse.mcm = "capture";
  mouse.bones = {"Hips", "Spine"};
  mouse.end = 10;
  mouse.params = ParamSet::defaults(*plugins.find_mcm("capture").descriptor);
  mouse.params.find("replay")->text = data + "/spacemouse_new_layout.replay";
  TaskSpec tracker = mouse;
  tracker.id = "tracker";
  tracker.bones = {"Head", "RightForeArm"};
  tracker.params.find("replay")->text = data + "/tracker_two_sensors.replay";
  tracker.params.find("sensors")->texts = {"Head", "RightForeArm"};
  for (const TaskSpec* spec : {&mouse, &tracker}) {
    auto added = session.add_task(*spec);
    ASSERT_TRUE(added) << added.error().message;
  }
  session.step();  // frame 0: the tasks start and allocate their state
  const long before = g_allocations.load();
  for (int frame = 1; frame < 150; ++frame)
    session.step();  // through every event of both files
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace live
