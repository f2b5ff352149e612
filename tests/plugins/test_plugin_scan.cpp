// Plugins scanned in a child process before the host loads them (plugin_scan.hpp): libraries
// that crash, abort, exit or hang in their constructors, init() or get_factory() are skipped with
// one line naming what happened, and every command goes on; verdicts are cached, a changed
// library is scanned again, and `live plugins --rescan` ignores the cache.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <live/host/plugins.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "run_process.hpp"
#include "test_plugins.hpp"

namespace {

namespace fs = std::filesystem;
using live::test::EnvironmentChanges;
using live::test::lines_of;
using live::test::ProcessResult;

constexpr double kScanTimeout = 0.5;  // s: what a hung library costs each uncached scan

fs::path fault_dir() {
  return live::test::test_plugin_dir() / "faults";
}

// The faults, by library, and the stage each is caught in.
struct Fault {
  std::string name;
  std::string stage;
  std::string what;  // the reason before " during <stage>"
};

std::vector<Fault> faults() {
  const std::map<std::string, std::string> stages = {
      {"constructor", "the library's loading (its static constructors)"},
      {"init", "init()"},
      {"factory", "get_factory()"}};
  std::vector<Fault> all;
  for (const auto& [where, stage] : stages) {
    all.push_back({"segv_in_" + where, stage, "it crashed with SIGSEGV"});
    all.push_back({"abort_in_" + where, stage, "it crashed with SIGABRT"});
    all.push_back({"exit_in_" + where, stage, "it ended the scan's process with exit code 3"});
    all.push_back({"hang_in_" + where, stage, "its scan did not finish within 0.5 s"});
  }
  return all;
}

std::string expected_reason(const Fault& fault) {
  const bool crashed = fault.what.rfind("it crashed", 0) == 0;
  return fault.what + " during " + fault.stage +
         (crashed ? " when scanned in a child process" : "") + "; it is not loaded";
}

// A fresh folder for the cache (and copies of libraries), removed after the test.
class ScanTest : public testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "live-scan-test-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
  }
  void TearDown() override {
    std::error_code error;
    fs::remove_all(root_, error);
  }

  fs::path cache_file() const { return root_ / "cache" / "live" / "plugin-scan.tsv"; }

  // The program's environment: the cache in the test's folder, a short time-out, no plugin
  // folders of the caller's, and the sanitizers' SIGSEGV handler off (it would turn the child's
  // SIGSEGV into its own abort; a user's build reports the signal).
  EnvironmentChanges environment() const {
    EnvironmentChanges changes = {{"XDG_CACHE_HOME", (root_ / "cache").string()},
                                  {"LIVE_PLUGIN_SCAN_TIMEOUT", "0.5"},
                                  {"LIVE_PLUGIN_PATH", std::nullopt}};
    for (const char* name : {"ASAN_OPTIONS", "UBSAN_OPTIONS"}) {
      const char* value = std::getenv(name);
      changes[name] =
          (value != nullptr && value[0] != '\0' ? std::string(value) + ":" : "") + "handle_segv=0";
    }
    return changes;
  }

  ProcessResult live(std::vector<std::string> args) const {
    args.insert(args.begin(), live::test::live_binary().string());
    return live::test::run_process(args, 120, root_, environment());
  }

  // "file: reason" of each skipped library in `live plugins`' listing.
  static std::map<std::string, std::string> skipped(const ProcessResult& result) {
    std::map<std::string, std::string> reasons;
    bool inside = false;
    for (const std::string& line : lines_of(result.stdout_text)) {
      if (!line.empty() && line[0] != ' ') {
        inside = line.rfind("Skipped (", 0) == 0;
        continue;
      }
      if (!inside || line.size() < 2) continue;
      const size_t colon = line.find(".so: ");
      if (colon == std::string::npos) continue;
      reasons[line.substr(2, colon + 3 - 2)] = line.substr(colon + 5);
    }
    return reasons;
  }

  fs::path root_;
};

TEST_F(ScanTest, EveryFaultIsSkippedWithWhatHappenedAndTheRealPluginsStillLoad) {
  const ProcessResult result = live({"plugins", "--plugin-path", fault_dir().string()});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  const std::map<std::string, std::string> reasons = skipped(result);
  for (const Fault& fault : faults()) {
    const std::string file = fs::weakly_canonical(fault_dir() / (fault.name + ".so")).string();
    ASSERT_TRUE(reasons.count(file)) << fault.name << "\n" << result.describe();
    EXPECT_EQ(reasons.at(file), expected_reason(fault)) << fault.name;
  }
  EXPECT_EQ(reasons.size(), faults().size()) << result.describe();
  // The real plugins after them are loaded as usual.
  for (const char* id : {"org.live.pose ", "org.live.playback ", "org.live.ik "})
    EXPECT_NE(result.stdout_text.find("\n  " + std::string(id)), std::string::npos) << id;
}

TEST_F(ScanTest, ARunThatDoesNotUseTheBadPluginsGoesOnAndWarnsOfEach) {
  const ProcessResult result = live({"run", "-q", "--tasks", "builtin:demo", "--duration", "1",
                                     "--plugin-path", fault_dir().string()});
  ASSERT_EQ(result.exit_code, 0) << result.describe();
  EXPECT_TRUE(fs::exists(root_ / "live-output" / "poses.csv"));
  for (const Fault& fault : faults()) {
    const std::string line = "warning: skipped plugin " +
                             fs::weakly_canonical(fault_dir() / (fault.name + ".so")).string() +
                             ": " + expected_reason(fault);
    EXPECT_NE(result.stderr_text.find(line + "\n"), std::string::npos) << line << "\n"
                                                                       << result.describe();
  }
}

