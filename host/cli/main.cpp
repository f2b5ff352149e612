// `live`: run orders or tasks on a scene, list and check plugins, read clips.
#include <iostream>
#include <string>
#include <vector>

#include <live/version.h>

#include "commands.hpp"
#include "live/host/version.hpp"

namespace {

constexpr const char* kUsage = R"(Usage: live <command> [options]

LIVE animates articulated characters by running several motion generators (MCMs) at once and
blending them per bone by priority and weight.

Commands:
  run                 run orders or tasks on a scene; write the poses, the timeline and a summary
  orders              list the orders the decision unit understands
  plugins             list the plugins found, and those skipped and why
  plugin validate F   check the plugin library F (in a child process)
  clip info F         the skeleton, groups and clips of a glTF or BVH file
  clip dump F         sample a clip of F into CSV (the columns of run --dump-poses)
  metrics F           the motion report (foot slide, depth, joint limits, angular speed) of a
                      pose dump F (run --dump-poses, clip dump)
  devices             list the input devices the plugins see, and which LIVE can drive
  devices record D F  save the raw reports of device D into F, for a capture task to replay

Options:
  -h, --help          this help; `live <command> --help` for a command's options
  --version           the program's and the plugin ABI's versions

Exit codes: 0 success, 1 failure (bad input, refused task, failed check), 2 usage error.
)";

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return live::cli::kExitUsage;
  }
  const std::string command = args.front();
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (command == "-h" || command == "--help" || command == "help") {
    std::cout << kUsage;
    return live::cli::kExitOk;
  }
  if (command == "--version") {
    std::cout << "live " << live::kVersion << " (plugin ABI " << LIVE_ABI_VERSION_MAJOR << "."
              << LIVE_ABI_VERSION_MINOR << ")\n";
    return live::cli::kExitOk;
  }
  if (command == "run") return live::cli::run_command(rest);
  if (command == "plugins") return live::cli::plugins_command(rest);
  if (command == "orders") return live::cli::orders_command(rest);
  if (command == "clip") return live::cli::clip_command(rest);
  if (command == "devices") return live::cli::devices_command(rest);
  if (command == "metrics") return live::cli::metrics_command(rest);
  if (command == "plugin") {
    if (!rest.empty() && rest.front() == "validate") {
      return live::cli::plugin_validate_command(
          std::vector<std::string>(rest.begin() + 1, rest.end()));
    }
    std::cerr << "live plugin: expected `live plugin validate FILE`\n";
    return live::cli::kExitUsage;
  }
  if (!command.empty() && command[0] == '-') {
    std::cerr << "live: unknown option '" << command << "'\nTry `live --help`.\n";
  } else {
    std::cerr
        << "live: unknown command '" << command
        << "'; expected run, orders, plugins, plugin validate, clip, metrics or devices\nTry `live "
           "--help`.\n";
  }
  return live::cli::kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  // The commands report every expected failure themselves; this is the last line of defence,
  // so that nothing ends in std::terminate without a word.
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
  } catch (...) {
    std::cerr << "error: an unknown failure\n";
  }
  return live::cli::kExitFailure;
}
