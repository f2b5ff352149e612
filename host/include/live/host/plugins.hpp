// Finding and loading plugins at run time (Boost.DLL).
//
// Every shared library on the plugin path is tried, first in a child process (plugin_scan.hpp), so
// that one that crashes or hangs while it loads cannot take the host down. One that crashes, hangs,
// lacks the entry symbol, has another ABI major, refuses init(), declares inconsistent parameters,
// or offers an id that an earlier library already took is skipped with one line naming the file
// and why; the host goes on.
#ifndef LIVE_HOST_PLUGINS_HPP
#define LIVE_HOST_PLUGINS_HPP

#include <live/decision.h>
#include <live/device.h>
#include <live/entry.h>
#include <live/mcm.h>

#include "live/host/plugin_scan.hpp"

#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace live {

// The directories searched, in order: each --plugin-path, then LIVE_PLUGIN_PATH (colon
// separated), then the folder beside the program (<bin>/../lib/live/plugins: the build's, and an
// install's; also <bin>/../<libdir>/live/plugins when the install's libdir is another).
std::vector<std::filesystem::path> plugin_search_path(
    const std::vector<std::filesystem::path>& command_line_paths,
    const std::filesystem::path& program_path);

// The program's own path (/proc/self/exe on Linux).
std::filesystem::path current_program_path();

struct LoadedPlugin {
  std::filesystem::path file;
  const live_entry* entry = nullptr;
  const live_plugin_descriptor* descriptor = nullptr;
  const live_mcm_factory* mcm_factory = nullptr;            // NULL when it offers no MCM
  const live_decision_factory* decision_factory = nullptr;  // NULL when it offers no decision unit
  const live_device_factory* device_factory = nullptr;      // NULL when it reads no device
  std::vector<const live_mcm_descriptor*> mcms;
  std::vector<const live_decision_descriptor*> decision_units;
};

struct SkippedPlugin {
  std::filesystem::path file;
  std::string reason;
};

class PluginRegistry {
 public:
  PluginRegistry();  // scans with PluginScanSettings' defaults
  explicit PluginRegistry(PluginScanSettings scan);
  ~PluginRegistry();  // deinit() and unload every library, last loaded first
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Tries every *.so in `directory` (sorted by name, so the result does not depend on the file
  // system's order), or the file itself. A missing directory is noted when `explicit_path`.
  void load_path(const std::filesystem::path& path, bool explicit_path);
  void load_search_path(const std::vector<std::filesystem::path>& directories,
                        size_t explicit_count);

  // Loads one library (after its scan, when scanning); returns false and records why when it is
  // skipped.
  bool load_file(const std::filesystem::path& file);

  const std::vector<LoadedPlugin>& loaded() const { return loaded_; }
  const std::vector<SkippedPlugin>& skipped() const { return skipped_; }
  const std::vector<std::filesystem::path>& searched() const { return searched_; }

  struct McmRef {
    const LoadedPlugin* plugin = nullptr;
    const live_mcm_descriptor* descriptor = nullptr;
  };
  McmRef find_mcm(std::string_view id) const;
  // "pose, playback" (for messages).
  std::string mcm_ids() const;

 private:
  struct Library;
  // The scan's verdict on `file`: from the cache, else from a child process (then cached).
  PluginScanVerdict scan(const std::filesystem::path& file);
  // Loads and checks `file` in this process, calling `step` before each stage.
  bool load_in_process(const std::filesystem::path& file,
                       const std::function<void(const char*)>& step);

  PluginScanSettings scan_settings_;
  std::unique_ptr<PluginScanCache> scan_cache_;  // made on the first scan
  std::vector<LoadedPlugin> loaded_;
  std::vector<std::unique_ptr<Library>> libraries_;  // parallel to loaded_
  std::vector<SkippedPlugin> skipped_;
  std::vector<std::filesystem::path> searched_;
};

// Why a library cannot be a plugin, or empty when its entry, descriptors and parameter
// declarations are sound. Shared by the loader and the validator.
std::string check_entry(const live_entry* entry);
// Why a library could not be loaded, in the system loader's words.
std::string load_failure(const std::filesystem::path& file, const std::exception& boost_error);
std::string check_mcm_descriptor(const live_mcm_descriptor* descriptor);
std::string check_decision_descriptor(const live_decision_descriptor* descriptor);

}  // namespace live

#endif  // LIVE_HOST_PLUGINS_HPP
