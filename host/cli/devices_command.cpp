// `live devices`: the input devices the plugins see (through their live.device-factory/1), and
// which of them LIVE can drive; `live devices record DEVICE FILE`: a device's raw reports saved
// with their times, for a plugin's replay source to play later without the device. The host
// knows no device itself: every plugin that offers the factory is asked.
#include <live/cpp/params.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "commands.hpp"

namespace live::cli {

namespace po = boost::program_options;

namespace {

constexpr double kDefaultSeconds = 10.0;
constexpr double kMaxSeconds = 24.0 * 3600.0;

constexpr const char* kUsage = R"(Usage: live devices [options]
       live devices record DEVICE FILE [--seconds S] [options]

Lists the input devices the plugins see (vendor and product ids, HID usage page, path, name) and
marks those LIVE can drive. `record` saves the raw reports of DEVICE (a path from the list) with
their times into FILE, which a capture task plays with its `replay` parameter.

Options)";

// One device as one plugin listed it.
struct Listed {
  uint16_t vendor_id = 0, product_id = 0, usage_page = 0, usage = 0;
  std::string path, manufacturer, product, serial, kind;
  bool supported = false;
  const LoadedPlugin* plugin = nullptr;
};

struct Visit {
  std::vector<Listed>* devices;
  const LoadedPlugin* plugin;
};

void visit_device(void* user_data, const live_device_info* device) {
  if (user_data == nullptr || device == nullptr) return;
  auto* visit = static_cast<Visit*>(user_data);
  auto text = [](const char* s) { return std::string(s != nullptr ? s : ""); };
  Listed listed;
  listed.vendor_id = device->vendor_id;
  listed.product_id = device->product_id;
  listed.usage_page = device->usage_page;
  listed.usage = device->usage;
  listed.path = text(device->path);
  listed.manufacturer = text(device->manufacturer);
  listed.product = text(device->product);
  listed.serial = text(device->serial);
  listed.kind = text(device->kind);
  listed.supported = device->supported;
  listed.plugin = visit->plugin;
  visit->devices->push_back(std::move(listed));
}

std::string hex4(uint16_t value) {
  char text[8];
  std::snprintf(text, sizeof text, "%04x", value);
  return text;
}

// Every device every plugin lists; a plugin whose listing fails is named on standard error.
std::vector<Listed> list_devices(const PluginRegistry& plugins, std::vector<std::string>& asked) {
  std::vector<Listed> devices;
  for (const LoadedPlugin& plugin : plugins.loaded()) {
    const live_device_factory* factory = plugin.device_factory;
    if (factory == nullptr) continue;
    const std::string backend = factory->backend != nullptr ? factory->backend : "";
    asked.push_back(std::string(plugin.descriptor->id) +
                    (backend.empty() ? "" : " (" + backend + ")"));
    Visit visit{&devices, &plugin};
    live_error error{};
    if (factory->enumerate(factory, &visit_device, &visit, &error) != LIVE_OK) {
      std::cerr << "warning: " << plugin.descriptor->id << " could not list its devices: "
                << (error.message[0] != '\0' ? error.message : "no reason given") << "\n";
    }
  }
  return devices;
}

std::string joined(const std::vector<std::string>& texts) {
  std::string out;
  for (const std::string& text : texts)
    out += (out.empty() ? "" : ", ") + text;
  return out;
}

std::string name_of(const Listed& device) {
  std::string name = device.manufacturer;
  if (!device.product.empty()) name += (name.empty() ? "" : " ") + device.product;
  return name.empty() ? "(no name)" : name;
}

int list_command(const PluginRegistry& plugins) {
  std::vector<std::string> asked;
  const std::vector<Listed> devices = list_devices(plugins, asked);
  if (asked.empty()) {
    std::cout << "No loaded plugin reads input devices (none offers " << LIVE_DEVICE_FACTORY_ID
              << ").\n";
    return kExitOk;
  }
  // One row per path: several plugins may list the same device, and any of them may drive it.
  struct Row {
    const Listed* device;
    std::vector<std::string> drivers;
  };
  std::vector<Row> rows;
  for (const Listed& device : devices) {
    Row* row = nullptr;
    for (Row& other : rows)
      if (other.device->path == device.path) row = &other;
    if (row == nullptr) {
      rows.push_back(Row{&device, {}});
      row = &rows.back();
    }
    if (device.supported) {
      row->drivers.push_back(device.kind.empty()
                                 ? std::string(device.plugin->descriptor->id)
                                 : device.kind + " (" + device.plugin->descriptor->id + ")");
    }
  }
  if (rows.empty()) {
    std::cout << "No input devices found (asked " << joined(asked) << ").\n";
    return kExitOk;
  }
  size_t drivable = 0;
  std::cout << "Input devices (asked " << joined(asked) << "):\n";
  std::cout << "  vendor:product  usage page  path  name  LIVE drives it\n";
  for (const Row& row : rows) {
    const Listed& d = *row.device;
    std::cout << "  " << hex4(d.vendor_id) << ":" << hex4(d.product_id) << "  "
              << (d.usage_page != 0 ? "0x" + hex4(d.usage_page) : std::string("unknown")) << "  "
              << d.path << "  " << name_of(d) << "  "
              << (row.drivers.empty() ? std::string("no") : "yes: " + joined(row.drivers)) << "\n";
    if (!row.drivers.empty()) ++drivable;
  }
  std::cout << rows.size() << (rows.size() == 1 ? " device" : " devices") << ", " << drivable
            << " that LIVE can drive.\n";
  return kExitOk;
}

int record_command(const PluginRegistry& plugins, const std::string& device_path,
                   const std::string& file, double seconds) {
  std::vector<std::string> asked;
  const std::vector<Listed> devices = list_devices(plugins, asked);
  if (asked.empty()) {
    std::cerr << "error: live devices record: no loaded plugin reads input devices (none offers "
              << LIVE_DEVICE_FACTORY_ID << ")\n";
    return kExitFailure;
  }
  // The plugin that drives the device records it; else any plugin that lists it.
  const Listed* chosen = nullptr;
  for (const Listed& device : devices) {
    if (device.path != device_path) continue;
    if (chosen == nullptr || (device.supported && !chosen->supported)) chosen = &device;
  }
  if (chosen == nullptr) {
    std::cerr << "error: live devices record: no input device at '" << device_path << "': "
              << (devices.empty() ? std::string("no device is connected")
                                  : "it is not among the " + std::to_string(devices.size()) +
                                        " devices `live devices` lists")
              << " (asked " << joined(asked) << ")\n";
    return kExitFailure;
  }
  const live_device_factory* factory = chosen->plugin->device_factory;
  std::cerr << "Recording " << device_path << " (" << name_of(*chosen) << ") for "
            << sdk::format_number(seconds) << " s into " << file << "...\n";
  uint64_t reports = 0;
  live_error error{};
  if (factory->record(factory, device_path.c_str(), file.c_str(), seconds, &reports, &error) !=
      LIVE_OK) {
    std::cerr << "error: live devices record: " << chosen->plugin->descriptor->id << ": "
              << (error.message[0] != '\0' ? error.message : "recording failed, no reason given")
              << "\n";
    return kExitFailure;
  }
  std::cout << "Recorded " << reports << (reports == 1 ? " report" : " reports") << " of "
            << device_path << " into " << file << "\n";
  return kExitOk;
}

}  // namespace