TEST_F(ScanTest, AHostProcessSurvivesLoadingTheFaultsItself) {
  // The test process is the host here: were a library loaded before its scan, the test would die.
  live::PluginRegistry registry(live::PluginScanSettings{true, kScanTimeout, cache_file(), false});
  registry.load_path(fault_dir(), true);
  EXPECT_TRUE(registry.loaded().empty());
  ASSERT_EQ(registry.skipped().size(), faults().size());
  for (const live::SkippedPlugin& skip : registry.skipped()) {
    // Under the sanitizers the child's SIGSEGV is their report and exit; the stage is named
    // whichever way it ended.
    EXPECT_NE(skip.reason.find(" during "), std::string::npos) << skip.file << ": " << skip.reason;
    const std::string end = "; it is not loaded";
    ASSERT_GE(skip.reason.size(), end.size()) << skip.reason;
    EXPECT_EQ(skip.reason.substr(skip.reason.size() - end.size()), end) << skip.reason;
  }
}

TEST_F(ScanTest, VerdictsAreCachedAndRescanIgnoresTheCache) {
  const ProcessResult first = live({"plugins", "--plugin-path", fault_dir().string()});
  ASSERT_EQ(first.exit_code, 0) << first.describe();
  ASSERT_TRUE(fs::exists(cache_file()));
  // Every library searched has its verdict in the cache, the faults as skipped.
  std::ifstream in(cache_file());
  std::stringstream text;
  text << in.rdbuf();
  const std::string cached = text.str();
  for (const Fault& fault : faults()) {
    const std::string file = fs::weakly_canonical(fault_dir() / (fault.name + ".so")).string();
    const size_t at = cached.find(file + "\t");
    ASSERT_NE(at, std::string::npos) << fault.name << "\n" << cached;
    const std::string line = cached.substr(at, cached.find('\n', at) - at);
    EXPECT_NE(line.find("\tskip\t" + expected_reason(fault)), std::string::npos) << line;
  }
  EXPECT_NE(cached.find("pose.so\t"), std::string::npos) << cached;
  EXPECT_NE(cached.find("\tok\t"), std::string::npos) << cached;

  // A second start takes the cache's word for it: a verdict written into the cache is what the
  // listing says (no child looked again), and --rescan looks again.
  const std::string hang = fs::weakly_canonical(fault_dir() / "hang_in_init.so").string();
  std::string edited = cached;
  const size_t at = edited.find(hang + "\t");
  const size_t reason_at = edited.find("\tskip\t", at) + 6;
  edited.replace(reason_at, edited.find('\n', reason_at) - reason_at, "a verdict from the cache");
  std::ofstream(cache_file(), std::ios::trunc) << edited;
  const ProcessResult second = live({"plugins", "--plugin-path", fault_dir().string()});
  EXPECT_EQ(skipped(second)[hang], "a verdict from the cache") << second.describe();
  const ProcessResult rescanned =
      live({"plugins", "--rescan", "--plugin-path", fault_dir().string()});
  EXPECT_EQ(skipped(rescanned)[hang],
            "its scan did not finish within 0.5 s during init(); it is "
            "not loaded")
      << rescanned.describe();
}

TEST_F(ScanTest, AChangedLibraryIsScannedAgain) {
  // A library that scanned sound, then is rebuilt into one that crashes in init(): the cached
  // "ok" is for the old file (its size and time), so the new one is scanned, and skipped.
  const fs::path folder = root_ / "plugins";
  fs::create_directories(folder);
  const fs::path library = folder / "changing.so";
  fs::copy_file(live::test::test_plugin("good_c"), library);
  live::PluginScanSettings settings{true, kScanTimeout, cache_file(), false};
  {
    live::PluginRegistry registry(settings);
    registry.load_path(folder, true);
    ASSERT_EQ(registry.loaded().size(), 1u);
  }
  const auto scanned_at = fs::last_write_time(library);
  fs::copy_file(fault_dir() / "exit_in_init.so", library, fs::copy_options::overwrite_existing);
  // As a rebuild would: a later time (the copy may land within the file system clock's tick).
  fs::last_write_time(library, scanned_at + std::chrono::seconds(1));
  live::PluginRegistry registry(settings);
  registry.load_path(folder, true);
  EXPECT_TRUE(registry.loaded().empty());
  ASSERT_EQ(registry.skipped().size(), 1u);
  EXPECT_EQ(registry.skipped()[0].reason,
            "it ended the scan's process with exit code 3 during init(); it is not loaded");
}

TEST_F(ScanTest, AMalformedCacheIsScannedAround) {
  fs::create_directories(cache_file().parent_path());
  std::ofstream(cache_file()) << "not\ta cache\nat all\t\t\t\t\t\t\n\x01\x02\n";
  live::PluginRegistry registry(live::PluginScanSettings{true, kScanTimeout, cache_file(), false});
  registry.load_file(live::test::test_plugin("good_c"));
  EXPECT_EQ(registry.loaded().size(), 1u);
  EXPECT_TRUE(registry.skipped().empty());
}

}  // namespace
