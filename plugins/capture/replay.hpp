// Replay files: what a device sent, with times, so that a capture task can run without the device
// and tests can run without hardware. `live devices record` writes them from a real device; they
// are plain text, so they can be written by hand from the documented report layouts too.
//
//   live-replay 1                                   # the format and its version, first
//   device spacemouse 256f c635 SpaceMouse Compact  # kind, vendor and product (hex), name
//   sensors 2                                       # trackers: how many sensors (default 1)
//   0.000 report 01 5e 01 00 00 00 00               # time (s), a raw HID report in hex
//   0.250 reading 1 0.1 1.2 0.3 0 0 0 1             # time, sensor, x y z (m), qx qy qz qw
//   1.000 unplug                                    # the device went away...
//   1.500 replug                                    # ...and came back
//
// Kinds: `spacemouse` (reports, parsed as spacemouse.hpp says), `tracker` (readings: a position
// and a unit quaternion per sensor, absolute, in LIVE's frame and units before position_scale)
// and `hid` (reports of a device LIVE does not drive; kept, not played). Times are seconds from
// the start of the replay (a task's START), never decreasing. `#` starts a comment; blank lines
// are ignored. A malformed file is refused with `file:line:column: expected ..., found ...`.
#ifndef LIVE_CAPTURE_REPLAY_HPP
#define LIVE_CAPTURE_REPLAY_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace live::capture {

inline constexpr uint32_t kMaxSensors = 64;
inline constexpr size_t kMaxReplayBytes = size_t{64} << 20;  // 64 MiB: far beyond a long take

enum class DeviceKind { spacemouse, tracker, hid };
const char* device_kind_name(DeviceKind kind);

enum class EventKind : uint8_t { report, reading, unplug, replug };

struct ReplayEvent {
  double time = 0.0;
  EventKind kind = EventKind::report;
  uint32_t sensor = 0;  // reading
  uint32_t offset = 0;  // report: into Replay::bytes; reading: into Replay::values (7 numbers)
  uint32_t size = 0;    // report: its bytes
};

struct Replay {
  std::string file;
  DeviceKind kind = DeviceKind::spacemouse;
  uint16_t vendor = 0, product = 0;
  std::string name;
  uint32_t sensors = 1;
  std::vector<ReplayEvent> events;
  std::vector<uint8_t> bytes;
  std::vector<double> values;

  const uint8_t* report(const ReplayEvent& event) const { return bytes.data() + event.offset; }
  const double* reading(const ReplayEvent& event) const { return values.data() + event.offset; }
};

// Reads `text` as a replay named `file` (for messages). On failure returns false with one
// message in `error`.
bool parse_replay(std::string_view text, const std::string& file, Replay& out, std::string& error);
// Reads the file (at most kMaxReplayBytes) and parses it.
bool load_replay(const std::string& path, Replay& out, std::string& error);

// What `live devices record` writes: the header, then one line per report or event.
std::string replay_header(DeviceKind kind, uint16_t vendor, uint16_t product,
                          const std::string& name, const std::string& comment);
std::string replay_report_line(double time, const uint8_t* data, size_t size);
std::string replay_event_line(double time, EventKind kind);  // unplug, replug

}  // namespace live::capture

#endif  // LIVE_CAPTURE_REPLAY_HPP