int devices_command(const std::vector<std::string>& args) {
  std::vector<std::string> plugin_paths;
  std::vector<std::string> words;
  double seconds = kDefaultSeconds;
  po::options_description described(kUsage);
  described.add_options()("help,h", "this help")(
      "seconds", po::value(&seconds), "record: how long to record, in seconds (default 10)")(
      "plugin-path", po::value(&plugin_paths)->composing(),
      "a folder (or file) of plugins, searched first; repeatable");
  po::options_description hidden;
  hidden.add_options()("word", po::value(&words)->composing());
  po::options_description all;
  all.add(described).add(hidden);
  po::positional_options_description positional;
  positional.add("word", -1);
  po::variables_map values;
  try {
    po::store(po::command_line_parser(args).options(all).positional(positional).run(), values);
    po::notify(values);
  } catch (const po::error& e) {
    std::cerr << "live devices: " << e.what() << "\n\n" << described;
    return kExitUsage;
  }
  if (values.count("help")) {
    std::cout << described;
    return kExitOk;
  }
  const bool record = !words.empty() && words.front() == "record";
  if (!record && !words.empty()) {
    std::cerr << "live devices: unexpected argument '" << words.front()
              << "'; expected `live devices` or `live devices record DEVICE FILE`\n";
    return kExitUsage;
  }
  if (record && words.size() != 3) {
    std::cerr << "live devices record: expected DEVICE and FILE, found "
              << (words.size() < 3 ? "fewer" : "more") << " arguments\n\n"
              << described;
    return kExitUsage;
  }
  if (!record && values.count("seconds")) {
    std::cerr << "live devices: --seconds goes with `live devices record`\n";
    return kExitUsage;
  }
  if (record && !(std::isfinite(seconds) && seconds > 0.0 && seconds <= kMaxSeconds)) {
    std::cerr << "live devices record: --seconds: expected a duration in (0, "
              << sdk::format_number(kMaxSeconds) << "] s, found " << sdk::format_number(seconds)
              << "\n";
    return kExitUsage;
  }
  PluginRegistry plugins;
  load_plugins(plugins, plugin_paths, true);
  if (!record) return list_command(plugins);
  return record_command(plugins, words[1], words[2], seconds);
}

}  // namespace live::cli
