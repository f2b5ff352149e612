// The capture MCM in a session with the real plugin, fed by the replay files of data/ (written by
// hand from the documented report layouts): 3D mice of both layouts as rate control, the dead
// zone, integration over time, determinism, unplugging, trackers and their calibration, several
// sensors on several bones, no device at all, parameter errors, and the plugin's device factory.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "capture_test.hpp"

namespace live::test::capture {
namespace {

const glm::dvec3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

// spacemouse_old_layout.replay: a full twist about the device's z (down) axis from 0.5 to 1.5 s,
// which is LIVE's -Y, at rotation_speed (90 deg/s by default); then a full push right (+x, LIVE's
// +X) from 2 to 3 s at translation_speed (0.5 m/s).
TEST_F(CaptureTest, OlderLayoutTurnsAndMovesTheRootAsItsAxesSay) {
  start();
  add(capture_task("mouse", {"Hips"}, 0, 5, "spacemouse_old_layout.replay"));
  const glm::dquat rest_hips = rest("Hips");
  run_until(0.5);
  EXPECT_LT(degrees_between(rotation("Hips"), rest_hips), 1e-4);
  run_until(1.0);  // half a second of twist: 45 degrees
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-45, kY) * rest_hips), 0.0, 1e-4);
  run_until(1.5);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-90, kY) * rest_hips), 0.0, 1e-4);
  EXPECT_NEAR(glm::length(root() - rest_root()), 0.0, 1e-6);
  run_until(2.5);  // half a second of push: 0.25 m
  EXPECT_NEAR(glm::length(root() - (rest_root() + glm::dvec3(0.25, 0, 0))), 0.0, 1e-5);
  run_until(5.0);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-90, kY) * rest_hips), 0.0, 1e-4);
  EXPECT_NEAR(glm::length(root() - (rest_root() + glm::dvec3(0.5, 0, 0))), 0.0, 1e-5);
}

TEST_F(CaptureTest, NewerLayoutGivesTheSameMotionAsTheOlderOne) {
  std::vector<std::pair<glm::dquat, glm::dvec3>> older, newer;
  for (auto [file, frames] : {std::pair{"spacemouse_old_layout.replay", &older},
                              std::pair{"spacemouse_new_layout.replay", &newer}}) {
    start();
    add(capture_task("mouse", {"Hips"}, 0, 4, file));
    auto* kept = frames;
    run_until(4.0, [&] { kept->emplace_back(rotation("Hips"), root()); });
  }
  ASSERT_EQ(older.size(), newer.size());
  ASSERT_EQ(older.size(), 121u);
  for (size_t f = 0; f < older.size(); ++f) {
    EXPECT_LT(degrees_between(older[f].first, newer[f].first), 1e-6) << "frame " << f;
    EXPECT_LT(glm::length(older[f].second - newer[f].second), 1e-7) << "frame " << f;
  }
}

TEST_F(CaptureTest, DeadZoneHoldsTheBoneAndSpeedRisesFromItsEdge) {
  // spacemouse_dead_zone.replay: 10 counts (inside 5% of 350) for a second, then 175 counts.
  start();
  add(capture_task("mouse", {"Hips"}, 0, 3, "spacemouse_dead_zone.replay"));
  run_until(1.0);
  EXPECT_LT(degrees_between(rotation("Hips"), rest("Hips")), 1e-6);
  run_until(2.0);
  // (0.5 - 0.05) / 0.95 of 90 deg/s for one second.
  const double expected = 90.0 * 0.45 / 0.95;
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-expected, kY) * rest("Hips")), 0.0, 1e-4);
  // With no dead zone the first second turns too: 10/350 of 90 deg/s.
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 3, "spacemouse_dead_zone.replay");
  spec.params.find("dead_zone")->number = 0.0;
  add(spec);
  run_until(1.0);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-90.0 * 10 / 350, kY) * rest("Hips")), 0.0,
              1e-4);
}

