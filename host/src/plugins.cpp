#include "live/host/plugins.hpp"

#include <dlfcn.h>

#include <live/cpp/params.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <set>
#include <system_error>

// Debian's Boost 1.74: Boost.DLL over std::filesystem, so that Boost.Filesystem is not needed.
#define BOOST_DLL_USE_STD_FS
#include <boost/dll/shared_library.hpp>

// Where an install puts the plugins, relative to its prefix (CMAKE_INSTALL_LIBDIR/live/plugins).
#ifndef LIVE_INSTALL_PLUGIN_RELDIR
#define LIVE_INSTALL_PLUGIN_RELDIR "lib/live/plugins"
#endif

namespace live {

namespace fs = std::filesystem;

namespace {
// The first revision of the decision factory, whose handle_order took the normalised text alone.
constexpr const char* kRetiredDecisionFactoryId = "live.decision-factory/1";
}  // namespace

struct PluginRegistry::Library {
  boost::dll::shared_library library;
  const live_entry* entry = nullptr;
  bool initialised = false;
};

fs::path current_program_path() {
  std::error_code error;
  fs::path path = fs::read_symlink("/proc/self/exe", error);
  return error ? fs::path() : path;
}

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& command_line_paths,
                                         const fs::path& program_path) {
  std::vector<fs::path> paths = command_line_paths;
  if (const char* variable = std::getenv("LIVE_PLUGIN_PATH")) {
    std::string text = variable;
    size_t begin = 0;
    while (begin <= text.size()) {
      size_t end = text.find(':', begin);
      if (end == std::string::npos) end = text.size();
      if (end > begin) paths.emplace_back(text.substr(begin, end - begin));
      begin = end + 1;
    }
  }
  // Found from the program's own place, so that a moved install and the build tree both work:
  // the build puts plugins in <bin>/../lib/live/plugins, an install in <prefix>/<libdir>/...
  if (!program_path.empty()) {
    const fs::path prefix = program_path.parent_path().parent_path();
    paths.push_back(prefix / "lib" / "live" / "plugins");
    if (fs::path(LIVE_INSTALL_PLUGIN_RELDIR) != fs::path("lib/live/plugins")) {
      paths.push_back(prefix / LIVE_INSTALL_PLUGIN_RELDIR);
    }
  }
  return paths;
}

std::string load_failure(const fs::path& file, const std::exception& boost_error) {
  // Boost.DLL wraps the loader's message and appends an unrelated errno text ("Bad file
  // descriptor"); the loader itself says it best, so ask it again.
  if (void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    ::dlclose(handle);
    return boost_error.what();
  }
  const char* why = ::dlerror();
  return why != nullptr ? why : boost_error.what();
}

std::string check_entry(const live_entry* entry) {
  if (entry == nullptr) return "its live_plugin_entry symbol is NULL";
  if (!live_version_is_compatible(entry->abi_version)) {
    return "it was built for LIVE ABI " + std::to_string(entry->abi_version.major) + "." +
           std::to_string(entry->abi_version.minor) + ", this host speaks ABI " +
           std::to_string(LIVE_ABI_VERSION_MAJOR) + ".x";
  }
  if (entry->init == nullptr || entry->deinit == nullptr || entry->get_factory == nullptr) {
    return "its entry lacks init, deinit or get_factory";
  }
  const live_plugin_descriptor* d = entry->descriptor;
  if (d == nullptr) return "its entry has no descriptor";
  if (d->id == nullptr || d->id[0] == '\0') return "its descriptor has no id";
  if (d->name == nullptr || d->name[0] == '\0') return "its descriptor has no name";
  if (d->version == nullptr || d->version[0] == '\0') return "its descriptor has no version";
  return "";
}

// Ids must read well on a command line (`--decision json`) and in file names.
static bool is_plugin_id(std::string_view id) {
  return !id.empty() && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
  });
}

std::string check_decision_descriptor(const live_decision_descriptor* descriptor) {
  if (descriptor == nullptr) return "a decision unit descriptor is NULL";
  const std::string id = descriptor->id != nullptr ? descriptor->id : "";
  if (id.empty()) return "a decision unit descriptor has no id";
  if (!is_plugin_id(id)) return "decision unit id '" + id + "' may hold only a-z, 0-9, _, . and -";
  if (!live_version_is_compatible(descriptor->abi_version)) {
    return "decision unit '" + id + "' was built for ABI " +
           std::to_string(descriptor->abi_version.major);
  }
  if (descriptor->name == nullptr || descriptor->name[0] == '\0') {
    return "decision unit '" + id + "' has no name";
  }
  if (descriptor->file_extension == nullptr) {
    return "decision unit '" + id + "' has no file_extension (\"\" for a unit without scripts)";
  }
  return "";
}

