// The live device layer: HID devices through hidapi (its hidraw back end). Listing what is plugged
// in, recording a device's raw reports into a replay file, and reading a 3D mouse for a task on a
// thread of its own, so that evaluate() never waits for the device.
//
// hidapi keeps global state (its last error, udev), so every call other than reading an open
// device goes through one lock of the plugin's.
#ifndef LIVE_CAPTURE_HID_DEVICES_HPP
#define LIVE_CAPTURE_HID_DEVICES_HPP

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "event_queue.hpp"
#include "replay.hpp"
#include "spacemouse.hpp"

struct hid_device_;

namespace live::capture {

// hid_init() / hid_exit(), from the plugin's init() and deinit().
bool hid_layer_init();
void hid_layer_exit();
// "hidapi 0.13.1 (hidraw)".
const std::string& hid_layer_name();

struct HidDevice {
  uint16_t vendor = 0, product = 0, usage_page = 0, usage = 0;
  std::string path, manufacturer, product_name, serial;
  bool supported = false;    // a 3D mouse LIVE drives
  std::string name() const;  // "3Dconnexion SpaceMouse Compact"
};

// Every HID device hidapi sees now. False, with the reason, when hidapi itself failed.
bool enumerate_hid(std::vector<HidDevice>& devices, std::string& error);

// Whether `selector` names the device: "" any 3D mouse, a path ("/dev/hidraw3"), or
// "vendor:product" in hex ("256f:c635").
bool selects(const std::string& selector, const HidDevice& device);
// Whether `selector` is well formed, else why not.
bool selector_is_valid(const std::string& selector, std::string& why);

// `live devices record`: the reports of the device at `path` for `seconds`, into `file` as a
// replay. Returns a live_status and the message.
int32_t record_hid(const std::string& path, const std::string& file, double seconds,
                   uint64_t& reports, std::string& error);

// What the reader thread tells the task, through the queue.
struct LiveEvent {
  EventKind kind = EventKind::report;  // report, unplug, replug (a device is open: `data` names it)
  uint8_t size = 0;
  uint8_t data[kMaxReportSize] = {};
};

// Reads one 3D mouse for one task. The device is looked for once in start() (so that a task can
// say at once that none is there), then again every second on the thread until one comes; a
// device that stops answering is closed and looked for again the same way.
class HidReader {
 public:
  explicit HidReader(std::string selector);
  ~HidReader();  // stops the thread (at once: it waits on a condition or for 50 ms of reading)
  HidReader(const HidReader&) = delete;
  HidReader& operator=(const HidReader&) = delete;

  // Looks for the device and starts the thread. Returns whether a device was opened; `said` is
  // its name, or why there is none.
  bool start(std::string& said);

  // Consumer side (evaluate): calls `each(const LiveEvent&)` for every pending event.
  template <class Each>
  void drain(Each&& each) {
    LiveEvent event;
    while (queue_.pop(event))
      each(event);
  }
  uint64_t dropped() const { return queue_.dropped(); }

 private:
  bool open(std::string& said);  // on the caller's thread; pushes a replug event when it opens
  void run();
  void close();
  bool wait(double seconds);  // false when asked to stop

  std::string selector_;
  EventQueue<LiveEvent> queue_;
  hid_device_* device_ = nullptr;  // the thread's once started
  std::thread thread_;
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false};
};

}  // namespace live::capture

#endif  // LIVE_CAPTURE_HID_DEVICES_HPP