TEST_F(CaptureTest, SpeedsAndAxisScaleAreTheTasks) {
  start();
  TaskSpec spec = capture_task("mouse", {"Hips"}, 0, 4, "spacemouse_old_layout.replay");
  spec.params.find("rotation_speed")->number = 30;                 // deg/s
  spec.params.find("translation_speed")->number = 2;               // m/s
  spec.params.find("axis_scale")->numbers = {-1, 1, 1, 1, -1, 1};  // flip tx and ry
  add(spec);
  run_until(4.0);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(30, kY) * rest("Hips")), 0.0, 1e-4);
  EXPECT_NEAR(glm::length(root() - (rest_root() + glm::dvec3(-2, 0, 0))), 0.0, 1e-5);
}

TEST_F(CaptureTest, IntegrationIsExactBetweenReportsWhateverTheFrameRate) {
  // The reports at 0.5 and 1.5 s fall between frames at 7 fps: the velocity is integrated up to
  // each report's time, so every rate ends with the same 90 degrees.
  for (double fps : {7.0, 30.0, 100.0}) {
    start(fps);
    add(capture_task("mouse", {"Hips"}, 0, 3, "spacemouse_old_layout.replay"));
    run_until(2.0);
    EXPECT_NEAR(degrees_between(rotation("Hips"), about(-90, kY) * rest("Hips")), 0.0, 1e-4)
        << fps << " fps";
  }
}

TEST_F(CaptureTest, ReplayIsDeterministic) {
  std::vector<std::vector<live_quat>> runs[2];
  for (auto& frames : runs) {
    start();
    add(capture_task("mouse", {"Hips", "Spine"}, 0.2, 4, "spacemouse_new_layout.replay"));
    run_until(4.0, [&] { frames.push_back(session_->scheduler(0).pose().local_rotations); });
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t f = 0; f < runs[0].size(); ++f) {
    for (size_t b = 0; b < runs[0][f].size(); ++b) {
      const live_quat& a = runs[0][f][b];
      const live_quat& c = runs[1][f][b];
      EXPECT_TRUE(a.x == c.x && a.y == c.y && a.z == c.z && a.w == c.w)
          << "frame " << f << ", bone " << b;
    }
  }
}

TEST_F(CaptureTest, AxesInTheBonesOwnFrameTurnAboutItsOwnAxis) {
  // A pose task bends the Spine 90 degrees about X; a capture task on the Chest twists it with
  // the mouse about its own Y (bone axes) or the world's (world axes).
  for (const char* axes : {"bone", "world"}) {
    start();
    add(pose_task(plugins_, "bend", {"Spine"}, 0, 5, LIVE_PRIORITY_LOW, {90, 0, 0}));
    TaskSpec spec = capture_task("mouse", {"Chest"}, 0, 5, "spacemouse_old_layout.replay");
    spec.params.find("axes")->text = axes;
    add(spec);
    run_until(2.0);
    const glm::dquat chest = rotation("Chest");
    const glm::dquat spine = rotation("Spine");
    const glm::dquat turn = about(-90, kY);
    if (std::string(axes) == "bone") {
      EXPECT_NEAR(degrees_between(chest, rest("Chest") * turn), 0.0, 1e-3);
    } else {
      // The Chest's world rotation turned about the world's -Y; its parents (Hips, Spine) hold.
      const glm::dquat parent = rotation("Hips") * spine;
      EXPECT_NEAR(degrees_between(parent * chest, turn * parent * rest("Chest")), 0.0, 1e-3);
    }
  }
}

TEST_F(CaptureTest, UnpluggedTheBonesHoldWithOneWarningAndResumeWhenItReturns) {
  // spacemouse_unplug.replay: a full twist from 0; unplugged from 1 to 2 s; twisting on to 3 s.
  start();
  add(capture_task("mouse", {"Hips"}, 0, 4, "spacemouse_unplug.replay"));
  run_until(1.0);
  const glm::dquat at_unplug = rotation("Hips");
  EXPECT_NEAR(degrees_between(at_unplug, about(-90, kY) * rest("Hips")), 0.0, 1e-4);
  run_until(2.0, [&] {
    EXPECT_LT(degrees_between(rotation("Hips"), at_unplug), 1e-6) << "t = " << session_->time();
  });
  run_until(3.0);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(-180, kY) * rest("Hips")), 0.0, 1e-4);
  EXPECT_EQ(logged(LIVE_LOG_WARNING,
                   {"capture task 'mouse'", "SpaceMouse Compact", "was unplugged at 1.000 s"}),
            1u)
      << log_text();
  EXPECT_EQ(logged(LIVE_LOG_WARNING, {}), 1u) << log_text();
  EXPECT_EQ(logged(LIVE_LOG_INFO, {"capture task 'mouse'", "is back at 2.000 s"}), 1u)
      << log_text();
}

