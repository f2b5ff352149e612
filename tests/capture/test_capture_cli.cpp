// `live devices` and `live devices record` as a user runs them (the real plugins, and a fixture
// plugin with devices that exist only in it), a capture task run by `live run` from a replay, and
// the validator on capture.so.
#include "cli_test.hpp"

namespace live::test::cli {
namespace {

// Named for the suite, so that `ctest -R Capture` runs these too.
class CaptureCliTest : public CliTest {};

const fs::path kFakePlugins = LIVE_CAPTURE_TEST_PLUGIN_DIR;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string capture_data(const std::string& name) {
  return std::string(LIVE_CAPTURE_DATA_DIR) + "/" + name;
}

// The hidraw nodes of this machine (none on the test machine).
std::vector<std::string> hidraw_nodes() {
  std::vector<std::string> nodes;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator("/dev", error)) {
    if (entry.path().filename().string().rfind("hidraw", 0) == 0) nodes.push_back(entry.path());
  }
  return nodes;
}

TEST_F(CaptureCliTest, DevicesWithNoDeviceSaysSoAndSucceeds) {
  const ProcessResult result = live({"devices"});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> nodes = hidraw_nodes();
  if (nodes.empty()) {
    EXPECT_EQ(result.stdout_text,
              "No input devices found (asked org.live.capture (hidapi 0.13.1 (hidraw))).\n");
  } else {
    // A developer's machine: every hidraw node is listed.
    for (const std::string& node : nodes)
      EXPECT_TRUE(contains(result.stdout_text, node)) << node;
  }
}

TEST_F(CaptureCliTest, DevicesListsEachDeviceAndMarksThoseLiveDrives) {
  const ProcessResult result = live({"devices", "--plugin-path", kFakePlugins.string()});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_GE(lines.size(), 4u) << result.stdout_text;
  EXPECT_EQ(lines[0],
            "Input devices (asked org.live.test.fake-devices (fake devices 1.0), org.live.capture "
            "(hidapi 0.13.1 (hidraw))):");
  EXPECT_EQ(lines[1], "  vendor:product  usage page  path  name  LIVE drives it");
  EXPECT_EQ(lines[2],
            "  256f:c635  0x0001  fake:mouse-0  3Dconnexion SpaceMouse Compact  yes: 3D mouse "
            "(org.live.test.fake-devices)");
  EXPECT_EQ(lines[3], "  046d:c31c  0x0001  fake:keyboard-0  Logitech USB Keyboard  no");
  if (hidraw_nodes().empty()) {
    EXPECT_EQ(lines.size(), 5u);
    EXPECT_EQ(lines.back(), "2 devices, 1 that LIVE can drive.");
  }
}

TEST_F(CaptureCliTest, DevicesRecordWritesAReplayThatACaptureTaskPlays) {
  const ProcessResult result = live({"devices", "record", "fake:mouse-0", "take.replay",
                                     "--seconds", "2", "--plugin-path", kFakePlugins.string()});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_EQ(result.stdout_text, "Recorded 3 reports of fake:mouse-0 into take.replay\n");
  EXPECT_TRUE(contains(result.stderr_text,
                       "Recording fake:mouse-0 (3Dconnexion SpaceMouse Compact) for 2 s into "
                       "take.replay..."))
      << result.stderr_text;
  // The fixture recorded a full twist from 0 to 2 s: a capture task that replays it turns the
  // Hips by 2 s * 90 deg/s = 180 degrees about -Y, ending at a half turn.
  write_file(work() / "tasks.json",
             R"({"tasks": [{"id": "mouse", "mcm": "capture", "bones": ["Hips"], "start": 0,
                 "end": 3, "params": {"replay": ")" +
                 (work() / "take.replay").string() + R"("}}]})");
  live_ok({"run", "-q", "--tasks", "tasks.json", "--duration", "3", "--dump-poses", "poses.csv",
           "-o", "out"});
  const PoseTable poses = read_poses(work() / "poses.csv");
  const glm::dquat turned(poses.at(75, "Hips").q);
  // A half turn about -Y: (x, y, z, w) = (0, -1, 0, 0), up to sign; at 2.5 s the twist is over.
  EXPECT_NEAR(std::fabs(turned.y), 1.0, 1e-4) << turned.x << " " << turned.y << " " << turned.w;
}

