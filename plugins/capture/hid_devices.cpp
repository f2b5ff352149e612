#include "hid_devices.hpp"

#include <hidapi.h>
#include <live/common.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace live::capture {

namespace {

using Clock = std::chrono::steady_clock;

std::mutex& hid_mutex() {
  static std::mutex mutex;
  return mutex;
}

// hidapi's strings are wchar_t, which is UTF-32 on Linux.
std::string utf8_of(const wchar_t* text) {
  std::string out;
  if (text == nullptr) return out;
  for (; *text != 0; ++text) {
    const uint32_t c = static_cast<uint32_t>(*text);
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xc0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xe0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    } else if (c < 0x110000) {
      out += static_cast<char>(0xf0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (c & 0x3f));
    }
  }
  return out;
}

std::string hid_failure(hid_device* device) {
  const wchar_t* why = hid_error(device);
  const std::string text = utf8_of(why);
  return text.empty() ? "hidapi gave no reason" : text;
}

// The 3D mouse to open for `selector`, preferring the multi-axis controller interface (usage page
// 1, usage 8) of a device that has several.
const HidDevice* choose(const std::vector<HidDevice>& devices, const std::string& selector) {
  const HidDevice* chosen = nullptr;
  for (const HidDevice& device : devices) {
    if (!device.supported || !selects(selector, device)) continue;
    const bool controller = device.usage_page == 0x01 && device.usage == 0x08;
    if (chosen == nullptr || (controller && !(chosen->usage_page == 1 && chosen->usage == 8)))
      chosen = &device;
  }
  return chosen;
}

void copy_text(LiveEvent& event, const std::string& text) {
  const size_t size = std::min(text.size(), sizeof event.data - 1);
  std::memcpy(event.data, text.data(), size);
  event.data[size] = 0;
  event.size = static_cast<uint8_t>(size);
}

}  // namespace

bool hid_layer_init() {
  std::lock_guard<std::mutex> lock(hid_mutex());
  return hid_init() == 0;
}

void hid_layer_exit() {
  std::lock_guard<std::mutex> lock(hid_mutex());
  hid_exit();
}

const std::string& hid_layer_name() {
  static const std::string name = std::string("hidapi ") + hid_version_str() + " (hidraw)";
  return name;
}

std::string HidDevice::name() const {
  std::string text = manufacturer;
  std::string model = product_name;
  if (model.empty() && supported) model = spacemouse_model(vendor, product);
  if (!model.empty()) text += (text.empty() ? "" : " ") + model;
  return text.empty() ? "HID device " + path : text;
}

bool enumerate_hid(std::vector<HidDevice>& devices, std::string& error) {
  devices.clear();
  std::lock_guard<std::mutex> lock(hid_mutex());
  hid_device_info* list = hid_enumerate(0, 0);
  // NULL is also "no device": hidapi says which only through hid_error(NULL).
  if (list == nullptr) {
    const std::string why = utf8_of(hid_error(nullptr));
    if (!why.empty() && why != "Success" && why.find("No HID devices") == std::string::npos) {
      error = "hidapi could not list the devices: " + why;
      return false;
    }
    return true;
  }
  for (const hid_device_info* info = list; info != nullptr; info = info->next) {
    HidDevice device;
    device.vendor = info->vendor_id;
    device.product = info->product_id;
    device.usage_page = info->usage_page;
    device.usage = info->usage;
    device.path = info->path != nullptr ? info->path : "";
    device.manufacturer = utf8_of(info->manufacturer_string);
    device.product_name = utf8_of(info->product_string);
    device.serial = utf8_of(info->serial_number);
    device.supported = is_spacemouse(device.vendor, device.product);
    devices.push_back(std::move(device));
  }
  hid_free_enumeration(list);
  return true;
}

bool selector_is_valid(const std::string& selector, std::string& why) {
  if (selector.empty() || selector[0] == '/') return true;
  const bool ids = selector.size() == 9 && selector[4] == ':' &&
                   std::all_of(selector.begin(), selector.end(), [](char c) {
                     return c == ':' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') ||
                            (c >= 'A' && c <= 'F');
                   });
  if (ids) return true;
  why =
      "expected a device path (\"/dev/hidraw3\", as `live devices` lists them) or "
      "vendor:product in hex (\"256f:c635\"), found \"" +
      selector + "\"";
  return false;
}

bool selects(const std::string& selector, const HidDevice& device) {
  if (selector.empty()) return true;
  if (selector[0] == '/') return selector == device.path;
  unsigned vendor = 0, product = 0;
  if (std::sscanf(selector.c_str(), "%4x:%4x", &vendor, &product) != 2) return false;
  return vendor == device.vendor && product == device.product;
}