TEST_F(CaptureTest, TrackerSensorsDriveTheirBonesFromTheirCurrentPose) {
  // tracker_two_sensors.replay: sensor 0 turns 90 degrees about Y at 1 s and moves 0.5 m along X
  // at 2 s; sensor 1 turns 90 degrees about X at 1 s. The task starts at 1 s, when a pose task
  // has bent the forearm: calibration keeps that pose, and the turns are applied to it.
  start();
  add(pose_task(plugins_, "bend", {"RightForeArm"}, 0, 10, LIVE_PRIORITY_LOW, {0, 0, 40}));
  TaskSpec spec =
      capture_task("tracker", {"Hips", "RightForeArm"}, 1, 5, "tracker_two_sensors.replay");
  spec.params.find("sensors")->texts = {"Hips", "RightForeArm"};
  spec.params.find("axes")->text = "parent";
  add(spec);
  run_until(1.0 - 1.0 / 30.0);
  const glm::dquat forearm_before = rotation("RightForeArm");
  EXPECT_GT(degrees_between(forearm_before, rest("RightForeArm")), 39.0);
  run_until(1.0);  // START: the bones keep the pose they had
  EXPECT_LT(degrees_between(rotation("RightForeArm"), forearm_before), 1e-4);
  EXPECT_LT(degrees_between(rotation("Hips"), rest("Hips")), 1e-4);
  run_until(2.0);
  EXPECT_NEAR(degrees_between(rotation("Hips"), about(90, kY) * rest("Hips")), 0.0, 1e-4);
  EXPECT_NEAR(degrees_between(rotation("RightForeArm"), about(90, kX) * forearm_before), 0.0, 1e-4);
  EXPECT_NEAR(glm::length(root() - rest_root()), 0.0, 1e-6);
  run_until(3.0);
  EXPECT_NEAR(glm::length(root() - (rest_root() + glm::dvec3(0.5, 0, 0))), 0.0, 1e-6);
}

TEST_F(CaptureTest, TrackerPositionScaleAndUnusedSensors) {
  // Sensor 0 left unused (an empty entry): only sensor 1 drives, the forearm.
  start();
  TaskSpec spec =
      capture_task("tracker", {"Hips", "RightForeArm"}, 0, 5, "tracker_two_sensors.replay");
  spec.params.find("sensors")->texts = {"", "RightForeArm"};
  spec.params.find("axes")->text = "parent";
  add(spec);
  run_until(3.0);
  EXPECT_LT(degrees_between(rotation("Hips"), rest("Hips")), 1e-6);
  EXPECT_NEAR(degrees_between(rotation("RightForeArm"), about(90, kX) * rest("RightForeArm")), 0.0,
              1e-4);
  // The root mapped with centimetres: 0.5 units are 5 mm.
  start();
  spec.params.find("sensors")->texts = {"Hips"};
  spec.params.find("position_scale")->number = 0.01;
  add(spec);
  run_until(3.0);
  EXPECT_NEAR(glm::length(root() - (rest_root() + glm::dvec3(0.005, 0, 0))), 0.0, 1e-6);
}

TEST_F(CaptureTest, WithNoDeviceTheTaskStartsSaysSoAndHoldsThePose) {
  // There is no HID device on the test machine... or, on a developer's, none with this id.
  start();
  TaskSpec spec = capture_task("mouse", {"Hips", "Head"}, 0, 2, "");
  spec.params.find("device")->text = "256f:ffff";
  add(spec);
  add(pose_task(plugins_, "nod", {"Head"}, 0, 0.5, LIVE_PRIORITY_LOW, {20, 0, 0}));
  run_until(2.0, [&] {
    EXPECT_LT(degrees_between(rotation("Hips"), rest("Hips")), 1e-6);
    EXPECT_LT(degrees_between(rotation("Head"), rest("Head")), 1e-6);
  });
  EXPECT_EQ(logged(LIVE_LOG_WARNING,
                   {"capture task 'mouse': no 3D mouse matching '256f:ffff' is connected (hidapi "
                    "sees ",
                    "the task holds its bones' pose until one is plugged in"}),
            1u)
      << log_text();
  session_->finish();
  EXPECT_TRUE(session_->scheduler(0).task_error(0).empty()) << session_->scheduler(0).task_error(0);
}

