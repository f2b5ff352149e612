// `live plugin validate`: checks a plugin the way clap-validator checks CLAP plugins, in a child
// process so that a plugin that crashes or hangs is reported instead of taking the host down.
// MCMs are run task by task; decision units are created, given scripts and orders as the host
// gives them (decision.h's contract), and the tasks they answer are checked against the MCMs the
// host would load. Each check's name says which call it makes, so a crash or a hang in a plugin
// is reported with the call it happened in.
#ifndef LIVE_HOST_VALIDATOR_HPP
#define LIVE_HOST_VALIDATOR_HPP

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace live {

struct ValidationCheck {
  std::string name;
  bool passed = false;
  std::string message;  // why it failed
};

struct ValidationReport {
  std::filesystem::path file;
  std::vector<ValidationCheck> checks;
  std::string abort_reason;  // the child crashed, hung or could not start; empty otherwise
  bool passed() const;
  size_t failed_count() const;
};

struct ValidatorSettings {
  uint32_t seed = 1;            // of the random bone subsets: the same seed, the same checks
  uint32_t random_subsets = 8;  // bone subsets evaluated per MCM
  uint32_t frames = 30;         // frames evaluated per task
  double timeout_seconds = 60;  // for the whole validation
  // Searched (before LIVE_PLUGIN_PATH and the plugins beside the program) for the MCMs that the
  // tasks of a decision unit's orders need.
  std::vector<std::filesystem::path> plugin_paths;
};

ValidationReport validate_plugin(const std::filesystem::path& file,
                                 const ValidatorSettings& settings);

}  // namespace live

#endif  // LIVE_HOST_VALIDATOR_HPP