TEST_F(CaptureCliTest, DevicesRecordOfAPathThatDoesNotExistFails) {
  const ProcessResult result = live({"devices", "record", "/dev/no-such-hidraw", "take.replay"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_TRUE(contains(result.stderr_text,
                       "error: live devices record: no input device at '/dev/no-such-hidraw': "))
      << result.stderr_text;
  EXPECT_FALSE(fs::exists(work() / "take.replay"));
  // A device the fixture does not have, through its plugin.
  const ProcessResult fake = live(
      {"devices", "record", "fake:mouse-9", "take.replay", "--plugin-path", kFakePlugins.string()});
  EXPECT_EQ(fake.exit_code, 1) << fake.describe();
}

TEST_F(CaptureCliTest, DevicesUsageErrors) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"devices", "record", "fake:mouse-0"},
                                             {"devices", "record", "a", "b", "c"},
                                             {"devices", "record", "a", "b", "--seconds", "0"},
                                             {"devices", "record", "a", "b", "--seconds", "nan"},
                                             {"devices", "list"},
                                             {"devices", "--seconds", "3"},
                                             {"devices", "--frobnicate"}}) {
    const ProcessResult result = live(args);
    EXPECT_EQ(result.exit_code, 2) << result.describe();
    EXPECT_FALSE(result.stderr_text.empty());
  }
}

TEST_F(CaptureCliTest, ACaptureTaskRunsFromATaskFileAndRefusesABadReplayAtItsPlace) {
  write_file(work() / "tasks.json",
             R"({"tasks": [{"id": "mouse", "mcm": "capture", "bones": ["Hips"], "start": 0,
                 "end": 4, "params": {"replay": ")" +
                 capture_data("bad_report_byte.replay") + R"("}}]})");
  const ProcessResult result = live({"run", "-q", "--tasks", "tasks.json", "-o", "out"});
  EXPECT_EQ(result.exit_code, 1) << result.describe();
  EXPECT_EQ(result.stderr_text,
            "error: tasks.json: tasks[0].params.replay: MCM 'capture' refused: " +
                capture_data("bad_report_byte.replay") +
                ":3:20: expected a byte as 2 hex digits (0a), found \"zz\"\n");
}

// A capture task's `save` (through live.host.recording/1): `live run` writes the recorded clip
// when the run ends, with the other outputs, and it reads back as a clip of that name.
TEST_F(CaptureCliTest, ARecordingACaptureTaskSavesIsWrittenWhenTheRunEnds) {
  write_file(work() / "tasks.json",
             R"({"tasks": [{"id": "mouse", "mcm": "capture", "bones": ["Hips"], "start": 0,
                 "end": 2, "params": {"replay": ")" +
                 capture_data("spacemouse_old_layout.replay") +
                 R"(", "record": "take", "save": "take.glb"}}]})");
  const ProcessResult run =
      live_ok({"run", "-q", "--tasks", "tasks.json", "--duration", "3", "-o", "out"});
  EXPECT_TRUE(contains(run.stdout_text, "take.glb")) << run.stdout_text;
  ASSERT_TRUE(fs::exists(work() / "take.glb"));
  const ProcessResult info = live_ok({"clip", "info", "take.glb"});
  EXPECT_TRUE(contains(info.stdout_text, "take")) << info.stdout_text;
}

TEST_F(CaptureCliTest, CapturePassesTheValidator) {
  const ProcessResult result =
      live({"plugin", "validate", (plugin_dir() / "capture.so").string(), "--verbose"});
  EXPECT_EQ(result.exit_code, 0) << result.describe();
  const std::vector<std::string> lines = lines_of(result.stdout_text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("PASSED: ", 0), 0u) << result.stdout_text;
  EXPECT_FALSE(contains(result.stdout_text, "  FAIL ")) << result.stdout_text;
}

}  // namespace
}  // namespace live::test::cli