// Parameter errors: refused when the task is added, naming the parameter, with one message.
struct Refusal {
  const char* param;
  std::vector<std::string> bones;
  std::function<void(ParamSet&)> set;
  std::string message;  // what follows "MCM 'capture' refused: "
};

TEST_F(CaptureTest, ParameterErrorsAreRefusedWithAMessage) {
  const std::string bad_byte = data_file("bad_report_byte.replay");
  const std::string hid = data_file("hid_device.replay");
  const std::string tracker = data_file("tracker_two_sensors.replay");
  const std::vector<Refusal> refusals = {
      {"device",
       {"Hips"},
       [](ParamSet& p) { p.find("device")->text = "mouse"; },
       "expected a device path (\"/dev/hidraw3\", as `live devices` lists them) or "
       "vendor:product in hex (\"256f:c635\"), found \"mouse\""},
      {"replay",
       {"Hips"},
       [](ParamSet& p) {
         p.find("device")->text = "/dev/hidraw0";
         p.find("replay")->text = "x.replay";
       },
       "expected a device or a replay, found both (device \"/dev/hidraw0\")"},
      {"replay",
       {"Hips"},
       [](ParamSet& p) { p.find("replay")->text = "/no/such.replay"; },
       "/no/such.replay: cannot be read (no such file, or no permission)"},
      {"replay",
       {"Hips"},
       [&](ParamSet& p) { p.find("replay")->text = bad_byte; },
       bad_byte + ":3:20: expected a byte as 2 hex digits (0a), found \"zz\""},
      {"replay",
       {"Hips"},
       [&](ParamSet& p) { p.find("replay")->text = hid; },
       hid + ": the replay is of a device LIVE does not drive (kind hid); expected spacemouse or "
             "tracker"},
      {"sensors",
       {"Hips"},
       [](ParamSet& p) { p.find("sensors")->texts = {"Tail"}; },
       "sensors[0]: expected a bone of the character, found \"Tail\""},
      {"sensors",
       {"Hips"},
       [](ParamSet& p) { p.find("sensors")->texts = {"Head"}; },
       "sensors[0]: the bone 'Head' is not among the task's bones; the task's bones must include "
       "every mapped bone"},
      {"sensors",
       {"Hips", "Head"},
       [](ParamSet& p) {
         p.find("sensors")->texts = {"Hips", "Head"};
       },
       "expected at most 1 entries (the source has 1 sensor), found 2"},
      {"sensors",
       {"Hips"},
       [&](ParamSet& p) {
         p.find("replay")->text = tracker;
         p.find("sensors")->texts = {"Hips", "Hips"};
       },
       "sensors[1]: the bone 'Hips' is already driven by sensor 0"},
      {"record",
       {"Hips"},
       [](ParamSet& p) { p.find("record")->text = "walk"; },
       "expected the name of a new clip, found 'walk', which character 'humanoid' already has"},
      {"save",
       {"Hips"},
       [](ParamSet& p) { p.find("save")->text = "take.glb"; },
       "expected a clip name in record to save, found none"},
      {"save",
       {"Hips"},
       [](ParamSet& p) {
         p.find("record")->text = "take";
         p.find("save")->text = "take.fbx";
       },
       "expected a .glb or .bvh file name, found \"take.fbx\""},
      {"save",
       {"Hips"},
       [](ParamSet& p) {
         p.find("record")->text = "take";
         p.find("record_button")->number = 0;
         p.find("save")->text = "take.bvh";
       },
       "with record_button each take is a clip of its own; save goes with a recording of the "
       "whole task (record_button -1)"},
      {"record_button",
       {"Hips"},
       [&](ParamSet& p) {
         p.find("replay")->text = tracker;
         p.find("record_button")->number = 2;
       },
       "a tracker has no buttons; expected -1, found 2"},
      {"dead_zone",
       {"Hips"},
       [](ParamSet& p) { p.find("dead_zone")->number = 1.5; },
       "expected a value in [0, 0.99], found 1.5"},
      {"axes",
       {"Hips"},
       [](ParamSet& p) { p.find("axes")->text = "screen"; },
       "expected one of world, parent, bone, found \"screen\""},
  };
  start();
  for (const Refusal& refusal : refusals) {
    TaskSpec spec = capture_task("mouse", refusal.bones, 0, 2, "");
    refusal.set(spec.params);
    auto added = session_->add_task(spec);
    ASSERT_FALSE(added) << refusal.param << ": " << refusal.message;
    EXPECT_EQ(added.error().where, std::string("params.") + refusal.param);
    EXPECT_EQ(added.error().message, "MCM 'capture' refused: " + refusal.message);
  }
}