std::string check_mcm_descriptor(const live_mcm_descriptor* descriptor) {
  if (descriptor == nullptr) return "an MCM descriptor is NULL";
  const std::string id = descriptor->id != nullptr ? descriptor->id : "";
  if (id.empty()) return "an MCM descriptor has no id";
  if (!is_plugin_id(id)) return "MCM id '" + id + "' may hold only a-z, 0-9, _, . and -";
  if (!live_version_is_compatible(descriptor->abi_version)) {
    return "MCM '" + id + "' was built for ABI " + std::to_string(descriptor->abi_version.major);
  }
  if (descriptor->name == nullptr || descriptor->name[0] == '\0') {
    return "MCM '" + id + "' has no name";
  }
  if (descriptor->param_count > 0 && descriptor->params == nullptr) {
    return "MCM '" + id + "' declares parameters but gives none";
  }
  std::set<std::string> ids;
  for (uint32_t i = 0; i < descriptor->param_count; ++i) {
    live_error error{};
    if (sdk::check_param_info(descriptor->params[i], &error) != LIVE_OK) {
      return "MCM '" + id + "': " + error.message;
    }
    if (!ids.insert(descriptor->params[i].id).second) {
      return "MCM '" + id + "' declares parameter '" + descriptor->params[i].id + "' twice";
    }
  }
  return "";
}

PluginRegistry::PluginRegistry() = default;

PluginRegistry::PluginRegistry(PluginScanSettings scan) : scan_settings_(std::move(scan)) {}

PluginRegistry::~PluginRegistry() {
  for (size_t i = libraries_.size(); i > 0; --i) {
    Library& library = *libraries_[i - 1];
    if (library.initialised) library.entry->deinit();
  }
  libraries_.clear();  // unloads, last loaded first
}

void PluginRegistry::load_search_path(const std::vector<fs::path>& directories,
                                      size_t explicit_count) {
  for (size_t i = 0; i < directories.size(); ++i)
    load_path(directories[i], i < explicit_count);
}

