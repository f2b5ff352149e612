// Scanning a plugin library in a child process before the host loads it.
//
// A plugin whose library constructors, init() or get_factory() crash, abort, exit or never
// return would take down every command that loads plugins, including those that never use it.
// So, as audio hosts do with their plugins, the host first loads each library in a forked child
// that reports what it found; only a library whose scan succeeded is loaded into the host. A
// crash (with the signal's name), a time-out (with its length) or a refusal skips the library
// with one line, like every other skip reason, and the host goes on.
//
// Verdicts are kept in a cache file, keyed by the library's path, size, modification time and
// the host's ABI version, so that a second start forks no child; a changed library is scanned
// again. The cache is only an optimisation: a missing, unreadable or malformed cache file is
// scanned around, never an error, and a failed write leaves the previous file whole.
#ifndef LIVE_HOST_PLUGIN_SCAN_HPP
#define LIVE_HOST_PLUGIN_SCAN_HPP

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace live {

// $XDG_CACHE_HOME/live/plugin-scan.tsv, else $HOME/.cache/live/plugin-scan.tsv, else empty (no
// cache).
std::filesystem::path default_plugin_scan_cache();

// The scan's time limit per library: LIVE_PLUGIN_SCAN_TIMEOUT (seconds) when it holds a positive
// number, else 10 s.
double default_plugin_scan_timeout();

struct PluginScanSettings {
  // Scan each library in a child process before loading it. Off, libraries are loaded directly
  // (the child of a scan itself, and programs that know their plugins, such as benchmarks).
  bool enabled = true;
  double timeout_seconds = default_plugin_scan_timeout();
  std::filesystem::path cache_file = default_plugin_scan_cache();  // empty: no cache
  bool rescan = false;  // ignore the cached verdicts (and replace them)
};

struct PluginScanVerdict {
  bool loadable = false;
  std::string reason;       // why not, in the words of a skip line; empty when loadable
  bool from_cache = false;  // no child process was needed
};

// What the child does with the library: load and check it as the host would, calling `step`
// with a short name of each stage before it enters it ("init()"), and return the reason it
// would be skipped, or "" when it is sound. Runs in the child only.
using PluginProbe = std::function<std::string(const std::filesystem::path& file,
                                              const std::function<void(const char*)>& step)>;

// Runs `probe` on `file` in a forked child within `timeout_seconds`. Main thread; the caller's
// other threads, if any, must not hold locks the probe needs (the host scans before it starts
// any).
PluginScanVerdict scan_in_child(const std::filesystem::path& file, double timeout_seconds,
                                const PluginProbe& probe);

// The cache file's verdicts. Lines: path, size, modification time (ns), ABI major.minor,
// "ok" or "skip", reason; tab-separated. Paths holding a tab or a line break are not cached.
class PluginScanCache {
 public:
  explicit PluginScanCache(std::filesystem::path file);

  // The cached verdict of `library` as it is now (same size and time), if any.
  bool find(const std::filesystem::path& library, PluginScanVerdict& out) const;
  void store(const std::filesystem::path& library, const PluginScanVerdict& verdict);
  // Writes the file (to a temporary beside it, then renamed) when anything was stored.
  void save() const;

 private:
  struct Entry {
    std::string path;
    uintmax_t size = 0;
    int64_t modified_ns = 0;
    std::string abi;
    bool loadable = false;
    std::string reason;
  };
  static bool describe(const std::filesystem::path& library, Entry& out);

  std::filesystem::path file_;
  std::vector<Entry> entries_;
  bool changed_ = false;
};

}  // namespace live

#endif  // LIVE_HOST_PLUGIN_SCAN_HPP
