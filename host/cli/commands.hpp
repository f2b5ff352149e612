// The subcommands of the `live` program. Each takes the arguments after its name and returns the
// process's exit code: 0 success, 1 a failure (bad input file, refused task, failed check),
// 2 a usage error (unknown option, bad value on the command line).
#ifndef LIVE_CLI_COMMANDS_HPP
#define LIVE_CLI_COMMANDS_HPP

#include <string>
#include <vector>

#include "live/host/plugins.hpp"
#include "live/host/scene.hpp"

namespace live::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Loads the plugins of the search path (--plugin-path entries first); with `report_skipped`,
// writes one line per skipped library to standard error.
void load_plugins(PluginRegistry& registry, const std::vector<std::string>& plugin_paths,
                  bool report_skipped);

// The scene file `file` with its models and clips read by the importers, or the embedded default
// scene when `file` is empty.
Result<Scene> load_scene_file(const std::string& file);

// The help of --decision: what it takes, and the units the loaded plugins offer by name.
std::string decision_help(const PluginRegistry& registry);

int run_command(const std::vector<std::string>& args);
int orders_command(const std::vector<std::string>& args);
int plugins_command(const std::vector<std::string>& args);
int plugin_validate_command(const std::vector<std::string>& args);
int clip_command(const std::vector<std::string>& args);
int devices_command(const std::vector<std::string>& args);
int metrics_command(const std::vector<std::string>& args);

}  // namespace live::cli

#endif  // LIVE_CLI_COMMANDS_HPP
