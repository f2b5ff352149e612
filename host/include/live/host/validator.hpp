// `live plugin validate`: checks a plugin the way clap-validator checks CLAP plugins, in a child
// process so that a plugin that crashes or hangs is reported instead of taking the host down.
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
};

ValidationReport validate_plugin(const std::filesystem::path& file,
                                 const ValidatorSettings& settings);

}  // namespace live

#endif  // LIVE_HOST_VALIDATOR_HPP