int32_t record_hid(const std::string& path, const std::string& file, double seconds,
                   uint64_t& reports, std::string& error) {
  reports = 0;
  std::vector<HidDevice> devices;
  if (!enumerate_hid(devices, error)) return LIVE_ERROR_FAILED;
  const auto found = std::find_if(devices.begin(), devices.end(),
                                  [&](const HidDevice& d) { return d.path == path; });
  if (found == devices.end()) {
    error = "no HID device at '" + path + "' (hidapi sees " + std::to_string(devices.size()) +
            (devices.size() == 1 ? " device" : " devices") + ")";
    return LIVE_ERROR_NOT_FOUND;
  }
  const HidDevice device = *found;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = file + ": cannot be written";
    return LIVE_ERROR_FAILED;
  }
  hid_device* handle = nullptr;
  {
    std::lock_guard<std::mutex> lock(hid_mutex());
    handle = hid_open_path(path.c_str());
    if (handle == nullptr) {
      error = "cannot open " + path + ": " + hid_failure(nullptr) +
              " (is it readable by this user? a udev rule may be needed)";
      return LIVE_ERROR_FAILED;
    }
  }
  out << replay_header(device.supported ? DeviceKind::spacemouse : DeviceKind::hid, device.vendor,
                       device.product, device.name(),
                       "recorded by `live devices record` from " + path);
  const Clock::time_point begin = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - begin).count(); };
  uint8_t buffer[kMaxReportSize];
  while (elapsed() < seconds) {
    const int wait_ms = static_cast<int>(std::clamp((seconds - elapsed()) * 1000.0, 1.0, 100.0));
    if (handle == nullptr) {
      // Unplugged: look for it again now and then until the time is up.
      std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      std::lock_guard<std::mutex> lock(hid_mutex());
      handle = hid_open_path(path.c_str());
      if (handle != nullptr) out << replay_event_line(elapsed(), EventKind::replug);
      continue;
    }
    const int read = hid_read_timeout(handle, buffer, sizeof buffer, wait_ms);
    if (read > 0) {
      out << replay_report_line(elapsed(), buffer, static_cast<size_t>(read));
      ++reports;
    } else if (read < 0) {
      out << replay_event_line(elapsed(), EventKind::unplug);
      std::lock_guard<std::mutex> lock(hid_mutex());
      hid_close(handle);
      handle = nullptr;
    }
  }
  if (handle != nullptr) {
    std::lock_guard<std::mutex> lock(hid_mutex());
    hid_close(handle);
  }
  out.close();
  if (!out) {
    error = file + ": writing failed";
    return LIVE_ERROR_FAILED;
  }
  return LIVE_OK;
}

// A second of reports per task at the devices' 60 to 125 reports a second, with room to spare.
constexpr size_t kQueueCapacity = 512;
constexpr double kSearchInterval = 1.0;  // seconds between looks for a missing device
constexpr int kReadTimeoutMs = 50;       // how soon the thread sees that it must stop

HidReader::HidReader(std::string selector)
    : selector_(std::move(selector)), queue_(kQueueCapacity) {}

HidReader::~HidReader() {
  stop_.store(true);
  { std::lock_guard<std::mutex> lock(wake_mutex_); }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  close();
}

bool HidReader::start(std::string& said) {
  const bool opened = open(said);
  thread_ = std::thread([this] { run(); });
  return opened;
}

bool HidReader::open(std::string& said) {
  std::vector<HidDevice> devices;
  std::string error;
  if (!enumerate_hid(devices, error)) {
    said = error;
    return false;
  }
  const HidDevice* chosen = choose(devices, selector_);
  if (chosen == nullptr) {
    said = "no 3D mouse" + (selector_.empty() ? std::string() : " matching '" + selector_ + "'") +
           " is connected (hidapi sees " + std::to_string(devices.size()) +
           (devices.size() == 1 ? " HID device)" : " HID devices)");
    return false;
  }
  std::lock_guard<std::mutex> lock(hid_mutex());
  device_ = hid_open_path(chosen->path.c_str());
  if (device_ == nullptr) {
    said = chosen->name() + " (" + chosen->path + ") cannot be opened: " + hid_failure(nullptr);
    return false;
  }
  said = chosen->name() + " (" + chosen->path + ")";
  LiveEvent event;
  event.kind = EventKind::replug;
  copy_text(event, said);
  queue_.push(event);
  return true;
}

void HidReader::close() {
  if (device_ == nullptr) return;
  std::lock_guard<std::mutex> lock(hid_mutex());
  hid_close(device_);
  device_ = nullptr;
}

bool HidReader::wait(double seconds) {
  std::unique_lock<std::mutex> lock(wake_mutex_);
  return !wake_.wait_for(lock, std::chrono::duration<double>(seconds),
                         [this] { return stop_.load(); });
}

void HidReader::run() {
  LiveEvent event;
  while (!stop_.load()) {
    if (device_ == nullptr) {
      if (!wait(kSearchInterval)) return;
      std::string said;
      open(said);
      continue;
    }
    const int read = hid_read_timeout(device_, event.data, sizeof event.data, kReadTimeoutMs);
    if (read > 0) {
      event.kind = EventKind::report;
      event.size = static_cast<uint8_t>(read);
      queue_.push(event);
    } else if (read < 0) {
      close();
      LiveEvent gone;
      gone.kind = EventKind::unplug;
      queue_.push(gone);
    }
  }
}

}  // namespace live::capture