void PluginRegistry::load_path(const fs::path& path, bool explicit_path) {
  std::error_code error;
  const fs::path canonical = fs::weakly_canonical(path, error);
  const fs::path& key = error ? path : canonical;
  if (std::find(searched_.begin(), searched_.end(), key) != searched_.end()) return;
  if (fs::is_regular_file(key, error)) {
    searched_.push_back(key);
    load_file(key);
    return;
  }
  if (!fs::is_directory(key, error)) {
    if (explicit_path) skipped_.push_back({path, "no such file or directory"});
    return;
  }
  searched_.push_back(key);
  std::vector<fs::path> files;
  for (const fs::directory_entry& item : fs::directory_iterator(key, error)) {
    if (item.is_regular_file(error) && item.path().extension() == ".so") {
      files.push_back(item.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files)
    load_file(file);
}

PluginScanVerdict PluginRegistry::scan(const fs::path& file) {
  if (scan_cache_ == nullptr)
    scan_cache_ = std::make_unique<PluginScanCache>(scan_settings_.cache_file);
  PluginScanVerdict verdict;
  if (!scan_settings_.rescan && scan_cache_->find(file, verdict)) return verdict;
  verdict = scan_in_child(
      file, scan_settings_.timeout_seconds,
      [](const fs::path& library, const std::function<void(const char*)>& step) {
        // Left alive: the child ends without deinit(), which the scan does
        // not judge (see scan_in_child).
        auto* probe = new PluginRegistry(PluginScanSettings{false, 0.0, {}});
        probe->load_in_process(library, step);
        return probe->skipped_.empty() ? std::string() : probe->skipped_.back().reason;
      });
  scan_cache_->store(file, verdict);
  scan_cache_->save();
  return verdict;
}

bool PluginRegistry::load_file(const fs::path& file) {
  if (scan_settings_.enabled) {
    // The child's verdict decides: a library that failed there never runs here.
    const PluginScanVerdict verdict = scan(file);
    if (!verdict.loadable) {
      skipped_.push_back({file, verdict.reason});
      return false;
    }
  }
  return load_in_process(file, [](const char*) {});
}

bool PluginRegistry::load_in_process(const fs::path& file,
                                     const std::function<void(const char*)>& step) {
  auto skip = [&](std::string reason) {
    skipped_.push_back({file, std::move(reason)});
    return false;
  };
  auto library = std::make_unique<Library>();
  step("the library's loading (its static constructors)");
  try {
    // Resolve every symbol now: a library with a missing dependency is refused here rather
    // than failing in the middle of a frame.
    library->library.load(file,
                          boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    return skip("cannot be loaded: " + load_failure(file, e));
  }
  if (!library->library.has(LIVE_PLUGIN_ENTRY_SYMBOL)) {
    return skip("not a LIVE plugin: it has no live_plugin_entry symbol");
  }
  const live_entry* entry = &library->library.get<const live_entry>(LIVE_PLUGIN_ENTRY_SYMBOL);
  if (std::string why = check_entry(entry); !why.empty()) return skip(why);
  const std::string plugin_id = entry->descriptor->id;
  for (const LoadedPlugin& other : loaded_) {
    if (plugin_id == other.descriptor->id) {
      return skip("plugin id '" + plugin_id + "' is already taken by " + other.file.string());
    }
  }
  step("init()");
  if (!entry->init(file.c_str())) return skip("its init() refused to start");
  library->entry = entry;
  library->initialised = true;
  step("get_factory()");

  LoadedPlugin plugin;
  plugin.file = file;
  plugin.entry = entry;
  plugin.descriptor = entry->descriptor;
  plugin.mcm_factory =
      static_cast<const live_mcm_factory*>(entry->get_factory(LIVE_MCM_FACTORY_ID));
  plugin.decision_factory =
      static_cast<const live_decision_factory*>(entry->get_factory(LIVE_DECISION_FACTORY_ID));
  plugin.device_factory =
      static_cast<const live_device_factory*>(entry->get_factory(LIVE_DEVICE_FACTORY_ID));

  auto refuse = [&](std::string reason) {
    entry->deinit();
    library->initialised = false;
    return skip(std::move(reason));
  };
  // A unit of the first revision would be called with the wrong arguments: say so, whole.
  if (plugin.decision_factory == nullptr &&
      entry->get_factory(kRetiredDecisionFactoryId) != nullptr) {
    return refuse(std::string("it offers decision units through ") + kRetiredDecisionFactoryId +
                  ", which this host no longer takes (" + LIVE_DECISION_FACTORY_ID +
                  " hands orders as written and normalised): rebuild it against this SDK");
  }
  if (plugin.mcm_factory == nullptr && plugin.decision_factory == nullptr &&
      plugin.device_factory == nullptr) {
    return refuse("it offers neither an MCM, a decision unit nor a device factory");
  }
  if (const live_device_factory* factory = plugin.device_factory) {
    if (factory->enumerate == nullptr || factory->record == nullptr) {
      return refuse("its device factory lacks enumerate or record");
    }
  }
  step("its MCM factory");
  if (const live_mcm_factory* factory = plugin.mcm_factory) {
    if (factory->count == nullptr || factory->get_descriptor == nullptr ||
        factory->create == nullptr) {
      return refuse("its MCM factory lacks count, get_descriptor or create");
    }
    const uint32_t count = factory->count(factory);
    for (uint32_t i = 0; i < count; ++i) {
      const live_mcm_descriptor* descriptor = factory->get_descriptor(factory, i);
      if (std::string why = check_mcm_descriptor(descriptor); !why.empty()) return refuse(why);
      if (McmRef taken = find_mcm(descriptor->id); taken.descriptor != nullptr) {
        return refuse(std::string("MCM id '") + descriptor->id + "' is already offered by " +
                      taken.plugin->file.string());
      }
      for (const live_mcm_descriptor* earlier : plugin.mcms) {
        if (std::strcmp(earlier->id, descriptor->id) == 0) {
          return refuse(std::string("it offers MCM id '") + descriptor->id + "' twice");
        }
      }
      plugin.mcms.push_back(descriptor);
    }
  }
  step("its decision factory");
  if (const live_decision_factory* factory = plugin.decision_factory) {
    if (factory->count == nullptr || factory->get_descriptor == nullptr ||
        factory->create == nullptr) {
      return refuse("its decision factory lacks count, get_descriptor or create");
    }
    const uint32_t count = factory->count(factory);
    for (uint32_t i = 0; i < count; ++i) {
      const live_decision_descriptor* descriptor = factory->get_descriptor(factory, i);
      if (std::string why = check_decision_descriptor(descriptor); !why.empty()) return refuse(why);
      for (const live_decision_descriptor* earlier : plugin.decision_units) {
        if (std::strcmp(earlier->id, descriptor->id) == 0) {
          return refuse(std::string("it offers decision unit id '") + descriptor->id + "' twice");
        }
      }
      for (const LoadedPlugin& other : loaded_) {
        for (const live_decision_descriptor* d : other.decision_units) {
          if (std::strcmp(d->id, descriptor->id) == 0) {
            return refuse(std::string("decision unit id '") + descriptor->id +
                          "' is already offered by " + other.file.string());
          }
        }
      }
      plugin.decision_units.push_back(descriptor);
    }
  }
  loaded_.push_back(std::move(plugin));
  libraries_.push_back(std::move(library));
  return true;
}

PluginRegistry::McmRef PluginRegistry::find_mcm(std::string_view id) const {
  for (const LoadedPlugin& plugin : loaded_) {
    for (const live_mcm_descriptor* descriptor : plugin.mcms) {
      if (id == descriptor->id) return McmRef{&plugin, descriptor};
    }
  }
  return McmRef{};
}

std::string PluginRegistry::mcm_ids() const {
  std::string ids;
  for (const LoadedPlugin& plugin : loaded_) {
    for (const live_mcm_descriptor* descriptor : plugin.mcms) {
      if (!ids.empty()) ids += ", ";
      ids += descriptor->id;
    }
  }
  return ids.empty() ? "none is loaded" : ids;
}

}  // namespace live