TEST_F(CaptureTest, TheLoaderFetchesTheDeviceFactoryBesideTheMcms) {
  const PluginRegistry::McmRef capture = plugins_.find_mcm("capture");
  ASSERT_NE(capture.plugin, nullptr);
  EXPECT_NE(capture.plugin->mcm_factory, nullptr);
  ASSERT_NE(capture.plugin->device_factory, nullptr);
  EXPECT_EQ(std::string(capture.plugin->device_factory->backend).rfind("hidapi 0.13", 0), 0u)
      << capture.plugin->device_factory->backend;
  // The other real plugins read no device.
  for (const LoadedPlugin& plugin : plugins_.loaded()) {
    if (&plugin != capture.plugin) {
      EXPECT_EQ(plugin.device_factory, nullptr) << plugin.file;
    }
  }
}

TEST(CaptureLoader, APluginWithOnlyADeviceFactoryIsAccepted) {
  PluginRegistry registry;
  ASSERT_TRUE(registry.load_file(std::string(LIVE_CAPTURE_TEST_PLUGIN_DIR) + "/fake_devices.so"))
      << (registry.skipped().empty() ? "" : registry.skipped().front().reason);
  ASSERT_EQ(registry.loaded().size(), 1u);
  const LoadedPlugin& plugin = registry.loaded().front();
  EXPECT_STREQ(plugin.descriptor->id, "org.live.test.fake-devices");
  EXPECT_EQ(plugin.mcm_factory, nullptr);
  EXPECT_EQ(plugin.decision_factory, nullptr);
  ASSERT_NE(plugin.device_factory, nullptr);
  EXPECT_TRUE(plugin.mcms.empty());
  EXPECT_STREQ(plugin.device_factory->backend, "fake devices 1.0");
}

void count_device(void* user_data, const live_device_info* device) {
  auto* devices = static_cast<std::vector<std::pair<std::string, bool>>*>(user_data);
  devices->emplace_back(device->path, device->supported);
}

TEST_F(CaptureTest, TheDeviceFactoryListsWhatHidapiSeesAndRefusesAMissingDevice) {
  const live_device_factory* factory = plugins_.find_mcm("capture").plugin->device_factory;
  ASSERT_NE(factory, nullptr);
  std::vector<std::pair<std::string, bool>> devices;
  live_error error{};
  ASSERT_EQ(factory->enumerate(factory, &count_device, &devices, &error), LIVE_OK) << error.message;
  // Whatever this machine has (the test machine: nothing): every device has a path.
  for (const auto& [path, supported] : devices)
    EXPECT_FALSE(path.empty());
  EXPECT_EQ(factory->enumerate(factory, nullptr, nullptr, &error), LIVE_ERROR_INVALID_ARGUMENT);

  uint64_t reports = 99;
  error = live_error{};
  EXPECT_EQ(factory->record(factory, "/dev/no-such-hidraw", "never.replay", 1.0, &reports, &error),
            LIVE_ERROR_NOT_FOUND);
  EXPECT_EQ(
      std::string(error.message).rfind("no HID device at '/dev/no-such-hidraw' (hidapi sees ", 0),
      0u)
      << error.message;
  EXPECT_EQ(reports, 0u);
  EXPECT_FALSE(std::filesystem::exists("never.replay"));
  error = live_error{};
  EXPECT_EQ(factory->record(factory, "/dev/hidraw0", "x.replay", 0.0, nullptr, &error),
            LIVE_ERROR_INVALID_ARGUMENT);
  EXPECT_STREQ(error.message, "expected a duration above 0 s, found 0");
}

}  // namespace
}  // namespace live::test::capture
