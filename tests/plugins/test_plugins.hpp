// The test plugins of tests/plugins/libs, as built into LIVE_TEST_PLUGIN_DIR, and what the host
// must say about each. Shared by the loader, `live plugins` and validator tests, so that a reason
// text is written down once.
#ifndef LIVE_TESTS_PLUGINS_TEST_PLUGINS_HPP
#define LIVE_TESTS_PLUGINS_TEST_PLUGINS_HPP

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "live_test.hpp"

namespace live::test {

// The test plugin library `name`.so.
inline std::filesystem::path test_plugin(const std::string& name) {
  return test_plugin_dir() / (name + ".so");
}

// A library the loader must skip, and its reason.
struct BrokenPlugin {
  std::string name;
  std::string reason;
  bool reason_is_prefix = false;  // when the rest comes from the system (dlerror)
};

// How GoogleTest shows a case (in ctest's test names too): by name, not as bytes.
inline void PrintTo(const BrokenPlugin& plugin, std::ostream* out) {
  *out << plugin.name;
}

inline const std::vector<BrokenPlugin>& broken_plugins() {
  static const std::vector<BrokenPlugin> kBroken = {
      {"no_entry", "not a LIVE plugin: it has no live_plugin_entry symbol"},
      {"abi_major_2", "it was built for LIVE ABI 2.0, this host speaks ABI 1.x"},
      {"init_refuses", "its init() refused to start"},
      {"not_a_library", "cannot be loaded: ", true},
      {"bad_param_min_above_max",
       "MCM 'bad_param_min_above_max': parameter 'speed': its minimum is above its maximum"},
      {"bad_param_default_out_of_bounds",
       "MCM 'bad_param_default_out_of_bounds': parameter 'speed': its default is refused "
       "(expected a value in [0, 10] m/s, found 20)"},
      {"bad_param_choice_without_choices",
       "MCM 'bad_param_choice_without_choices': parameter 'style': is a choice without choices"},
      {"unit_retired_factory",
       "it offers decision units through live.decision-factory/1, which this host no longer "
       "takes (live.decision-factory/2 hands orders as written and normalised): rebuild it "
       "against this SDK"},
  };
  return kBroken;
}

// The libraries that load when the test folder is loaded on its own (no real plugin before them
// to clash with), and the one MCM each offers.
struct SoundPlugin {
  std::string name;
  std::string plugin_id;
  std::string mcm_id;
};

inline const std::vector<SoundPlugin>& sound_plugins() {
  static const std::vector<SoundPlugin> kSound = {
      {"accepts_anything", "org.live.test.accepts-anything", "accepts_anything"},
      {"crash_in_evaluate", "org.live.test.crash-in-evaluate", "crash_in_evaluate"},
      {"duplicate_mcm_id", "org.live.test.duplicate-mcm-id", "pose"},
      {"duplicate_plugin_id", "org.live.pose", "duplicate_plugin_id"},
      {"follow_underlying", "org.live.test.follow-underlying", "follow_underlying"},
      {"good_c", "org.live.test.good-c", "good_c"},
      {"hang_in_start", "org.live.test.hang-in-start", "hang_in_start"},
      {"nan_in_evaluate", "org.live.test.nan-in-evaluate", "nan_in_evaluate"},
  };
  return kSound;
}

// The *.so files of a folder, sorted by name.
inline std::vector<std::filesystem::path> libraries_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace live::test

#endif  // LIVE_TESTS_PLUGINS_TEST_PLUGINS_HPP
