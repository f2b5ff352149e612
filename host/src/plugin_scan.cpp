#include "live/host/plugin_scan.hpp"

#include <live/entry.h>
#include <sys/wait.h>
#include <unistd.h>
#include <live/cpp/params.hpp>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "child_process.hpp"
#include "live/host/plugin_calls.hpp"

namespace live {

namespace fs = std::filesystem;

namespace {

constexpr double kDefaultTimeoutSeconds = 10.0;

std::string abi_text() {
  return std::to_string(LIVE_ABI_VERSION_MAJOR) + "." + std::to_string(LIVE_ABI_VERSION_MINOR);
}

// One line to the parent; a reason's line breaks become spaces so that it stays one line.
void send(int fd, const std::string& kind, std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  const std::string line = kind + (text.empty() ? "" : " " + text) + "\n";
  size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd, line.data() + written, line.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    written += static_cast<size_t>(n);
  }
}

}  // namespace

fs::path default_plugin_scan_cache() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && xdg[0] == '/') return fs::path(xdg) / "live" / "plugin-scan.tsv";
  const char* home = std::getenv("HOME");
  if (home != nullptr && home[0] == '/') {
    return fs::path(home) / ".cache" / "live" / "plugin-scan.tsv";
  }
  return {};
}

double default_plugin_scan_timeout() {
  if (const char* text = std::getenv("LIVE_PLUGIN_SCAN_TIMEOUT")) {
    char* end = nullptr;
    const double seconds = std::strtod(text, &end);
    if (end != text && *end == '\0' && seconds > 0.0 && seconds < 3600.0) return seconds;
  }
  return kDefaultTimeoutSeconds;
}

PluginScanVerdict scan_in_child(const fs::path& file, double timeout_seconds,
                                const PluginProbe& probe) {
  PluginScanVerdict verdict;
  std::string stage;
  bool answered = false;
  const ChildOutcome outcome = run_in_child(
      [&](int fd) {
        // The child leaves without deinit(): the library's own teardown is not what the scan
        // judges.
        const std::string reason = probe(file, [fd](const char* step) { send(fd, "STEP", step); });
        send(fd, reason.empty() ? "OK" : "SKIP", reason);
      },
      timeout_seconds,
      [&](const std::string& line) {
        if (line.rfind("STEP ", 0) == 0) {
          stage = line.substr(5);
        } else if (line == "OK" || line.rfind("SKIP ", 0) == 0) {
          answered = true;
          verdict.loadable = line == "OK";
          verdict.reason = verdict.loadable ? "" : line.substr(5);
        }
      });
  if (!outcome.error.empty()) {
    verdict.loadable = false;
    verdict.reason = "it could not be scanned: " + outcome.error;
    return verdict;
  }
  if (answered) return verdict;
  const int status = outcome.status;
  const std::string during = stage.empty() ? "" : " during " + stage;
  verdict.loadable = false;
  if (outcome.timed_out) {
    verdict.reason = "its scan did not finish within " + sdk::format_number(timeout_seconds) +
                     " s" + during + "; it is not loaded";
  } else if (WIFSIGNALED(status)) {
    verdict.reason = std::string("it crashed with ") + signal_name(WTERMSIG(status)) + during +
                     " when scanned in a child process; it is not loaded";
  } else {
    verdict.reason = (WIFEXITED(status) ? "it ended the scan's process with exit code " +
                                              std::to_string(WEXITSTATUS(status))
                                        : std::string("its scan ended without an answer")) +
                     during + "; it is not loaded";
  }
  return verdict;
}

PluginScanCache::PluginScanCache(fs::path file) : file_(std::move(file)) {
  if (file_.empty()) return;
  std::ifstream in(file_);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    std::string field;
    while (std::getline(stream, field, '\t'))
      fields.push_back(field);
    if (fields.size() == 5) fields.emplace_back();  // an "ok" line has an empty reason
    if (fields.size() != 6 || (fields[4] != "ok" && fields[4] != "skip")) continue;
    Entry entry;
    try {
      entry.size = std::stoull(fields[1]);
      entry.modified_ns = std::stoll(fields[2]);
    } catch (const std::exception&) {
      continue;  // a damaged line is a library scanned again
    }
    entry.path = fields[0];
    entry.abi = fields[3];
    entry.loadable = fields[4] == "ok";
    entry.reason = fields[5];
    entries_.push_back(std::move(entry));
  }
}

bool PluginScanCache::describe(const fs::path& library, Entry& out) {
  std::error_code error;
  out.path = library.string();
  if (out.path.find_first_of("\t\n\r") != std::string::npos) return false;
  out.size = fs::file_size(library, error);
  if (error) return false;
  const auto modified = fs::last_write_time(library, error);
  if (error) return false;
  out.modified_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(modified.time_since_epoch()).count();
  out.abi = abi_text();
  return true;
}

bool PluginScanCache::find(const fs::path& library, PluginScanVerdict& out) const {
  Entry now;
  if (file_.empty() || !describe(library, now)) return false;
  for (const Entry& entry : entries_) {
    if (entry.path == now.path && entry.size == now.size && entry.modified_ns == now.modified_ns &&
        entry.abi == now.abi) {
      out.loadable = entry.loadable;
      out.reason = entry.reason;
      out.from_cache = true;
      return true;
    }
  }
  return false;
}

void PluginScanCache::store(const fs::path& library, const PluginScanVerdict& verdict) {
  Entry entry;
  if (file_.empty() || !describe(library, entry)) return;
  if (verdict.reason.find_first_of("\t\n\r") != std::string::npos) return;
  entry.loadable = verdict.loadable;
  entry.reason = verdict.reason;
  for (Entry& existing : entries_) {
    if (existing.path == entry.path) {
      existing = std::move(entry);
      changed_ = true;
      return;
    }
  }
  entries_.push_back(std::move(entry));
  changed_ = true;
}

void PluginScanCache::save() const {
  if (file_.empty() || !changed_) return;
  std::error_code error;
  fs::create_directories(file_.parent_path(), error);
  // A temporary of this process's own, renamed over the file: a reader never sees half a file,
  // and two programs saving at once lose at most the other's new lines (scanned again later).
  const fs::path temporary = file_.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) return;
    for (const Entry& entry : entries_) {
      out << entry.path << '\t' << entry.size << '\t' << entry.modified_ns << '\t' << entry.abi
          << '\t' << (entry.loadable ? "ok" : "skip") << '\t' << entry.reason << '\n';
    }
    if (!out.flush()) {
      out.close();
      fs::remove(temporary, error);
      return;
    }
  }
  fs::rename(temporary, file_, error);
  if (error) fs::remove(temporary, error);
}

}  // namespace live
