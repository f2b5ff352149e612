// Replay files (replay.hpp): the documented format read back, what `live devices record` writes
// read back the same, and every malformed line refused at its line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "replay.hpp"

namespace live::capture {
namespace {

std::string data_file(const std::string& name) {
  return std::string(LIVE_CAPTURE_DATA_DIR) + "/" + name;
}

TEST(CaptureReplay, ReadsTheOldLayoutFixture) {
  Replay replay;
  std::string error;
  ASSERT_TRUE(load_replay(data_file("spacemouse_old_layout.replay"), replay, error)) << error;
  EXPECT_EQ(replay.kind, DeviceKind::spacemouse);
  EXPECT_EQ(replay.vendor, 0x046d);
  EXPECT_EQ(replay.product, 0xc626);
  EXPECT_EQ(replay.name, "3Dconnexion SpaceNavigator");
  ASSERT_EQ(replay.events.size(), 8u);
  const ReplayEvent& twist = replay.events[2];
  EXPECT_DOUBLE_EQ(twist.time, 0.5);
  EXPECT_EQ(twist.kind, EventKind::report);
  ASSERT_EQ(twist.size, 7u);
  const uint8_t expected[] = {0x02, 0x00, 0x00, 0x00, 0x00, 0x5e, 0x01};
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(replay.report(twist)[i], expected[i]) << i;
  EXPECT_EQ(replay.events[6].size, 2u);  // 03 01
}

TEST(CaptureReplay, ReadsTrackerReadingsAndNormalisesTheirQuaternions) {
  Replay replay;
  std::string error;
  ASSERT_TRUE(load_replay(data_file("tracker_two_sensors.replay"), replay, error)) << error;
  EXPECT_EQ(replay.kind, DeviceKind::tracker);
  EXPECT_EQ(replay.sensors, 2u);
  ASSERT_EQ(replay.events.size(), 5u);
  const ReplayEvent& turned = replay.events[3];
  EXPECT_EQ(turned.kind, EventKind::reading);
  EXPECT_EQ(turned.sensor, 1u);
  const double* v = replay.reading(turned);
  EXPECT_DOUBLE_EQ(v[0], 0.1);
  EXPECT_DOUBLE_EQ(v[1], 0.2);
  EXPECT_DOUBLE_EQ(v[2], 0.3);
  // 0.70710678 twice is a unit quaternion to 1e-8; it is made exactly one.
  EXPECT_NEAR(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6], 1.0, 1e-15);
  EXPECT_NEAR(v[3], std::sqrt(0.5), 1e-12);
}

TEST(CaptureReplay, ReadsUnplugAndReplugEvents) {
  Replay replay;
  std::string error;
  ASSERT_TRUE(load_replay(data_file("spacemouse_unplug.replay"), replay, error)) << error;
  ASSERT_EQ(replay.events.size(), 5u);
  EXPECT_EQ(replay.events[1].kind, EventKind::unplug);
  EXPECT_DOUBLE_EQ(replay.events[1].time, 1.0);
  EXPECT_EQ(replay.events[2].kind, EventKind::replug);
}

TEST(CaptureReplay, WhatTheRecorderWritesReadsBack) {
  const uint8_t report[] = {0x01, 0x5e, 0x01, 0x00, 0x00, 0xff, 0x7f};
  const std::string text = replay_header(DeviceKind::spacemouse, 0x256f, 0xc635,
                                         "3Dconnexion # Compact\n", "recorded from /dev/hidraw3") +
                           replay_report_line(0.0125, report, sizeof report) +
                           replay_event_line(0.5, EventKind::unplug) +
                           replay_event_line(0.75, EventKind::replug);
  Replay replay;
  std::string error;
  ASSERT_TRUE(parse_replay(text, "written", replay, error)) << error << "\n" << text;
  EXPECT_EQ(replay.vendor, 0x256f);
  EXPECT_EQ(replay.product, 0xc635);
  // '#' would start a comment and a line break end the line: both became spaces.
  EXPECT_EQ(replay.name, "3Dconnexion   Compact");
  ASSERT_EQ(replay.events.size(), 3u);
  EXPECT_DOUBLE_EQ(replay.events[0].time, 0.0125);
  ASSERT_EQ(replay.events[0].size, sizeof report);
  for (size_t i = 0; i < sizeof report; ++i)
    EXPECT_EQ(replay.report(replay.events[0])[i], report[i]);
  EXPECT_EQ(replay.events[1].kind, EventKind::unplug);
  EXPECT_EQ(replay.events[2].kind, EventKind::replug);
}

TEST(CaptureReplay, CommentsBlankLinesAndCrlfAreAccepted) {
  Replay replay;
  std::string error;
  ASSERT_TRUE(
      parse_replay("# a comment first\r\n\r\nlive-replay 1\r\ndevice spacemouse 256f c635"
                   "\r\n  0.5   report 03 01   # pressed\r\n",
                   "crlf", replay, error))
      << error;
  ASSERT_EQ(replay.events.size(), 1u);
  EXPECT_EQ(replay.events[0].size, 2u);
  EXPECT_TRUE(replay.name.empty());
}

struct BadReplay {
  const char* text;
  const char* message;  // the whole message, "file:line:column: ..."
};

class CaptureReplayRefuses : public ::testing::TestWithParam<BadReplay> {};

TEST_P(CaptureReplayRefuses, NamingTheLineAndColumn) {
  Replay replay;
  std::string error;
  EXPECT_FALSE(parse_replay(GetParam().text, "take.replay", replay, error));
  EXPECT_EQ(error, GetParam().message);
}

constexpr const char* kHead = "live-replay 1\ndevice spacemouse 256f c635 Compact\n";

INSTANTIATE_TEST_SUITE_P(
    Malformed, CaptureReplayRefuses,
    ::testing::Values(
        BadReplay{"", "take.replay:1:1: expected the header 'live-replay 1', found an empty file"},
        BadReplay{"live-replay 2\n",
                  "take.replay:1:1: expected the header 'live-replay 1' (a LIVE replay file, "
                  "version 1), found \"live-replay 2\""},
        BadReplay{"live-replay 1\n0.0 report 01\n",
                  "take.replay:2:1: expected the device line ('device KIND VENDOR PRODUCT "
                  "NAME') before the first event, found \"0.0\""},
        BadReplay{"live-replay 1\ndevice joystick 256f c635\n",
                  "take.replay:2:8: expected a device kind (spacemouse, tracker or hid), found "
                  "\"joystick\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256 c635\n",
                  "take.replay:2:19: expected a vendor id of 4 hex digits (256f), found \"256\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c63g\n",
                  "take.replay:2:24: expected a product id of 4 hex digits (c635), found "
                  "\"c63g\""},
        BadReplay{"live-replay 1\n",
                  "take.replay:1:14: expected a device line, found the end of "
                  "the file"},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\nsensors 2\n",
                  "take.replay:3:1: expected 'sensors' only for a tracker, found it for a "
                  "spacemouse"},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\nsensors 0\n",
                  "take.replay:3:9: expected a sensor count from 1 to 64, found \"0\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n0.5 report 01 zz\n",
                  "take.replay:3:15: expected a byte as 2 hex digits (0a), found \"zz\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n0.5 report\n",
                  "take.replay:3:11: expected the report's bytes in hex, found none"},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n-1 report 03 00\n",
                  "take.replay:3:1: expected a time in seconds (a number of 0 or more) or a "
                  "keyword, found \"-1\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n1 report 03 00\n0.5 report 03 00\n",
                  "take.replay:4:1: expected a time of 1 s or later (times never decrease), "
                  "found \"0.5\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n1 press 03\n",
                  "take.replay:3:3: expected an event (report, reading, unplug or replug), found "
                  "\"press\""},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n1 unplug\n2 unplug\n",
                  "take.replay:4:3: expected 'replug': the device is already unplugged"},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n1 replug\n",
                  "take.replay:3:3: expected 'unplug' first: the device is plugged in"},
        BadReplay{"live-replay 1\ndevice spacemouse 256f c635\n1 reading 0 0 0 0 0 0 0 1\n",
                  "take.replay:3:3: expected reports from a spacemouse, found a reading"},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\n1 report 01\n",
                  "take.replay:3:3: expected 'reading' events from a tracker, found a report"},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\n1 reading 1 0 0 0 0 0 0 1\n",
                  "take.replay:3:11: expected a sensor from 0 to 0 (the file has 1), found "
                  "\"1\""},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\n1 reading 0 0 0 0 0 0 0 2\n",
                  "take.replay:3:19: expected a unit quaternion qx qy qz qw, found one of "
                  "length 2"},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\n1 reading 0 0 nan 0 0 0 0 1\n",
                  "take.replay:3:15: expected a number, found \"nan\""},
        BadReplay{"live-replay 1\ndevice tracker 0f44 ff20\n1 reading 0 0 0 0 0 0 1\n",
                  "take.replay:3:24: expected 'TIME reading SENSOR x y z qx qy qz qw' (8 values "
                  "after 'reading'), found 7"}),
    [](const ::testing::TestParamInfo<BadReplay>& info) { return std::to_string(info.index); });

TEST(CaptureReplay, RefusesAReportLongerThanAHidReport) {
  std::string text = std::string(kHead) + "0 report";
  for (int i = 0; i < 65; ++i)
    text += " 00";
  Replay replay;
  std::string error;
  EXPECT_FALSE(parse_replay(text, "long.replay", replay, error));
  // "0 report " is 9 characters; the 65th byte starts at 10 + 64 * 3.
  EXPECT_EQ(error, "long.replay:3:" + std::to_string(10 + 64 * 3) +
                       ": expected at most 64 bytes in a report, found 65");
}

TEST(CaptureReplay, AMissingFileIsNamed) {
  Replay replay;
  std::string error;
  EXPECT_FALSE(load_replay("/no/such/take.replay", replay, error));
  EXPECT_EQ(error, "/no/such/take.replay: cannot be read (no such file, or no permission)");
}

}  // namespace
}  // namespace live::capture
